#include "widgets/common/image_convert.h"

#include <cstring>

namespace tof::widgets {

QImage toQImage(const cv::Mat& m) {
  if (m.empty()) return {};
  if (m.type() == CV_8UC1) {
    QImage img(m.cols, m.rows, QImage::Format_Grayscale8);
    for (int y = 0; y < m.rows; ++y) std::memcpy(img.scanLine(y), m.ptr(y), static_cast<size_t>(m.cols));
    return img;
  }
  if (m.type() != CV_8UC3) return {};
  QImage img(m.cols, m.rows, QImage::Format_RGB888);
  for (int y = 0; y < m.rows; ++y) {
    const auto* in = m.ptr<cv::Vec3b>(y);
    uchar* out = img.scanLine(y);
    for (int x = 0; x < m.cols; ++x) {
      out[3 * x] = in[x][2];
      out[3 * x + 1] = in[x][1];
      out[3 * x + 2] = in[x][0];
    }
  }
  return img;
}

}  // namespace tof::widgets
