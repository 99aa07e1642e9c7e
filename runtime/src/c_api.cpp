// The C interface over tof/runtime.hpp: exceptions stop here and become a thread's last error.
#include <new>
#include <optional>

#include "tof/runtime.h"
#include "tof/runtime.hpp"

using tof::runtime::Error;
using tof::runtime::ErrorKind;

struct tof_model {
  tof::runtime::Model model;
};
struct tof_calibration {
  tof::runtime::Calibration calibration;
};
struct tof_prediction {
  tof::runtime::Prediction prediction;
};

namespace {

thread_local std::string lastError;
thread_local int lastKind = TOF_OK;

int kindCode(ErrorKind k) {
  switch (k) {
    case ErrorKind::FileNotFound: return TOF_ERROR_FILE_NOT_FOUND;
    case ErrorKind::UnsupportedVersion: return TOF_ERROR_UNSUPPORTED_VERSION;
    case ErrorKind::BadFile: return TOF_ERROR_BAD_FILE;
    case ErrorKind::BadInput: return TOF_ERROR_BAD_INPUT;
    case ErrorKind::MissingInput: return TOF_ERROR_MISSING_INPUT;
    case ErrorKind::Internal: break;
  }
  return TOF_ERROR_INTERNAL;
}

void fail(int kind, const std::string& message) {
  lastKind = kind;
  lastError = message;
}

// Runs `body`; on an exception records it and returns `failed`.
template <class R, class F>
R guarded(R failed, F&& body) {
  try {
    return body();
  } catch (const Error& e) {
    fail(kindCode(e.kind()), e.what());
  } catch (const std::bad_alloc&) {
    fail(TOF_ERROR_INTERNAL, "out of memory");
  } catch (const std::exception& e) {
    fail(TOF_ERROR_INTERNAL, e.what());
  } catch (...) {
    fail(TOF_ERROR_INTERNAL, "unknown error");
  }
  return failed;
}

bool nonNull(const void* p, const char* what) {
  if (p) return true;
  fail(TOF_ERROR_BAD_INPUT, std::string(what) + " is NULL");
  return false;
}

tof::runtime::CameraIntrinsics intrinsics(int width, int height, double fx, double fy, double cx, double cy,
                                          const double* distortion) {
  tof::runtime::CameraIntrinsics c;
  c.width = width, c.height = height, c.fx = fx, c.fy = fy, c.cx = cx, c.cy = cy;
  if (distortion)
    for (size_t i = 0; i < 8; ++i) c.distortion[i] = distortion[i];
  return c;
}

bool classIndexOk(const tof_model* m, int index) {
  if (!nonNull(m, "the model")) return false;
  if (index >= 0 && index < static_cast<int>(m->model.classes().size())) return true;
  fail(TOF_ERROR_BAD_INPUT, "no class " + std::to_string(index) + " (the model has " + std::to_string(m->model.classes().size()) + ")");
  return false;
}

}  // namespace

extern "C" {

const char* tof_runtime_version(void) { return tof::runtime::version(); }
int tof_model_format_version(void) { return tof::runtime::modelFormatVersion(); }
const char* tof_last_error(void) { return lastError.c_str(); }
int tof_last_error_kind(void) { return lastKind; }

tof_model* tof_model_open(const char* path) {
  if (!nonNull(path, "the model path")) return nullptr;
  return guarded<tof_model*>(nullptr, [&] { return new tof_model{tof::runtime::Model(path)}; });
}
void tof_model_close(tof_model* model) { delete model; }
int tof_model_class_count(const tof_model* m) { return nonNull(m, "the model") ? static_cast<int>(m->model.classes().size()) : -1; }
int tof_model_class_id(const tof_model* m, int index) {
  return classIndexOk(m, index) ? m->model.classes()[static_cast<size_t>(index)].id : -1;
}
const char* tof_model_class_name(const tof_model* m, int index) {
  return classIndexOk(m, index) ? m->model.classes()[static_cast<size_t>(index)].name.c_str() : nullptr;
}
int tof_model_needs_colour(const tof_model* m) { return nonNull(m, "the model") ? m->model.needsColour() : -1; }
int tof_model_colour_camera(const tof_model* m) { return nonNull(m, "the model") ? m->model.colourCamera() : -1; }
int tof_model_set_threads(tof_model* m, int threads) {
  if (!nonNull(m, "the model")) return -1;
  return guarded(-1, [&] {
    m->model.setThreadLimit(threads);
    return 0;
  });
}

tof_calibration* tof_calibration_load(const char* path) {
  if (!nonNull(path, "the calibration path")) return nullptr;
  return guarded<tof_calibration*>(nullptr, [&] { return new tof_calibration{tof::runtime::Calibration::load(path)}; });
}
tof_calibration* tof_calibration_new(int width, int height, double fx, double fy, double cx, double cy, const double* distortion) {
  return guarded<tof_calibration*>(nullptr, [&] {
    return new tof_calibration{tof::runtime::Calibration(intrinsics(width, height, fx, fy, cx, cy, distortion))};
  });
}
int tof_calibration_add_colour_camera(tof_calibration* c, int width, int height, double fx, double fy, double cx, double cy,
                                      const double* distortion, const double* rotation, const double* translation) {
  if (!nonNull(c, "the calibration") || !nonNull(rotation, "the rotation") || !nonNull(translation, "the translation")) return -1;
  return guarded(-1, [&] {
    std::array<double, 9> R;
    std::array<double, 3> t;
    for (size_t i = 0; i < 9; ++i) R[i] = rotation[i];
    for (size_t i = 0; i < 3; ++i) t[i] = translation[i];
    c->calibration.addColourCamera(intrinsics(width, height, fx, fy, cx, cy, distortion), R, t);
    return 0;
  });
}
int tof_calibration_tof_size(const tof_calibration* c, int* width, int* height) {
  if (!nonNull(c, "the calibration") || !nonNull(width, "width") || !nonNull(height, "height")) return -1;
  const tof::runtime::CameraIntrinsics k = c->calibration.tofCamera();
  *width = k.width, *height = k.height;
  return 0;
}
int tof_calibration_colour_count(const tof_calibration* c) {
  return nonNull(c, "the calibration") ? c->calibration.colourCameraCount() : -1;
}
int tof_calibration_colour_size(const tof_calibration* c, int index, int* width, int* height) {
  if (!nonNull(c, "the calibration") || !nonNull(width, "width") || !nonNull(height, "height")) return -1;
  return guarded(-1, [&] {
    const tof::runtime::CameraIntrinsics k = c->calibration.colourCamera(index);
    *width = k.width, *height = k.height;
    return 0;
  });
}
void tof_calibration_free(tof_calibration* c) { delete c; }

tof_prediction* tof_predict(const tof_model* m, const tof_calibration* c, const tof_frame* f) {
  if (!nonNull(m, "the model") || !nonNull(c, "the calibration") || !nonNull(f, "the frame")) return nullptr;
  return guarded<tof_prediction*>(nullptr, [&] {
    tof::runtime::FrameInput in;
    in.depth = {f->depth, f->width, f->height, 0};
    if (f->amplitude) in.amplitude = {f->amplitude, f->width, f->height, 0};
    if (f->colour) in.colour = {f->colour, f->colour_width, f->colour_height, 0};
    in.colourOrder = f->colour_rgb ? tof::runtime::ColourOrder::Rgb : tof::runtime::ColourOrder::Bgr;
    return new tof_prediction{m->model.predict(in, c->calibration)};
  });
}
void tof_prediction_free(tof_prediction* p) { delete p; }
int tof_prediction_width(const tof_prediction* p) { return p ? p->prediction.width : -1; }
int tof_prediction_height(const tof_prediction* p) { return p ? p->prediction.height : -1; }
int tof_prediction_class_count(const tof_prediction* p) { return p ? p->prediction.classCount : -1; }
const uint16_t* tof_prediction_labels(const tof_prediction* p) { return p ? p->prediction.labels.data() : nullptr; }
const float* tof_prediction_posteriors(const tof_prediction* p) { return p ? p->prediction.posteriors.data() : nullptr; }
const float* tof_prediction_entropy(const tof_prediction* p) { return p ? p->prediction.entropy.data() : nullptr; }

}  // extern "C"
