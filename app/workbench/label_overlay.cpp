#include "app/workbench/label_overlay.h"

#include <opencv2/core.hpp>

namespace tof::workbench {

int OverlayLooks::addTable(const cv::Vec3b& colour, double weight) {
  if (weight <= 0) return -1;
  const int at = static_cast<int>(luts_.size());
  luts_.resize(luts_.size() + 3 * 256);
  for (int k = 0; k < 3; ++k)
    for (int v = 0; v < 256; ++v)  // >= 0: rounds as lround
      luts_[static_cast<size_t>(at + 256 * k + v)] = static_cast<unsigned char>((1 - weight) * v + weight * colour[k] + 0.5);
  return at;
}

const unsigned char* OverlayLooks::table(std::uint16_t id, bool painted) {
  if (id >= ids_.size()) ids_.resize(id + 1u);
  Tables& t = ids_[id];
  if (!t.known) {
    t.known = true;
    const OverlayClassLook look = lookOf_(id);
    t.painted = addTable(look.colour, look.painted);
    t.predicted = addTable(look.colour, look.predicted);
  }
  const int at = painted ? t.painted : t.predicted;
  return at < 0 ? nullptr : luts_.data() + at;
}

namespace {

inline void blend(unsigned char* px, const unsigned char* lut) {
  px[0] = lut[px[0]];
  px[1] = lut[256 + px[1]];
  px[2] = lut[512 + px[2]];
}

}  // namespace

void composeLabelOverlay(cv::Mat& picture, const cv::Mat& painted, const cv::Mat& predicted, const cv::Mat& owners,
                         OverlayLooks& looks, const cv::Rect& region) {
  CV_Assert(picture.type() == CV_8UC3 && painted.type() == CV_16UC1);
  CV_Assert(predicted.empty() || (predicted.type() == CV_16UC1 && predicted.size() == painted.size()));
  const cv::Rect r = region & cv::Rect(0, 0, picture.cols, picture.rows);
  if (r.empty()) return;
  // The labels' pixels by row-major index (a continuous copy only if a caller hands a view).
  const cv::Mat pa = painted.isContinuous() ? painted : painted.clone();
  const cv::Mat pr = predicted.empty() || predicted.isContinuous() ? predicted : predicted.clone();
  const auto* paintedIds = pa.ptr<std::uint16_t>();
  const auto* predictedIds = pr.empty() ? nullptr : pr.ptr<std::uint16_t>();
  // Last id's table kept: neighbouring pixels mostly share a class.
  int lastKey = -1;
  const unsigned char* lastLut = nullptr;
  auto lutOf = [&](std::uint16_t id, bool isPainted) {
    const int key = 2 * id + (isPainted ? 1 : 0);
    if (key != lastKey) lastKey = key, lastLut = looks.table(id, isPainted);
    return lastLut;
  };
  if (owners.empty()) {
    CV_Assert(painted.size() == picture.size());
    for (int y = r.y; y < r.y + r.height; ++y) {
      unsigned char* o = picture.ptr<unsigned char>(y);
      const std::uint16_t* p = paintedIds + static_cast<size_t>(y) * pa.cols;
      const std::uint16_t* q = predictedIds ? predictedIds + static_cast<size_t>(y) * pa.cols : nullptr;
      for (int x = r.x; x < r.x + r.width; ++x) {
        const std::uint16_t id = p[x] ? p[x] : q ? q[x] : std::uint16_t{0};
        if (!id) continue;  // unlabelled and unpredicted: the picture as it is
        if (const unsigned char* lut = lutOf(id, p[x] != 0)) blend(o + 3 * x, lut);
      }
    }
    return;
  }
  CV_Assert(owners.type() == CV_32SC1 && owners.size() == picture.size());
  for (int y = r.y; y < r.y + r.height; ++y) {
    unsigned char* o = picture.ptr<unsigned char>(y);
    const int* w = owners.ptr<int>(y);
    for (int x = r.x; x < r.x + r.width; ++x) {
      const int at = w[x];
      if (at < 0) continue;  // no ToF pixel shows here
      const std::uint16_t p = paintedIds[at], id = p ? p : predictedIds ? predictedIds[at] : std::uint16_t{0};
      if (!id) continue;
      if (const unsigned char* lut = lutOf(id, p != 0)) blend(o + 3 * x, lut);
    }
  }
}

}  // namespace tof::workbench
