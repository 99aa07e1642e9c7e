#pragma once
// What the workbench's GUI test and the guide's screenshot driver share: a drag through the 2D
// view, where in a ground-truth image the biggest object is, and where screenshots go.
#include <QDir>
#include <QPoint>
#include <QPointF>
#include <QString>
#include <QTest>
#include <cstdint>
#include <map>
#include <vector>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "widgets/views/frame_image_view.h"

namespace tof::test {

#ifdef TOF_SCREENSHOT_DIR
/// Where a GUI test's screenshot `name` goes: the build tree's screenshots/ (made on first use).
inline QString screenshotPath(const QString& name) {
  QDir().mkpath(TOF_SCREENSHOT_DIR);
  return QString(TOF_SCREENSHOT_DIR) + "/" + name;
}
#endif

/// A left-button drag in the 2D view through pixels of the image it shows (one pixel: a click).
inline void dragThrough(tof::widgets::FrameImageView* view, const std::vector<QPoint>& pixels) {
  auto at = [&](QPoint p) { return view->imageToWidget(QPointF(p)).toPoint(); };
  QTest::mousePress(view, Qt::LeftButton, {}, at(pixels.front()));
  for (size_t i = 1; i < pixels.size(); ++i) QTest::mouseMove(view, at(pixels[i]));
  QTest::mouseRelease(view, Qt::LeftButton, {}, at(pixels.back()));
}

/// The object class (id above background's 1) with the most pixels in a ground-truth image, 0 if none.
inline int largestObjectClass(const cv::Mat& truth) {
  std::map<int, int> area;
  for (int y = 0; y < truth.rows; ++y)
    for (int x = 0; x < truth.cols; ++x) ++area[truth.at<std::uint16_t>(y, x)];
  int object = 0;
  for (const auto& [id, n] : area)
    if (id > 1 && (object == 0 || n > area[object])) object = id;
  return object;
}

/// The pixel of class `cls` farthest from the class's edge, and that distance in `radius`.
inline cv::Point deepestPixelOf(const cv::Mat& truth, int cls, double* radius = nullptr) {
  cv::Mat dist;
  cv::distanceTransform(truth == cls, dist, cv::DIST_L2, 3);
  cv::Point deepest;
  cv::minMaxLoc(dist, nullptr, radius, nullptr, &deepest);
  return deepest;
}

}  // namespace tof::test
