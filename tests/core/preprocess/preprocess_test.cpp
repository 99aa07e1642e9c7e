// Depth preprocessing: jump edges and low amplitude removed on a step between two planes, and the
// median filter and jump edges against their plain definitions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>
#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/geometry/point_cloud.h"
#include "core/preprocess/preprocess.h"
#include "core/synth/synthetic_rig.h"

namespace tof {
namespace {

TEST(Preprocess, RemovesJumpEdgesLowAmplitudeAndKeepsSurfaces) {
  const CameraModel cam = synth::syntheticRig().tof;
  // Left half a wall at 1 m, right half at 2 m, one column of mixed pixels in between.
  cv::Mat depth(cam.height(), cam.width(), CV_32FC1, cv::Scalar(1.0f));
  depth.colRange(cam.width() / 2, cam.width()).setTo(2.0f);
  depth.col(cam.width() / 2).setTo(1.5f);
  cv::Mat amplitude(depth.size(), CV_16UC1, cv::Scalar(5000));
  amplitude(cv::Rect(0, 0, 10, 10)).setTo(100);
  preprocess::PreprocessSettings s;
  s.medianFilter = false;
  const preprocess::PreprocessResult r = preprocess::preprocessDepth(depth, amplitude, cam, s);
  EXPECT_EQ(r.lowAmplitude, 100);
  EXPECT_TRUE(std::isnan(r.depth.at<float>(5, 5)));
  EXPECT_EQ(r.removed.at<unsigned char>(5, 5), static_cast<unsigned char>(preprocess::Removed::LowAmplitude));
  // The mixed column and its neighbours on both sides are removed; the walls are kept.
  for (int y = 20; y < cam.height() - 20; ++y) {
    EXPECT_TRUE(std::isnan(r.depth.at<float>(y, cam.width() / 2))) << y;
    EXPECT_FALSE(std::isnan(r.depth.at<float>(y, cam.width() / 4)));
    EXPECT_FALSE(std::isnan(r.depth.at<float>(y, 3 * cam.width() / 4)));
  }
  EXPECT_GE(r.jumpEdges, 3 * (cam.height() - 2));
  EXPECT_LE(r.jumpEdges, 4 * cam.height());
  // Switched off, nothing but the missing depth is removed.
  preprocess::PreprocessSettings off;
  off.amplitudeFilter = off.medianFilter = off.jumpEdgeFilter = false;
  const preprocess::PreprocessResult none = preprocess::preprocessDepth(depth, amplitude, cam, off);
  EXPECT_EQ(cv::countNonZero(none.removed), 0);
  EXPECT_THROW(preprocess::preprocessDepth(depth, cv::Mat(3, 3, CV_16UC1), cam, s), InvalidArgumentError);
  s.medianFilter = true;
  s.medianSize = 4;
  EXPECT_THROW(preprocess::preprocessDepth(depth, amplitude, cam, s), InvalidArgumentError);
}

// The median filter against a plain reference (sort the valid neighbours, take the middle one;
// the upper middle for an even count), on noisy depth with holes: the 3x3 fast path and the
// border / hole path must both give exactly that.
TEST(Preprocess, MedianFilterIsTheMedianOfTheValidNeighbours) {
  const CameraModel cam = synth::syntheticRig().tof;
  cv::Mat depth(cam.height(), cam.width(), CV_32FC1);
  cv::RNG rng(7);
  rng.fill(depth, cv::RNG::UNIFORM, 0.5, 2.5);
  for (int i = 0; i < 2000; ++i) depth.at<float>(rng.uniform(0, depth.rows), rng.uniform(0, depth.cols)) = NAN;
  for (const int size : {3, 5}) {
    preprocess::PreprocessSettings s;
    s.amplitudeFilter = s.jumpEdgeFilter = false;
    s.medianSize = size;
    const cv::Mat out = preprocess::preprocessDepth(depth, cv::Mat(), cam, s).depth;
    int checked = 0;
    for (int y = 0; y < depth.rows; ++y)
      for (int x = 0; x < depth.cols; ++x) {
        if (!std::isfinite(depth.at<float>(y, x))) {
          ASSERT_TRUE(std::isnan(out.at<float>(y, x)));
          continue;
        }
        std::vector<float> v;
        for (int yy = std::max(0, y - size / 2); yy <= std::min(depth.rows - 1, y + size / 2); ++yy)
          for (int xx = std::max(0, x - size / 2); xx <= std::min(depth.cols - 1, x + size / 2); ++xx)
            if (std::isfinite(depth.at<float>(yy, xx))) v.push_back(depth.at<float>(yy, xx));
        std::sort(v.begin(), v.end());
        ASSERT_EQ(out.at<float>(y, x), v[v.size() / 2]) << size << " at " << x << "," << y;
        ++checked;
      }
    EXPECT_GT(checked, 20000);
  }
}

// Jump edges against the definition written out plainly (May et al.: the angle at p between its
// line of sight and the segment to any of its eight neighbours below the limit), on blocks of
// random depth with noise and holes: the branch-free inside path and the border path both.
TEST(Preprocess, JumpEdgesAreThoseOfThePlainDefinition) {
  const CameraModel cam = synth::syntheticRig().tof;
  cv::Mat depth(cam.height(), cam.width(), CV_32FC1);
  cv::RNG rng(11);
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      cv::RNG block(static_cast<std::uint64_t>(1 + (y / 9) * 100 + x / 7));
      depth.at<float>(y, x) = static_cast<float>(block.uniform(0.8, 2.5) + rng.gaussian(0.002));
    }
  for (int i = 0; i < 1500; ++i) depth.at<float>(rng.uniform(0, depth.rows), rng.uniform(0, depth.cols)) = NAN;
  preprocess::PreprocessSettings s;
  s.amplitudeFilter = s.medianFilter = false;
  const preprocess::PreprocessResult r = preprocess::preprocessDepth(depth, cv::Mat(), cam, s);
  const cv::Mat points = geometry::backProject(depth, cam);
  const double cos2 = std::pow(std::cos(s.jumpEdgeAngleDeg * M_PI / 180.0), 2);
  int edges = 0, kept = 0;
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      const cv::Vec3f p = points.at<cv::Vec3f>(y, x);
      if (!std::isfinite(p[2])) {
        ASSERT_EQ(r.removed.at<unsigned char>(y, x), static_cast<unsigned char>(preprocess::Removed::NoDepth));
        continue;
      }
      bool edge = false;
      for (int yy = std::max(0, y - 1); yy <= std::min(depth.rows - 1, y + 1); ++yy)
        for (int xx = std::max(0, x - 1); xx <= std::min(depth.cols - 1, x + 1); ++xx) {
          const cv::Vec3f q = points.at<cv::Vec3f>(yy, xx);
          if ((yy == y && xx == x) || !std::isfinite(q[2])) continue;
          const cv::Vec3d pq(q[0] - p[0], q[1] - p[1], q[2] - p[2]);
          const double dot = p[0] * pq[0] + p[1] * pq[1] + p[2] * pq[2];
          edge = edge || dot * dot > cos2 * static_cast<double>(p.dot(p)) * pq.dot(pq);
        }
      ASSERT_EQ(r.removed.at<unsigned char>(y, x), static_cast<unsigned char>(edge ? preprocess::Removed::JumpEdge : preprocess::Removed::Kept)) << x << "," << y;
      ASSERT_EQ(std::isnan(r.depth.at<float>(y, x)), edge) << x << "," << y;
      edges += edge, kept += !edge;
    }
  EXPECT_EQ(r.jumpEdges, edges);
  EXPECT_GT(edges, 3000);  // the block boundaries
  EXPECT_GT(kept, 10000);
}

}  // namespace
}  // namespace tof
