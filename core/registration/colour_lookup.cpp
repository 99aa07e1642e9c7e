#include "core/registration/colour_lookup.h"

#include <cmath>

#include "core/error/errors.h"

namespace tof {

void lookUpColour(const cv::Mat& points, const ColourCamera& camera, const cv::Mat& colourImage, cv::Mat& colourOut,
                  cv::Mat& validOut) {
  if (points.type() != CV_32FC3) throw InvalidArgumentError("lookUpColour needs a CV_32FC3 organized cloud");
  if (colourImage.type() != CV_8UC3 || colourImage.cols != camera.camera.width() ||
      colourImage.rows != camera.camera.height())
    throw InvalidArgumentError("colour image does not match colour camera '" + camera.camera.name() + "'");
  colourOut.create(points.size(), CV_8UC3);
  colourOut.setTo(cv::Scalar(0, 0, 0));
  validOut.create(points.size(), CV_8UC1);
  validOut.setTo(0);
  for (int y = 0; y < points.rows; ++y) {
    const auto* p = points.ptr<cv::Vec3f>(y);
    for (int x = 0; x < points.cols; ++x) {
      if (!std::isfinite(p[x][2])) continue;
      const Eigen::Vector3d pc = camera.colourFromTof * Eigen::Vector3d(p[x][0], p[x][1], p[x][2]);
      Eigen::Vector2d px;
      if (!camera.camera.project(pc, px)) continue;
      const long u = std::lround(px.x()), v = std::lround(px.y());
      if (u < 0 || v < 0 || u >= colourImage.cols || v >= colourImage.rows) continue;
      colourOut.at<cv::Vec3b>(y, x) = colourImage.at<cv::Vec3b>(static_cast<int>(v), static_cast<int>(u));
      validOut.at<std::uint8_t>(y, x) = 255;
    }
  }
}

}  // namespace tof
