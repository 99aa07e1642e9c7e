#pragma once
// Forwarding header: the label overlay is core's now (core/imaging/overlay.h). Kept only for the
// GUI test that still includes it by this name; include core/imaging/overlay.h instead.
#include "core/imaging/overlay.h"

namespace tof::workbench {
using tof::composeLabelOverlay;
using tof::OverlayClassLook;
using tof::OverlayLooks;
}  // namespace tof::workbench
