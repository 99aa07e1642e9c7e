#pragma once
// Labelled object views from a synthetic recording that carries instance truth
// (`tofcli synth --kind tabletop-objects`: instances/NNNNNN.png + instances.json, see
// core/synth/instance_truth.h): every object of every frame is a view of its category, its
// instance named CATEGORY_K (K = 1..4), its view "frame F object ID".
#include <map>
#include <string>
#include <vector>

#include "core/objects/labelled_views.h"

namespace tof::objects {

/// The views of such a recording. With ViewObjects::Truth the object is the instance mask; with
/// Segment, each frame is segmented once and an instance's object is the segmented one that
/// overlaps its mask most and lies at least half on it. Instances with fewer than
/// options.segmentation.minPoints truth pixels (hardly in view), and those without a segmented
/// object, are skipped and counted in `skipped` under a reason. BadInputError naming the file
/// for a missing or broken mask or index. Progress per frame; cancellable between frames.
std::vector<LabelledObject> instanceTruthViews(const std::string& folder, const LabelledViewsOptions& options, const JobControl& job,
                                               std::map<std::string, int>& skipped);

}  // namespace tof::objects
