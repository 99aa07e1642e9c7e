#pragma once
// Core-internal: which files make each frame of an image-folder recording. Every stream (depth,
// amplitude, confidence, colour, labels) has candidate name patterns, most specific first; the
// first pattern with files wins, and the streams are paired by what '*' matched (or by index).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/importers/import_plan.h"

namespace tof::importers {

std::int64_t secondsToNs(double s);

/// One format's candidate file patterns per stream, most specific first.
struct StreamPatterns {
  std::vector<std::string> depth, amplitude, colour, labels;
  std::vector<std::string> confidence = {"confidence/*.png", "conf/*.png", "*_confidence.png", "*_conf.png", "confidence_*.png"};
};

struct StreamFiles {
  std::string pattern;                       ///< the pattern that found them
  std::map<std::string, std::string> files;  ///< key ('*') -> path
};

struct FrameLayout {
  StreamFiles depth, amplitude, confidence, colour, labels;
};

/// The streams in `folder` by the format's patterns (or the user's, which replace them), or one
/// folder down (derived_frames/, a sensor tool's output) when `folder` has no depth images.
/// UnsupportedFormatError naming the source when neither has; BadInputError for mixed naming
/// conventions or a user pattern that matches nothing.
FrameLayout findFrameLayout(const std::string& source, const std::string& folder, const StreamPatterns& patterns,
                            const ImportOptions& options);

/// plan.frames from a layout: each depth image with the other streams' files of its key (or
/// position); frames missing a stream are left out, with a note. Timestamps from the names, or
/// from the frame rate.
void pairFrames(ImportPlan& plan, const FrameLayout& layout, bool byIndex, double framesPerSecond);

/// YCB-Video: <key>-meta.mat beside <key>-depth.png holds the depth scale and the camera.
void attachYcbMeta(ImportPlan& plan, const FrameLayout& layout);

/// What most image formats do: findFrameLayout (errors naming plan.source), pairFrames, attachYcbMeta.
void planLayoutFrames(ImportPlan& plan, const std::string& folder, const StreamPatterns& patterns,
                      const ImportOptions& options);

}  // namespace tof::importers
