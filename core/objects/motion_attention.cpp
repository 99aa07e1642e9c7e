#include "core/objects/motion_attention.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "core/error/errors.h"
#include "core/geometry/point_cloud.h"
#include "core/registration/registration.h"

namespace tof::objects {
namespace {

bool validDepth(float z) { return std::isfinite(z) && z > 0; }

/// The label of `labels` (CV_32S) holding most pixels of `of` (CV_8U), 0 if none.
int mostOverlapping(const cv::Mat& labels, int count, const cv::Mat& of) {
  std::vector<int> votes(static_cast<size_t>(count), 0);
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x)
      if (of.at<uchar>(y, x)) ++votes[static_cast<size_t>(labels.at<int>(y, x))];
  int best = 0, most = 0;
  for (int k = 1; k < count; ++k)
    if (votes[static_cast<size_t>(k)] > most) best = k, most = votes[static_cast<size_t>(k)];
  return best;
}

}  // namespace

void MotionSettings::validate() const {
  auto range = [](const char* name, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi))
      throw InvalidArgumentError(std::string("motion attention: ") + name + " must lie in [" + std::to_string(lo) + ", " +
                                 std::to_string(hi) + "], not " + std::to_string(v));
  };
  range("depthChange", depthChange, 0.001, 1.0);
  range("amplitudeChange", amplitudeChange, 0.01, 1.0);
  range("minPixels", minPixels, 1, 1e7);
  range("depthBand", depthBand, 0.005, 2.0);
  range("grow", grow, 0, 1000);
  range("minProbability", minProbability, 0.0, 1.0);
}

MotionRegion motionAttention(const io::Frame& previous, const io::Frame& current, const Rig& rig, const MotionSettings& st) {
  st.validate();
  if (previous.depth.size() != current.depth.size() || current.depth.empty())
    throw InvalidArgumentError("motion attention: the two frames' depth images differ in size (" + std::to_string(previous.depth.cols) +
                               "x" + std::to_string(previous.depth.rows) + " and " + std::to_string(current.depth.cols) + "x" +
                               std::to_string(current.depth.rows) + ")");
  MotionRegion out;
  const cv::Mat& d0 = previous.depth;
  const cv::Mat& d1 = current.depth;
  const bool amplitude = !previous.amplitude.empty() && previous.amplitude.size() == current.amplitude.size() &&
                         current.amplitude.size() == current.depth.size();
  cv::Mat a0, a1;
  if (amplitude) previous.amplitude.convertTo(a0, CV_32F), current.amplitude.convertTo(a1, CV_32F);
  out.motion = cv::Mat::zeros(d1.size(), CV_8UC1);
  for (int y = 0; y < d1.rows; ++y)
    for (int x = 0; x < d1.cols; ++x) {
      const float z0 = d0.at<float>(y, x), z1 = d1.at<float>(y, x);
      // Only where the current frame has depth, and not where it got farther: the object shown
      // is in front of what it passes, so where it is now came nearer, and where it was (now
      // the background again) went away; that is left out.
      if (!validDepth(z1)) continue;
      if (validDepth(z0) && z1 - z0 > st.depthChange) continue;
      bool moved = !validDepth(z0) || z0 - z1 > st.depthChange;
      if (!moved && amplitude) {
        const float v0 = a0.at<float>(y, x), v1 = a1.at<float>(y, x);
        moved = std::abs(v1 - v0) > st.amplitudeChange * std::max({v0, v1, 1e-6f});
      }
      if (moved) out.motion.at<uchar>(y, x) = 255;
    }
  // The motion detector's initial region: opened against single-pixel noise, the largest part.
  cv::Mat opened;
  cv::morphologyEx(out.motion, opened, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(3, 3)));
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(opened, labels, stats, centroids, 8, CV_32S);
  int largest = 0;
  for (int k = 1; k < n; ++k)
    if (largest == 0 || stats.at<int>(k, cv::CC_STAT_AREA) > stats.at<int>(largest, cv::CC_STAT_AREA)) largest = k;
  if (largest == 0 || stats.at<int>(largest, cv::CC_STAT_AREA) < st.minPixels) {
    out.note = largest == 0 ? "nothing moved" : "only a small region moved (" + std::to_string(stats.at<int>(largest, cv::CC_STAT_AREA)) +
                                                    " pixels, fewer than " + std::to_string(st.minPixels) + ")";
    return out;
  }
  const cv::Mat initial = labels == largest;
  std::vector<float> depths;
  for (int y = 0; y < initial.rows; ++y)
    for (int x = 0; x < initial.cols; ++x)
      if (initial.at<uchar>(y, x)) depths.push_back(d1.at<float>(y, x));
  std::nth_element(depths.begin(), depths.begin() + static_cast<std::ptrdiff_t>(depths.size() / 2), depths.end());
  out.depth = depths[depths.size() / 2];

  // Refinement by depth (and colour, with a calibrated colour camera): the object probability map.
  const cv::Rect initialBox(stats.at<int>(largest, cv::CC_STAT_LEFT), stats.at<int>(largest, cv::CC_STAT_TOP),
                            stats.at<int>(largest, cv::CC_STAT_WIDTH), stats.at<int>(largest, cv::CC_STAT_HEIGHT));
  const cv::Rect search = cv::Rect(initialBox.x - st.grow, initialBox.y - st.grow, initialBox.width + 2 * st.grow,
                                   initialBox.height + 2 * st.grow) &
                          cv::Rect(0, 0, d1.cols, d1.rows);
  // Near the moving region: within `grow` pixels of it (a disc, not its box, whose corners
  // reach onto whatever the object stands on).
  cv::Mat near;
  cv::dilate(initial(search), near, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * st.grow + 1, 2 * st.grow + 1)));
  cv::Mat candidate = cv::Mat::zeros(d1.size(), CV_8UC1);
  for (int y = search.y; y < search.br().y; ++y)
    for (int x = search.x; x < search.br().x; ++x) {
      const float z = d1.at<float>(y, x);
      if (near.at<uchar>(y - search.y, x - search.x) && validDepth(z) && std::abs(z - out.depth) <= st.depthBand)
        candidate.at<uchar>(y, x) = 255;
    }
  if (!current.colour.empty() && !rig.colour.empty() && current.colour.size() == rig.colour.size()) {
    const cv::Mat colour = registration::registerColour(geometry::backProject(d1, rig.tof), rig, current.colour).colour;
    if (!colour.empty() && colour.size() == d1.size()) {
      cv::Mat hsv;
      cv::cvtColor(colour, hsv, cv::COLOR_BGR2HSV);
      const int channels[] = {0, 1};
      const int bins[] = {30, 8};
      const float hue[] = {0, 180}, sat[] = {0, 256};
      const float* ranges[] = {hue, sat};
      cv::Mat hist;
      cv::calcHist(&hsv, 1, channels, initial, hist, 2, bins, ranges);
      cv::normalize(hist, hist, 0, 255, cv::NORM_MINMAX);
      cv::Mat back;
      cv::calcBackProject(&hsv, 1, channels, hist, back, ranges);
      candidate &= back >= static_cast<int>(std::lround(255 * st.minProbability));
      candidate |= initial;  // the moving pixels themselves stay, whatever their colour
    }
  }
  cv::Mat parts;
  const int m = cv::connectedComponents(candidate, parts, 8, CV_32S);
  const int part = mostOverlapping(parts, m, initial);
  if (part == 0) {
    out.note = "the moving region has no depth";
    return out;
  }
  out.mask = parts == part;
  out.pixels = cv::countNonZero(out.mask);
  out.box = cv::boundingRect(out.mask);
  return out;
}

}  // namespace tof::objects
