/* Example consumer of the runtime's C interface: a flat wall one metre in front of the ToF camera
 * (with a grey colour image if the model reads colour), classified by a model.
 *
 *   tof_predict_plane MODEL.tofforest CALIBRATION.json */
#include <tof/runtime.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int main(int argc, char** argv) {
  if (argc != 3) {
    fprintf(stderr, "usage: %s MODEL.tofforest CALIBRATION.json\n", argv[0]);
    return 2;
  }
  tof_model* model = tof_model_open(argv[1]);
  tof_calibration* rig = model ? tof_calibration_load(argv[2]) : NULL;
  if (!model || !rig) {
    fprintf(stderr, "tof_predict_plane: %s\n", tof_last_error());
    tof_model_close(model);
    return 1;
  }
  tof_frame frame;
  memset(&frame, 0, sizeof frame);
  tof_calibration_tof_size(rig, &frame.width, &frame.height);
  const size_t pixels = (size_t)frame.width * (size_t)frame.height;
  float* depth = malloc(sizeof(float) * pixels);
  for (size_t i = 0; i < pixels; ++i) depth[i] = 1.0f;
  frame.depth = depth;
  unsigned char* colour = NULL;
  if (tof_model_needs_colour(model) == 1) {
    const int camera = tof_model_colour_camera(model);
    if (camera < tof_calibration_colour_count(rig))
      tof_calibration_colour_size(rig, camera, &frame.colour_width, &frame.colour_height);
    else
      frame.colour_width = frame.width, frame.colour_height = frame.height; /* registered on the depth grid */
    colour = malloc(3 * (size_t)frame.colour_width * (size_t)frame.colour_height);
    memset(colour, 128, 3 * (size_t)frame.colour_width * (size_t)frame.colour_height);
    frame.colour = colour;
  }
  tof_prediction* p = tof_predict(model, rig, &frame);
  int rc = 0;
  if (p) {
    printf("%dx%d, %d classes\n", tof_prediction_width(p), tof_prediction_height(p), tof_prediction_class_count(p));
    for (int c = 0; c < tof_model_class_count(model); ++c) {
      long n = 0;
      for (size_t i = 0; i < pixels; ++i) n += tof_prediction_labels(p)[i] == tof_model_class_id(model, c);
      printf("  %-12s %6ld pixels\n", tof_model_class_name(model, c), n);
    }
    tof_prediction_free(p);
  } else {
    fprintf(stderr, "tof_predict_plane: %s\n", tof_last_error());
    rc = 1;
  }
  free(colour);
  free(depth);
  tof_calibration_free(rig);
  tof_model_close(model);
  return rc;
}
