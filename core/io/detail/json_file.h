#pragma once
#include "core/serial/json_file.h"  // forwarding, until core/importers and core/project include core/serial/json_file.h
