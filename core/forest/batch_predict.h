#pragma once
// Predictions for a whole recording, written for outside tools: per frame NNNNNN
// labels/NNNNNN.png (palette PNG: value = class id, palette = class colours),
// posteriors/NNNNNN.npy (float32 H x W x C, channel order in classes.json), entropy/NNNNNN.npy
// (float32 H x W, bits, NaN where depth is invalid), and classes.json. The folder appears only
// when every frame is done (staging folder, then rename); a cancel or an error leaves nothing.
#include <string>
#include <vector>

#include "core/task/progress.h"

namespace tof::io {
class RecordingReader;
}

namespace tof::forest {

struct PixelModel;

struct BatchPredictOptions {
  std::vector<int> frames;  ///< empty: all
  bool posteriors = true;
  bool overwrite = false;
  std::string modelName;    ///< recorded in classes.json
};

struct BatchPredictResult {
  int frames = 0;
  double forestMsPerFrame = 0;  ///< the forest alone, without feature preparation
};

/// WriteError if `folder` exists and overwrite is off, or cannot be written.
BatchPredictResult predictRecording(const PixelModel& model, const io::RecordingReader& reader, const std::string& folder,
                                    const BatchPredictOptions& options = {}, const JobControl& job = {});

}  // namespace tof::forest
