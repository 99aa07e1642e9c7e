#pragma once
// Helpers the importer tests share: depth statistics, files written for a test, a small
// generated image-sequence folder, and the message of an expected exception.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "tests/support/test_support.h"

namespace tof::test_import {

namespace fs = std::filesystem;

struct DepthStats {
  double min = 0, median = 0, max = 0, validFraction = 0;
};

inline DepthStats stats(const cv::Mat& depth) {
  std::vector<float> v;
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x)
      if (std::isfinite(depth.at<float>(y, x))) v.push_back(depth.at<float>(y, x));
  DepthStats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  s.median = v[v.size() / 2];
  s.validFraction = static_cast<double>(v.size()) / depth.total();
  return s;
}

inline void copyFile(const std::string& from, const std::string& to) {
  fs::create_directories(fs::path(to).parent_path());
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
}

inline void writeText(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
}

// The bad-input tests break a small generated image-sequence folder (no shared data needed):
// src/depth/0000N.png (16-bit mm, a slanted wall with a box) and src/color/0000N.png.
inline std::string generatedSequence(const test::TempDir& dir, int frames = 3) {
  fs::create_directories(dir.str("src/depth"));
  fs::create_directories(dir.str("src/color"));
  for (int i = 0; i < frames; ++i) {
    cv::Mat mm(120, 160, CV_16UC1), colour(120, 160, CV_8UC3);
    for (int v = 0; v < mm.rows; ++v)
      for (int u = 0; u < mm.cols; ++u) {
        const bool box = std::abs(u - 60 - 10 * i) < 20 && std::abs(v - 60) < 25;
        mm.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(box ? 900 : 1500 + 3 * u);
        colour.at<cv::Vec3b>(v, u) = box ? cv::Vec3b(20, 30, 200) : cv::Vec3b(static_cast<uchar>(u), 120, static_cast<uchar>(v));
      }
    char n[16];
    std::snprintf(n, sizeof n, "%05d.png", i);
    cv::imwrite(dir.str(std::string("src/depth/") + n), mm);
    cv::imwrite(dir.str(std::string("src/color/") + n), colour);
  }
  return dir.str("src");
}

template <class E>
std::string expectThrow(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an exception";
  return {};
}

}  // namespace tof::test_import
