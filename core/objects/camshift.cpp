#include "core/objects/camshift.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/error/errors.h"

namespace tof::objects {

int meanShiftWindow(const cv::Mat& probability, cv::Rect& window, int maxIterations, double epsilon) {
  if (probability.channels() != 1 || probability.empty())
    throw InvalidArgumentError("mean shift needs a single-channel probability image");
  if (window.width <= 0 || window.height <= 0) throw InvalidArgumentError("mean shift: the window has no area");
  const cv::Size size = probability.size();
  const cv::Rect image(0, 0, size.width, size.height);
  cv::Rect cur = window;
  window = window & image;
  const double eps = std::round(std::max(epsilon, 0.0) * std::max(epsilon, 0.0));
  const int iterations = std::max(maxIterations, 1);
  int i = 0;
  for (; i < iterations; ++i) {
    cur = cur & image;
    if (cur == cv::Rect()) cur.x = size.width / 2, cur.y = size.height / 2;
    cur.width = std::max(cur.width, 1);
    cur.height = std::max(cur.height, 1);
    const cv::Moments m = cv::moments(probability(cur));
    if (std::fabs(m.m00) < DBL_EPSILON) break;
    int dx = cvRound(m.m10 / m.m00 - window.width * 0.5);
    int dy = cvRound(m.m01 / m.m00 - window.height * 0.5);
    const int nx = std::min(std::max(cur.x + dx, 0), size.width - cur.width);
    const int ny = std::min(std::max(cur.y + dy, 0), size.height - cur.height);
    dx = nx - cur.x, dy = ny - cur.y;
    cur.x = nx, cur.y = ny;
    if (dx * dx + dy * dy < eps) break;
  }
  window = cur;
  return i;
}

cv::RotatedRect camShiftWindow(const cv::Mat& probability, cv::Rect& window, int maxIterations, double epsilon) {
  constexpr int kTolerance = 10;
  const cv::Size size = probability.size();
  meanShiftWindow(probability, window, maxIterations, epsilon);
  window.x = std::max(0, window.x - kTolerance);
  window.y = std::max(0, window.y - kTolerance);
  window.width += 2 * kTolerance;
  if (window.x + window.width > size.width) window.width = size.width - window.x;
  window.height += 2 * kTolerance;
  if (window.y + window.height > size.height) window.height = size.height - window.y;

  const cv::Moments m = cv::moments(probability(window));
  if (std::fabs(m.m00) < DBL_EPSILON) return cv::RotatedRect();
  const double inv = 1.0 / m.m00;
  const int ixc = cvRound(m.m10 * inv + window.x), iyc = cvRound(m.m01 * inv + window.y);
  const double a = m.mu20 * inv, b = m.mu11 * inv, c = m.mu02 * inv;
  const double square = std::sqrt(4 * b * b + (a - c) * (a - c));
  double theta = std::atan2(2 * b, a - c + square);
  double cs = std::cos(theta), sn = std::sin(theta);
  const double rotateA = std::max(0.0, cs * cs * m.mu20 + 2 * cs * sn * m.mu11 + sn * sn * m.mu02);
  const double rotateC = std::max(0.0, sn * sn * m.mu20 - 2 * cs * sn * m.mu11 + cs * cs * m.mu02);
  double length = std::sqrt(rotateA * inv) * 4, width = std::sqrt(rotateC * inv) * 4;
  if (length < width) {  // at theta 0 or pi/2 length and width may come out exchanged
    std::swap(length, width);
    std::swap(cs, sn);
    theta = CV_PI * 0.5 - theta;
  }
  int t0 = cvRound(std::fabs(length * cs)), t1 = cvRound(std::fabs(width * sn));
  t0 = std::max(t0, t1) + 2;
  window.width = std::min(t0, (size.width - ixc) * 2);
  t0 = cvRound(std::fabs(length * sn)), t1 = cvRound(std::fabs(width * cs));
  t0 = std::max(t0, t1) + 2;
  window.height = std::min(t0, (size.height - iyc) * 2);
  window.x = std::max(0, ixc - window.width / 2);
  window.y = std::max(0, iyc - window.height / 2);
  window.width = std::min(size.width - window.x, window.width);
  window.height = std::min(size.height - window.y, window.height);

  cv::RotatedRect box;
  box.size.height = static_cast<float>(length);
  box.size.width = static_cast<float>(width);
  box.angle = static_cast<float>((CV_PI * 0.5 + theta) * 180.0 / CV_PI);
  while (box.angle < 0) box.angle += 360;
  while (box.angle >= 360) box.angle -= 360;
  if (box.angle >= 180) box.angle -= 180;
  box.center = cv::Point2f(window.x + window.width * 0.5f, window.y + window.height * 0.5f);  // the new window's centre
  return box;
}

}  // namespace tof::objects
