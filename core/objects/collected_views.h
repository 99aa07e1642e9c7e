#pragma once
// The views of objects a user collects in the workbench's learning mode, kept in a project's
// objects/ folder as they are accepted: objects/views.json (format "tofworkbench.object-views",
// version 1: per view its class, the recording's id in the project, the frame, how it was
// collected, and its mask file) and objects/views/NNNNNN.png (the object's mask on the frame's
// depth grid, 255 on the object). A view is the frame's own data under its mask, so nothing is
// copied from the recording; loadCollectedViews makes them LabelledObjects for describing and
// training. Every write is atomic: the mask first, then the list naming it.
#include <functional>
#include <string>
#include <vector>
#include <opencv2/core/mat.hpp>

#include "core/objects/object_database.h"
#include "core/objects/segmentation.h"

namespace tof::objects {

struct CollectedView {
  std::string className;
  std::string recording;  ///< the recording's id in the project
  int frame = 0;
  std::string source;     ///< how it was collected: "marked", "followed", "motion"
  std::string mask;       ///< file name under objects/views/
};

/// objects/views.json of `projectFolder`'s; empty when there is none yet. BadInputError /
/// UnsupportedFormatError naming the file when it is damaged or newer.
std::vector<CollectedView> readCollectedViews(const std::string& projectFolder);
/// Adds a view (mask: CV_8UC1 on the frame's depth grid, non-zero on the object) and returns the
/// list as it is now; InvalidArgumentError for an empty mask or class name.
std::vector<CollectedView> addCollectedView(const std::string& projectFolder, CollectedView view, const cv::Mat& mask);
/// Removes view `index` (its mask file goes too) and returns the list as it is now.
std::vector<CollectedView> removeCollectedView(const std::string& projectFolder, int index);
/// The mask of a view (CV_8UC1); BadInputError naming the file when it is missing or damaged.
cv::Mat readCollectedMask(const std::string& projectFolder, const CollectedView& view);

/// The views as objects with their classes: each view's frame read by `frameOf(recording, frame)`
/// with its rig (`rigOf(recording)`), its object cut out by its mask (objectFromTruthMask with
/// `settings`). Views whose recording or frame cannot be read are skipped and said in `note`.
std::vector<LabelledObject> loadCollectedViews(const std::string& projectFolder, const std::vector<CollectedView>& views,
                                               const std::function<io::Frame(const std::string&, int)>& frameOf,
                                               const std::function<Rig(const std::string&)>& rigOf,
                                               const SegmentationSettings& settings, std::string* note = nullptr);

}  // namespace tof::objects
