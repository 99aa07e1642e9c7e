#pragma once
// The visual-word codebook of seed 001's dense SIFT: k-means centres of SIFT descriptors of the
// training objects, kept with the model (plain data: a float matrix, JSON or a binary blob).
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "core/objects/object.h"
#include "core/task/progress.h"

namespace tof::objects {

struct DescriptorSettings;

struct Codebook {
  cv::Mat words;           ///< CV_32FC1, one word per row (words x 128 for SIFT)
  std::uint64_t seed = 0;  ///< the seed it was trained with
  int trainedOn = 0;       ///< descriptors k-means saw (after subsampling)

  int size() const { return words.rows; }
  int dimensions() const { return words.cols; }
  bool empty() const { return words.empty(); }
  /// Row index of the word nearest (L2) to `descriptor` (1 x dimensions CV_32F).
  int nearest(const float* descriptor) const;
};

/// Dense SIFT descriptors of an object: cv::SIFT computed at grid keypoints that fall on the
/// colour mask, on the grey colour crop; descriptor width and grid step settings.siftPatchSize
/// and settings.siftStep pixels, or scaled to settings.siftPatchMetres on the object.
/// N x 128 CV_32F; empty when the object has no colour crop or no keypoint lies on its mask.
cv::Mat denseSiftDescriptors(const SegmentedObject& object, const DescriptorSettings& settings);

/// Seed 001's bag of visual words: each row of `descriptors` (N x dimensions CV_32F) votes for its
/// nearest word; the votes normalised to sum 1 (codebook.size() values; all zero when N is 0).
/// What describe(..., DenseSift) returns for an object's denseSiftDescriptors().
std::vector<float> bagOfWords(const cv::Mat& descriptors, const Codebook& codebook);

/// k-means codebook of `words` words from the rows of every matrix in `descriptors` (all CV_32F
/// with the same column count). At most `maxSamples` rows, drawn with `seed`, go into
/// cv::kmeans (KMEANS_PP_CENTERS, 20 iterations or centre shift below 1e-3, one attempt, seeded
/// from `seed` on the calling thread): the same seed and data give the same codebook.
/// InvalidArgumentError for fewer rows than words, words < 1, or mixed column counts.
/// Checks `job` for cancellation before and after the k-means call (which is one call).
Codebook trainCodebook(const std::vector<cv::Mat>& descriptors, int words, std::uint64_t seed,
                       const JobControl& job, int maxSamples = 20000);

/// The whole training step: dense SIFT of every object (progress per object, cancellable
/// between objects), then trainCodebook(..., settings.codebookWords, seed, ...).
Codebook trainCodebookOnObjects(const std::vector<SegmentedObject>& objects, const DescriptorSettings& settings,
                                std::uint64_t seed, const JobControl& job, int maxSamples = 20000);

/// JSON text {"format":"tof-codebook","version":1,"words":K,"dimensions":D,"seed":...,
/// "trainedOn":...,"data":[K*D floats, row-major]}; floats round-trip exactly.
std::string codebookToJson(const Codebook& codebook);
/// Parses codebookToJson()'s text; BadInputError naming `where` and the field that is wrong.
Codebook codebookFromJson(const std::string& text, const std::string& where);

/// Binary: "TOFCBK01", uint32 words, uint32 dimensions, uint64 seed, uint32 trainedOn, then
/// words*dimensions float32, all little-endian.
std::vector<std::uint8_t> codebookToBlob(const Codebook& codebook);
Codebook codebookFromBlob(const std::vector<std::uint8_t>& blob, const std::string& where);

}  // namespace tof::objects
