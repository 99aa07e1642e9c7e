#pragma once
// Inside the runtime only: the core types behind the public handles, and the translation of
// core's exceptions into tof::runtime::Error.
#include <string>

#include "core/camera/rig.h"
#include "tof/runtime.hpp"

namespace tof::runtime {

struct Calibration::Impl {
  Rig rig;
};

/// Runs `body`, turning core's exceptions (and std ones) into Error with the same message.
template <class F>
auto translateErrors(F&& body) -> decltype(body());
[[noreturn]] void rethrowAsRuntimeError();

template <class F>
auto translateErrors(F&& body) -> decltype(body()) {
  try {
    return body();
  } catch (...) {
    rethrowAsRuntimeError();
  }
}

}  // namespace tof::runtime
