#pragma once
// What the kill writer (tests/kill/kill_writer.cpp) writes and the kill tests expect, from the
// same code: edit k of the painting, rig i, model i, and the import's options.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "core/camera/rig.h"
#include "core/features/feature_spec.h"
#include "core/forest/pixel_forest.h"
#include "core/importers/import_plan.h"
#include "core/labels/label_edit.h"
#include "core/synth/synthetic_rig.h"

namespace tof::killtest {

constexpr int kGridW = 64, kGridH = 48, kFrames = 4;
constexpr const char* kRecording = "r1";

/// Edit k (from 1) of the painting with `seed`: a brush dab or a short stroke of one of three
/// classes (or the eraser) on one of the frames, painted onto `frames` (kFrames label images).
inline labels::LabelEdit paintEdit(std::vector<cv::Mat>& frames, std::uint64_t seed, std::uint64_t k) {
  std::mt19937_64 rng(seed * 1000003u + k);
  const int frame = static_cast<int>(rng() % kFrames);
  const auto value = static_cast<std::uint16_t>(rng() % 4);  // 0: the eraser
  const int radius = static_cast<int>(rng() % 4);
  const cv::Point a(static_cast<int>(rng() % kGridW), static_cast<int>(rng() % kGridH));
  const cv::Point b(a.x + static_cast<int>(rng() % 9) - 4, a.y + static_cast<int>(rng() % 9) - 4);
  labels::LabelEdit e = labels::paintStroke(frames[static_cast<std::size_t>(frame)], {a, b}, radius, value);
  e.frame = frame;
  return e;
}

inline std::vector<cv::Mat> blankFrames() {
  std::vector<cv::Mat> f;
  for (int i = 0; i < kFrames; ++i) f.push_back(cv::Mat::zeros(kGridH, kGridW, CV_16UC1));
  return f;
}

/// Rig i: the synthetic rig named "rig i", with a depth correction that says i too.
inline Rig rigNumber(std::uint64_t i) {
  Rig r = synth::syntheticRig();
  r.name = "rig " + std::to_string(i);
  r.tofDepthCorrection = {1e-4 * static_cast<double>(i % 1000), -2e-5};
  return r;
}

/// Model i: two small trees over two functions; its provenance's software names i.
inline forest::PixelModel modelNumber(std::uint64_t i) {
  forest::PixelModel m;
  m.spec = features::presetSpec("texture-depth-0.1");
  m.forestSettings.maxDepth = 4;
  m.classes.add(labels::ClassInfo{1, "background", {}});
  m.classes.add(labels::ClassInfo{2, "cup", {}});
  features::NodeFunction texL;
  texL.kind = features::FeatureKind::Texture, texL.channel = 0, texL.fn = features::Function::Value, texL.p[0] = 0.05f;
  features::NodeFunction shapeI1;
  shapeI1.kind = features::FeatureKind::Shape, shapeI1.channel = 1, shapeI1.fn = features::Function::Difference;
  shapeI1.p[2] = 0.03f, shapeI1.q[1] = -0.02f;
  m.functions = {texL, shapeI1};
  std::vector<forest::Tree> trees;
  for (int t = 0; t < 16; ++t) {  // enough bytes that a write takes a while
    forest::Tree a;
    a.nodes = {{0, 50.f + t, 1, 2, -1}, {-1, 0, -1, -1, 0}, {1, 0.1f, 3, 4, -1}, {-1, 0, -1, -1, 1}, {-1, 0, -1, -1, 2}};
    a.leaves = {{1, 0}, {0.25f, 0.75f}, {0, 1}};
    a.depth = 2;
    trees.push_back(a);
  }
  m.forest = forest::RandomForest::fromTrees(2, 2, trees);
  m.provenance.software = "kill-writer " + std::to_string(i);
  m.provenance.createdUtc = "2026-12-24T00:00:00Z";
  m.provenance.trainingPixels = static_cast<long>(i);
  return m;
}

/// The import of the test's image folder: 16-bit depth PNGs in millimetres, intrinsics given.
inline importers::ImportOptions importOptions(std::uint64_t i) {
  importers::ImportOptions o;
  o.format = "images";
  o.depthScale = 0.001;
  o.intrinsics = Intrinsics{120, 120, 79.5, 59.5};
  o.name = "import " + std::to_string(i);
  return o;
}

/// The number at the end of "rig 12", "kill-writer 12", "import 12"; -1 for none.
inline long long trailingNumber(const std::string& s) {
  const auto space = s.rfind(' ');
  if (space == std::string::npos || space + 1 >= s.size()) return -1;
  try {
    return std::stoll(s.substr(space + 1));
  } catch (...) {
    return -1;
  }
}

}  // namespace tof::killtest
