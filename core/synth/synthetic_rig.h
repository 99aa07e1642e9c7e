#pragma once
#include "core/camera/rig.h"

namespace tof::synth {

/// The embedded default rig: a SwissRanger SR4000-like ToF camera (176x144, 43.4 x 34.9 degrees)
/// with a 640x480 colour camera 6 cm to its left and one 5.5 cm to its right, each with its own
/// lens distortion and a slight toe-in, as the second seed's sensor head has them.
Rig syntheticRig();

}  // namespace tof::synth
