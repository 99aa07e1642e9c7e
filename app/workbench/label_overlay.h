#pragma once
// The Labels panel's overlay on the 2D view: painted labels, and the forest's prediction where
// nothing is painted, blended over the picture of any stream. Plain OpenCV, so a test can check
// the pixels it draws; the main window keeps the picture under it and recomposes only the
// region a stroke touched.
#include <cstdint>
#include <functional>
#include <opencv2/core/mat.hpp>
#include <vector>

namespace tof::workbench {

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
/// the labels have the picture's size.
void composeLabelOverlay(cv::Mat& picture, const cv::Mat& painted, const cv::Mat& predicted, const cv::Mat& owners,
                         OverlayLooks& looks, const cv::Rect& region);

}  // namespace tof::workbench
