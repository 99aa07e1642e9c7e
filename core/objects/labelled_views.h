#pragma once
// Labelled object views for training and evaluating the object classifiers: each view becomes a
// SegmentedObject with its class and instance. These sources are read:
//  - the UW RGB-D Object dataset's layout CATEGORY/INSTANCE/NAME_depth.png + NAME.png +
//    NAME_mask.png (a category, an instance or the dataset root; frames read with core/importers
//    format "washington"): class = the category folder, instance = the instance folder;
//  - a synthetic object-views recording (`tofcli synth --kind object-views`, recording.json):
//    frame i shows category i % 7, instance (i / 7) % 4 (the generator's order), the class
//    checked against the frame's ground truth;
//  - a synthetic recording with instance truth (`tofcli synth --kind tabletop-objects`):
//    every object of every frame (instance_views.h);
//  - a UW RGB-D Scenes folder (e.g. table_1: NAME_K.png + NAME_K_depth.png, the boxes in NAME.mat
//    beside the folder or in it): every frame segmented, each detection whose box matches a
//    labelled box (one-to-one, box IoU >= minBoxIoU, as the segmentation scores count them) is a
//    view of the box's category; instance = category_instance. Only ViewObjects::Segment.
// Every view carries its sequence (folder) and frame index, for folds by frame range.
// The object is either the view's truth mask (UW mask / ground-truth class pixels) or what
// segmentObjects() finds that overlaps the truth most (the truth then only names it).
#include <string>
#include <vector>

#include "core/objects/object_database.h"
#include "core/objects/segmentation.h"

namespace tof::objects {

enum class ViewObjects { Truth, Segment };
std::string viewObjectsName(ViewObjects v);           ///< "truth", "segment"
ViewObjects parseViewObjects(const std::string& s);   ///< InvalidArgumentError naming the choices

struct LabelledViewsOptions {
  ViewObjects objects = ViewObjects::Truth;
  SegmentationSettings segmentation;  ///< for Segment, and minPoints / colour crops for Truth
  double minBoxIoU = 0.5;             ///< UW RGB-D Scenes: smallest IoU of a detection's box with a labelled box
};

/// The UW RGB-D Scenes box file of a scene folder (FOLDER/../NAME.mat or FOLDER/NAME.mat for a
/// folder NAME), empty when there is none.
std::string sceneBoxesFile(const std::string& folder);

/// The views of one input (a folder as above). FileNotFoundError / BadInputError naming the
/// input when it is neither; views whose object is missing (empty mask, nothing segmented on
/// it, a labelled box without a detection) are skipped and counted in `note` (for scenes also
/// the detections' precision / recall against the boxes). Progress per view, cancellable between views.
std::vector<LabelledObject> loadLabelledViews(const std::string& input, const LabelledViewsOptions& options,
                                              const JobControl& job = {}, std::string* note = nullptr);

/// The object of a truth mask (CV_8U, non-zero = object, on the depth grid) of a frame: its
/// points, box, axes and colour crop through the rig (as segmentation builds them). An empty
/// mask gives an object with pixelCount 0.
SegmentedObject objectFromTruthMask(const io::Frame& frame, const Rig& rig, const cv::Mat& mask, const SegmentationSettings& settings);

}  // namespace tof::objects
