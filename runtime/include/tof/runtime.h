/* ToF Workbench runtime, C interface: the same engine as tof/runtime.hpp behind opaque handles,
 * for other languages (ctypes, cffi, Rust, Go, ...). No function throws. A function that fails
 * returns NULL (or a negative number) and leaves a message on the calling thread that
 * tof_last_error() returns until that thread's next failing call. See docs/runtime.md.
 *
 * Arrays are row-major with packed rows: depth float32 (metres, NaN or 0 = invalid) and amplitude
 * uint16 on the ToF grid; colour 8-bit, 3 interleaved channels (BGR unless colour_rgb). */
#ifndef TOF_RUNTIME_H
#define TOF_RUNTIME_H

#include <stddef.h>
#include <stdint.h>

#if defined(__GNUC__)
#define TOF_RUNTIME_C_API __attribute__((visibility("default")))
#else
#define TOF_RUNTIME_C_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

typedef struct tof_model tof_model;
typedef struct tof_calibration tof_calibration;
typedef struct tof_prediction tof_prediction;

/* Error kinds, as tof_last_error_kind() returns them. */
enum {
  TOF_OK = 0,
  TOF_ERROR_FILE_NOT_FOUND = 1,
  TOF_ERROR_UNSUPPORTED_VERSION = 2,
  TOF_ERROR_BAD_FILE = 3,
  TOF_ERROR_BAD_INPUT = 4,
  TOF_ERROR_MISSING_INPUT = 5,
  TOF_ERROR_INTERNAL = 6
};

TOF_RUNTIME_C_API const char* tof_runtime_version(void);
TOF_RUNTIME_C_API int tof_model_format_version(void);
/* The message of the calling thread's last failure ("" if none); valid until its next failure. */
TOF_RUNTIME_C_API const char* tof_last_error(void);
TOF_RUNTIME_C_API int tof_last_error_kind(void);

TOF_RUNTIME_C_API tof_model* tof_model_open(const char* path);
TOF_RUNTIME_C_API void tof_model_close(tof_model* model);
TOF_RUNTIME_C_API int tof_model_class_count(const tof_model* model);
/* Class `index` in posterior channel order: its id, name (owned by the model) and colour. */
TOF_RUNTIME_C_API int tof_model_class_id(const tof_model* model, int index);
TOF_RUNTIME_C_API const char* tof_model_class_name(const tof_model* model, int index);
TOF_RUNTIME_C_API int tof_model_needs_colour(const tof_model* model);
TOF_RUNTIME_C_API int tof_model_colour_camera(const tof_model* model);
/* Worker threads tof_predict uses with this model: 0 all cores (the default). 0 or -1. */
TOF_RUNTIME_C_API int tof_model_set_threads(tof_model* model, int threads);

/* A calibration file (a recording's calibration.json), or the ToF camera alone. distortion:
 * NULL or 8 numbers k1 k2 p1 p2 k3 k4 k5 k6. */
TOF_RUNTIME_C_API tof_calibration* tof_calibration_load(const char* path);
TOF_RUNTIME_C_API tof_calibration* tof_calibration_new(int width, int height, double fx, double fy, double cx,
                                                       double cy, const double* distortion);
/* rotation: 9 numbers row-major, translation: 3 (metres); x_colour = R x_tof + t. Returns 0 or -1. */
TOF_RUNTIME_C_API int tof_calibration_add_colour_camera(tof_calibration* calibration, int width, int height, double fx,
                                                        double fy, double cx, double cy, const double* distortion,
                                                        const double* rotation, const double* translation);
/* The image sizes a frame must have: the ToF camera's, colour camera `index`'s. 0 or -1. */
TOF_RUNTIME_C_API int tof_calibration_tof_size(const tof_calibration* calibration, int* width, int* height);
TOF_RUNTIME_C_API int tof_calibration_colour_count(const tof_calibration* calibration);
TOF_RUNTIME_C_API int tof_calibration_colour_size(const tof_calibration* calibration, int index, int* width, int* height);
TOF_RUNTIME_C_API void tof_calibration_free(tof_calibration* calibration);

/* Zero-initialise it (memset or = {0}) and set what you have. */
typedef struct tof_frame {
  const float* depth;         /* width x height, required */
  const uint16_t* amplitude;  /* width x height, or NULL */
  int width, height;
  const uint8_t* colour;      /* colour_width x colour_height x 3, or NULL */
  int colour_width, colour_height;
  int colour_rgb;             /* 0: BGR (OpenCV's order), 1: RGB */
} tof_frame;

TOF_RUNTIME_C_API tof_prediction* tof_predict(const tof_model* model, const tof_calibration* calibration,
                                              const tof_frame* frame);
TOF_RUNTIME_C_API void tof_prediction_free(tof_prediction* prediction);
TOF_RUNTIME_C_API int tof_prediction_width(const tof_prediction* prediction);
TOF_RUNTIME_C_API int tof_prediction_height(const tof_prediction* prediction);
TOF_RUNTIME_C_API int tof_prediction_class_count(const tof_prediction* prediction);
/* Owned by the prediction: labels width x height class ids (0: no valid depth), posteriors
 * width x height x class_count, entropy width x height (bits, NaN where the label is 0). */
TOF_RUNTIME_C_API const uint16_t* tof_prediction_labels(const tof_prediction* prediction);
TOF_RUNTIME_C_API const float* tof_prediction_posteriors(const tof_prediction* prediction);
TOF_RUNTIME_C_API const float* tof_prediction_entropy(const tof_prediction* prediction);

#ifdef __cplusplus
}
#endif

#endif /* TOF_RUNTIME_H */
