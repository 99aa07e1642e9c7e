#pragma once
// "Label next": which frames of a recording the forest is least sure about, and where in them,
// so the next strokes go where they teach the forest most.
#include <opencv2/core/types.hpp>
#include <vector>

#include "core/task/progress.h"

namespace tof::io {
class RecordingReader;
}

namespace tof::forest {

struct PixelModel;

struct FrameUncertainty {
  int frame = 0;
  double meanEntropyBits = 0;    ///< over the classified pixels
  double unsureFraction = 0;     ///< classified pixels above half the largest possible entropy
  cv::Rect worstRegion;          ///< the block of the ToF grid with the highest mean entropy
  double worstRegionBits = 0;
  int classified = 0;
};

/// Predicts each frame of `frames` (all frames if empty; at most `maxFrames`, spread evenly
/// over the recording) and ranks them, the most uncertain first (by mean entropy). Blocks of
/// `blockSize` ToF pixels locate the most uncertain region of each. Progress per frame;
/// CancelledError when cancelled. Frames that cannot be read are skipped.
std::vector<FrameUncertainty> rankFramesForLabelling(const PixelModel& model, const io::RecordingReader& reader,
                                                     std::vector<int> frames = {}, int maxFrames = 200,
                                                     int blockSize = 16, const JobControl& job = {});

}  // namespace tof::forest
