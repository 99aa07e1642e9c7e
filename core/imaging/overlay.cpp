#include "core/imaging/overlay.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/error/errors.h"
#include "core/imaging/colour_map.h"

namespace tof::imaging {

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

void require(bool ok, const char* what) {
  if (!ok) throw InvalidArgumentError(what);
}

// posterior and label as the forest's maps take them; false: nothing to map (empty posterior).
bool forestInputs(const cv::Mat& posterior, const cv::Mat& label, const char* function) {
  if (posterior.empty()) return false;
  const std::string f = function;
  require(posterior.depth() == CV_32F, (f + " needs a CV_32F posterior").c_str());
  require(label.type() == CV_16UC1, (f + " needs a CV_16UC1 label image").c_str());
  require(label.size() == posterior.size(), (f + ": the label image and the posterior differ in size").c_str());
  return true;
}

}  // namespace

void composeLabelOverlay(cv::Mat& picture, const cv::Mat& painted, const cv::Mat& predicted, const cv::Mat& owners,
                         OverlayLooks& looks, const cv::Rect& region) {
  require(picture.type() == CV_8UC3, "composeLabelOverlay needs a CV_8UC3 picture");
  require(painted.type() == CV_16UC1, "composeLabelOverlay needs CV_16UC1 painted labels");
  require(predicted.empty() || (predicted.type() == CV_16UC1 && predicted.size() == painted.size()),
          "composeLabelOverlay needs a CV_16UC1 prediction of the painted labels' size");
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
    require(painted.size() == picture.size(), "composeLabelOverlay: the labels and the picture differ in size");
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
  require(owners.type() == CV_32SC1 && owners.size() == picture.size(),
          "composeLabelOverlay needs CV_32SC1 owners of the picture's size");
  const int tofPixels = static_cast<int>(pa.total());
  for (int y = r.y; y < r.y + r.height; ++y) {
    unsigned char* o = picture.ptr<unsigned char>(y);
    const int* w = owners.ptr<int>(y);
    for (int x = r.x; x < r.x + r.width; ++x) {
      const int at = w[x];
      if (at < 0 || at >= tofPixels) continue;  // no ToF pixel shows here
      const std::uint16_t p = paintedIds[at], id = p ? p : predictedIds ? predictedIds[at] : std::uint16_t{0};
      if (!id) continue;
      if (const unsigned char* lut = lutOf(id, p != 0)) blend(o + 3 * x, lut);
    }
  }
}

cv::Mat classProbabilityMap(const cv::Mat& posterior, const cv::Mat& label, int classIndex) {
  if (!forestInputs(posterior, label, "classProbabilityMap")) return {};
  const int C = posterior.channels();
  require(classIndex >= 0 && classIndex < C, "classProbabilityMap: the class index is outside the posterior's classes");
  constexpr float unclassified = std::numeric_limits<float>::quiet_NaN();
  cv::Mat value(posterior.size(), CV_32FC1);
  for (int y = 0; y < value.rows; ++y) {
    const float* p = posterior.ptr<float>(y) + classIndex;
    const std::uint16_t* l = label.ptr<std::uint16_t>(y);
    float* v = value.ptr<float>(y);
    for (int x = 0; x < value.cols; ++x, p += C) v[x] = l[x] ? *p : unclassified;
  }
  return value;
}

cv::Mat marginMap(const cv::Mat& posterior, const cv::Mat& label) {
  if (!forestInputs(posterior, label, "marginMap")) return {};
  const int C = posterior.channels();
  constexpr float unclassified = std::numeric_limits<float>::quiet_NaN();
  cv::Mat value(posterior.size(), CV_32FC1);
  // The largest (a) and second largest (b) probability of each pixel of a row, class by class:
  // the pixels are independent, so the loop over them runs without a chain through the classes
  // and without branches (a posterior's order is anyone's guess). Per class as before:
  // if p > a, b = a and a = p; else if p > b, b = p.
  std::vector<float> largest(static_cast<size_t>(value.cols)), second(static_cast<size_t>(value.cols));
  for (int y = 0; y < value.rows; ++y) {
    const float* row = posterior.ptr<float>(y);
    std::fill(largest.begin(), largest.end(), 0.0f);
    std::fill(second.begin(), second.end(), 0.0f);
    float* a = largest.data();
    float* b = second.data();
    for (int k = 0; k < C; ++k) {
      const float* p = row + k;
      for (int x = 0; x < value.cols; ++x) {
        const float q = p[static_cast<size_t>(x) * C];
        const bool top = q > a[x];
        const float runnerUp = top ? a[x] : q;
        a[x] = top ? q : a[x];
        b[x] = runnerUp > b[x] ? runnerUp : b[x];
      }
    }
    const std::uint16_t* l = label.ptr<std::uint16_t>(y);
    float* v = value.ptr<float>(y);
    for (int x = 0; x < value.cols; ++x) v[x] = l[x] ? a[x] - b[x] : unclassified;  // 0: not classified (no depth)
  }
  return value;
}

cv::Mat renderForestMap(const cv::Mat& map, cv::Vec3b unclassified) { return renderDepth(map, {0.0, 1.0}, unclassified); }

cv::Mat renderUncertainty(const cv::Mat& entropy, int classCount, cv::Vec3b unclassified) {
  return renderDepth(entropy, {0.0, std::log2(std::max(2, classCount))}, unclassified);
}

cv::Vec3b removedColour(unsigned char code) {
  switch (code) {
    case 1: return {255, 0, 255};  // no depth: magenta, as invalid depth everywhere
    case 2: return {160, 60, 0};   // low amplitude: blue
    case 3: return {0, 215, 255};  // jump edge: yellow
    default: return {0, 0, 0};
  }
}

void paintRemoved(cv::Mat& depthPicture, const cv::Mat& removed) {
  if (removed.empty()) return;
  require(depthPicture.type() == CV_8UC3, "paintRemoved needs a CV_8UC3 picture");
  require(removed.type() == CV_8UC1, "paintRemoved needs a CV_8UC1 removed image");
  require(removed.size() == depthPicture.size(), "paintRemoved: the removed image and the picture differ in size");
  std::array<cv::Vec3b, 256> colours;
  for (int code = 0; code < 256; ++code) colours[static_cast<size_t>(code)] = removedColour(static_cast<unsigned char>(code));
  for (int y = 0; y < removed.rows; ++y) {
    const unsigned char* why = removed.ptr<unsigned char>(y);
    auto* o = depthPicture.ptr<cv::Vec3b>(y);
    for (int x = 0; x < removed.cols; ++x)
      if (why[x]) o[x] = colours[why[x]];
  }
}

}  // namespace tof::imaging
