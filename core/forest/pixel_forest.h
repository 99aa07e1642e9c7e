#pragma once
// The per-pixel forest of the first seed: node functions over depth and colour features
// (core/features), trained with the forest engine on the labelled pixels of a set of frames,
// applied to every pixel of the subsampling grid of a frame.
//
// Training draws a pool of FeatureSpec::poolSize random node functions, evaluates them at every
// training pixel once, and lets each node choose the best of ForestSettings::candidateFeatures
// of them (the seed draws fresh functions per node; a pool several times larger than the
// candidate count keeps that randomness and makes retraining on new labels cheap). The model
// keeps only the functions its trees use; prediction evaluates those on demand.
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/evaluation/metrics.h"
#include "core/features/feature_cache.h"
#include "core/features/frame_features.h"
#include "core/forest/forest.h"
#include "core/labels/class_table.h"

namespace tof::forest {

/// Marks a data digest as XXH3-64 of the training feature matrix, seeded with the XXH3-64 of the
/// labels. Digests without it (models before 2026-12-13) are FNV-1a 64 of labels then matrix.
inline constexpr const char* kDataDigestPrefix = "xxh3:";

struct Provenance {
  std::string createdUtc;        ///< ISO 8601
  std::string software;          ///< "tofworkbench <version>"
  std::string dataDigest;        ///< training labels and feature matrix: "xxh3:" + 16 hex digits (kDataDigestPrefix)
  long trainingPixels = 0;
  int trainingFrames = 0;
  double trainingSeconds = 0;    ///< features + forest
  std::vector<std::string> sources;        ///< recordings (and frames) trained on
  std::map<std::string, double> heldOut;   ///< metrics on held-out frames, if any
  /// Out-of-bag accuracy of the training pixels (NaN if unknown): optimistic, since an
  /// out-of-bag pixel's neighbours were in the bag, but available without held-out frames.
  double oobAccuracy = NAN, oobClassAverage = NAN;
};

struct PixelModel {
  features::FeatureSpec spec;
  preprocess::PreprocessSettings preprocess;
  ForestSettings forestSettings;
  labels::ClassTable classes;  ///< the forest's classes in output order (index c = classes()[c])
  std::vector<features::NodeFunction> functions;  ///< the ones the trees read (feature k = functions[k])
  RandomForest forest;
  Provenance provenance;

  int classCount() const { return static_cast<int>(classes.size()); }
};

/// Trains on the labelled pixels (label images are CV_16UC1 class ids on the depth grid, 0 =
/// unlabelled) of the subsampling grid. `classes` names the ids; the model's classes are those
/// that occur in the labels. Fails before any work with InvalidArgumentError when a label image
/// does not match its frame, a label has no class, fewer than two classes have examples, or no
/// labelled pixel has valid depth.
/// With a `cache` (made for `spec` and these frames) only pixels it has not seen are evaluated:
/// the interactive path, where each stroke adds a few hundred pixels to thousands.
PixelModel trainPixelModel(const std::vector<features::FrameFeatures>& frames, const std::vector<cv::Mat>& labels,
                           const labels::ClassTable& classes, const features::FeatureSpec& spec,
                           const preprocess::PreprocessSettings& preprocess, const ForestSettings& settings, const JobControl& job = {},
                           features::FeatureCache* cache = nullptr);

struct PixelPrediction {
  cv::Mat label;      ///< CV_16UC1 class ids on the ToF grid, 0 where there is no valid depth
  cv::Mat posterior;  ///< CV_32FC(C), probabilities per class (zeros where label is 0)
  cv::Mat entropy;    ///< CV_32FC1 bits, NaN where label is 0
  int classified = 0; ///< grid pixels evaluated
};

/// The confusion of `model` over labelled frames (truth: CV_16UC1 class ids, 0 unlabelled; pixels
/// of classes the model does not know are counted as skipped).
evaluation::ConfusionMatrix confusionOn(const PixelModel& model, const std::vector<features::FrameFeatures>& frames,
                                        const std::vector<cv::Mat>& truth);

/// The model's spec without the feature groups its trees do not read, to prepare frames for
/// predicting with it: nothing is computed that the forest does not use (a forest of few trees
/// often reads no FPFH, and FPFH is most of a large frame's preparation). The node functions keep
/// their own offsets, so predictFrame gives the same posteriors on a frame prepared with it as
/// with the model's whole spec.
features::FeatureSpec predictionSpec(const PixelModel& model);

/// Posterior at every grid pixel with valid depth; other pixels of the grid's cells take the
/// value of the cell's grid pixel (so the output has the ToF resolution). On a large frame a
/// model of the default large-frame choice walks the grid coarse to fine (pixel_predict.h). All
/// cores.
PixelPrediction predictFrame(const PixelModel& model, const features::FrameFeatures& frame);

}  // namespace tof::forest
