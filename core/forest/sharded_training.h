#pragma once
// Training one forest on the frames of several processes (issue 25): each process holds a
// contiguous block of the training rows (whole frames, in rank order), computes their features
// and counts; every node's class counts per candidate split are summed over the processes
// (integers, exact), so every process grows the same trees, bit for bit the ones one process
// grows on all the rows: RandomForest::train and trainPixelModel are these functions run by a
// world of one (distributed::singleProcess()).
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/distributed/communicator.h"
#include "core/forest/pixel_forest.h"

namespace tof::forest {

/// The data digest of models trained since 2026-12-24 (Provenance::dataDigest): XXH3-64 over the
/// frames' XXH3-64 digests in order, each of a frame's training feature rows seeded with that of
/// its labels, so that processes holding different frames compute it together.
inline constexpr const char* kFrameDataDigestPrefix = "xxh3-frames:";

/// Trees split across groups of processes (issue 25): the processes of `world` form `count`
/// groups; the `comm` a function is given is this process's group, whose processes hold blocks
/// of ALL the rows (every group reads all the frames), and group g grows trees g, g + count, ...
/// of the forest; the trees are then exchanged, so every process ends with the whole forest, the
/// one a single process grows. count 1: one group, `world` unused.
struct TreeGroups {
  distributed::Communicator* world = nullptr;
  int index = 0, count = 1;
  bool grows(int tree) const { return tree % count == index; }
};

/// Every process of `groups.world` receives the trees the other groups grew (`trees` holds this
/// group's, the rest empty): each group's first process broadcasts them. Collective over the
/// world; `group` is this process's group.
void exchangeTrees(std::vector<Tree>& trees, const TreeGroups& groups, distributed::Communicator& group);

struct ShardedForest {
  RandomForest forest;
  double oobAccuracy = NAN, oobClassAverage = NAN;  ///< over every process's rows
};

/// RandomForest::train over the rows of all processes of `comm`: `shard` is this process's block
/// (global rows after those of the processes before it; it may be empty), `featureCount` the
/// columns. Every class must have examples on some process. Collective.
ShardedForest trainSharded(const TabularData& shard, int featureCount, const ForestSettings& settings,
                           distributed::Communicator& comm, const JobControl& job = {}, const TreeGroups& groups = {});

/// trainPixelModel over the labelled frames of all processes (of the group: TreeGroups): `frames` and `labels` are this
/// process's block of the training frames (in order; at least one). The model, its provenance's
/// digest, pixel and frame counts and out-of-bag figures included, is the same on every process
/// and the same as trainPixelModel's on all the frames (trainingSeconds and createdUtc are this
/// process's). A failure on any process raises SharedFailure on all. Collective.
PixelModel trainPixelModelSharded(const std::vector<features::FrameFeatures>& frames, const std::vector<cv::Mat>& labels,
                                  const labels::ClassTable& classes, const features::FeatureSpec& spec,
                                  const preprocess::PreprocessSettings& preprocess, const ForestSettings& settings,
                                  distributed::Communicator& comm, const JobControl& job = {}, const TreeGroups& groups = {});

}  // namespace tof::forest
