#pragma once
// What is drawn over or instead of a stream's picture: painted labels and the forest's prediction
// blended over it (the 2D view and the 3D view's colours alike), the forest's own maps
// (class probability, margin, uncertainty) and the preprocessing's removed pixels. Plain OpenCV,
// so a test can check every pixel; the GUI keeps the picture under it and recomposes only the
// region a stroke touched.
#include <cstdint>
#include <functional>
#include <opencv2/core/mat.hpp>
#include <vector>

namespace tof::imaging {

/// How one class id is drawn: its colour (B, G, R) and the blend weights of a painted and of a
/// predicted pixel (0: the picture is left as it is; 1: the class colour alone).
struct OverlayClassLook {
  cv::Vec3b colour{0, 0, 0};
  double painted = 0, predicted = 0;
};

/// Every id's look, turned into one 256-entry table per channel and weight: a pixel then costs
/// three table reads instead of three blends in double (the same bytes:
/// round((1 - w) v + w c) for every v).
class OverlayLooks {
 public:
  /// `lookOf(id)` is asked once per id, the first time the id is met.
  explicit OverlayLooks(std::function<OverlayClassLook(std::uint16_t)> lookOf) : lookOf_(std::move(lookOf)) {}

  /// The blend table of `id` as painted (`painted`) or predicted: 3 x 256 bytes (B, G, R), the
  /// result for each picture value; null where the pixel stays as it is.
  const unsigned char* table(std::uint16_t id, bool painted);

 private:
  struct Tables {
    bool known = false;
    int painted = -1, predicted = -1;  // offsets into luts_, -1: not drawn
  };
  int addTable(const cv::Vec3b& colour, double weight);

  std::function<OverlayClassLook(std::uint16_t)> lookOf_;
  std::vector<Tables> ids_;
  std::vector<unsigned char> luts_;
};

/// Blends the overlay into `picture` (CV_8UC3, B G R) inside `region`: at each pixel the painted
/// label where there is one, else the prediction's class (`predicted` may be empty), each with its
/// look. `painted` and `predicted` are CV_16UC1 on the ToF grid. With `owners` (CV_32SC1, the
/// picture's size: the ToF pixel, as a row-major index, each picture pixel shows, -1 for none)
/// the picture is a colour image and each pixel takes the labels of its ToF pixel; without it
/// the labels have the picture's size. Other types or sizes throw InvalidArgumentError.
void composeLabelOverlay(cv::Mat& picture, const cv::Mat& painted, const cv::Mat& predicted, const cv::Mat& owners,
                         OverlayLooks& looks, const cv::Rect& region);

/// The forest's posterior (CV_32FC(classes), per pixel the probability of each class in the
/// model's order) at class `classIndex`: CV_32FC1, NaN where `label` (CV_16UC1, the forest's
/// label image, 0 where it classified nothing) is 0. Empty if `posterior` is; sizes that differ,
/// other types or an index outside the channels throw InvalidArgumentError.
cv::Mat classProbabilityMap(const cv::Mat& posterior, const cv::Mat& label, int classIndex);

/// The forest's margin: per pixel the most likely class's probability less the second's
/// (0: a tie, 1: sure), NaN where `label` is 0; inputs as classProbabilityMap's.
cv::Mat marginMap(const cv::Mat& posterior, const cv::Mat& label);

/// BGR8 picture of a probability or margin map (0 blue .. 1 red), `unclassified` where NaN.
cv::Mat renderForestMap(const cv::Mat& map, cv::Vec3b unclassified);

/// BGR8 picture of the forest's entropy (CV_32FC1 bits): 0 bits (sure) blue to log2(classes)
/// bits (no idea) red, `unclassified` where NaN. `classCount` below 2 counts as 2.
cv::Mat renderUncertainty(const cv::Mat& entropy, int classCount, cv::Vec3b unclassified);

/// The colour (B, G, R) of a pixel the preprocessing removed, by its code in
/// PreprocessResult::removed (core/preprocess's Removed: 1 no depth, 2 low amplitude, 3 jump
/// edge; imaging does not include preprocess, its test holds the two together). Black for 0
/// (kept) and for codes it does not know.
cv::Vec3b removedColour(unsigned char code);

/// Paints, in place, each pixel of `depthPicture` (CV_8UC3) that `removed` (CV_8UC1, the
/// picture's size) marks as removed in its reason's colour; kept pixels (0) stay. An empty
/// `removed` paints nothing; other types or sizes throw InvalidArgumentError.
void paintRemoved(cv::Mat& depthPicture, const cv::Mat& removed);

}  // namespace tof::imaging
