#pragma once
#include "core/serial/atomic_file.h"  // forwarding, until core/importers, core/project and the workbench include core/serial/atomic_file.h
