#pragma once
// How predictFrame (pixel_forest.h) walks a frame's grid.
#include "core/forest/pixel_forest.h"

namespace tof::forest {

struct PredictSettings {
  /// The coarse-to-fine walk (docs/forest.md, 2026-12-24): the forest at every 2nd grid pixel in
  /// x and y first; a grid pixel between coarse pixels (two, or four diagonally) that all have the
  /// same label takes that label, and the first of them's posterior and entropy, without a walk;
  /// the others are walked. About a third of the walks on table-top frames. Every walked pixel's
  /// posterior is the full walk's.
  bool coarseToFine = false;

  /// The settings predictFrame(model, frame) uses for a frame of this size: coarseToFine where
  /// the model's large-frame choice has it (features::LargeFrameGeometry::coarseToFine, on for
  /// new models) and the frame is a large one; every grid pixel otherwise.
  static PredictSettings of(const PixelModel& model, int width, int height);
};

/// predictFrame with explicit settings; `walks` (if given) gets the number of grid pixels walked.
PixelPrediction predictFrame(const PixelModel& model, const features::FrameFeatures& frame, const PredictSettings& settings,
                             int* walks = nullptr);

}  // namespace tof::forest
