// FPFH of organized clouds: histograms that tell a plane from a sphere, PCL's histograms from the
// organized search, and the large-frame variants on a lattice (the downsampled cloud, SPFH sites,
// AVX2 and SSE kernels bit for bit).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>
#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/features/feature_spec.h"
#include "core/features/frame_features.h"
#include "core/geometry/fpfh.h"
#include "core/geometry/pcl_reference.h"
#include "core/geometry/point_cloud.h"
#include "core/geometry/surface.h"
#include "core/synth/synthetic_rig.h"
#include "tests/core/geometry/analytic_scene.h"
#include "tests/core/geometry/test_clouds.h"

namespace tof {
namespace {

using test::analyticCloud;
using test::planeDepth;
using test::tabletopCloud;

TEST(Fpfh, PlaneAndSphereHistogramsDiffer) {
  const CameraModel cam = synth::syntheticRig().tof;
  const cv::Mat plane = geometry::backProject(planeDepth(cam, Eigen::Vector3d(0, 0, 1), 1.0), cam);
  geometry::SurfaceSettings s;
  s.radius = 0.05;
  const geometry::SurfaceGeometry g = geometry::computeSurface(plane, cam, s);
  const cv::Mat h = geometry::computeFpfh(plane, g.normals, cam, 0.05, 2);
  ASSERT_EQ(h.cols, geometry::kFpfhBins);
  ASSERT_EQ(h.rows, ((cam.height() + 1) / 2) * ((cam.width() + 1) / 2));
  // On a plane every pair has the same angles: each 11-bin group is one spike summing to 100.
  const float* centre = h.ptr<float>((cam.height() / 4) * ((cam.width() + 1) / 2) + cam.width() / 4);
  for (int group = 0; group < 3; ++group) {
    float sum = 0, peak = 0;
    for (int k = 0; k < 11; ++k) sum += centre[group * 11 + k], peak = std::max(peak, centre[group * 11 + k]);
    EXPECT_NEAR(sum, 100.0f, 0.5f);
    EXPECT_GT(peak, 90.0f);
  }
}

TEST(Fpfh, OrganizedSearchGivesPclsHistograms) {
  // The tabletop frame (core/synth object-mix, seed 2, frame 0) on the 88x72 grid and whole.
  CameraModel cam;
  const cv::Mat points = tabletopCloud(cam);
  const geometry::SurfaceGeometry g = geometry::computeSurface(points, cam, geometry::SurfaceSettings{});
  for (int step : {2, 1}) {
    const cv::Mat ours = geometry::computeFpfh(points, g.normals, cam, 0.07, step), pcl = geometry::computeFpfhPcl(points, g.normals, 0.07, step);
    ASSERT_EQ(ours.size(), pcl.size());
    double worst = 0;
    int rows = 0;
    for (int i = 0; i < ours.rows; ++i) {
      ASSERT_EQ(std::isfinite(ours.at<float>(i, 0)), std::isfinite(pcl.at<float>(i, 0))) << i;
      if (!std::isfinite(ours.at<float>(i, 0))) continue;
      worst = std::max(worst, cv::norm(ours.row(i), pcl.row(i), cv::NORM_L1));
      ++rows;
    }
    EXPECT_GT(rows, 20000 / (step * step)) << "step " << step;
    // Of 300 (three histograms of 100): float rounding at bin boundaries; measured 0.0002 (step
    // 2) and 0.038 (step 1). A pair whose first point is chosen otherwise than by PCL's acos
    // comparison (near ties) moves a row by 1-6: 6.5 at step 1 when the ties were not handled.
    EXPECT_LT(worst, 0.1) << "step " << step;
  }
}

/// The large-frame FPFH tests' frame: the analytic 640x480 table-top, its surface on the 1 cm
/// lattice of the classified grid (every 2nd pixel), and the FPFH lattice step of 1 cm.
struct LatticeFpfhFrame {
  CameraModel cam = test::analyticCamera(640, 480);
  cv::Mat points;
  geometry::SurfaceGeometry g;
  int k = 0;
};
LatticeFpfhFrame latticeFpfhFrame() {
  LatticeFpfhFrame f;
  f.points = analyticCloud(f.cam);
  geometry::SurfaceEvaluation e;
  e.latticeSpacing = 0.01;
  e.step = 2;
  f.g = geometry::computeSurface(f.points, f.cam, geometry::SurfaceSettings{}, e);
  features::FeatureSpec spec = features::presetSpec("texture-depth-0.1");
  spec.largeFrames.fpfhSpacing = 0.01;
  f.k = features::fpfhLatticeStep(f.points, f.g.normals, f.cam, spec);
  return f;
}

TEST(Fpfh, OnTheLatticeItIsPclsFpfhOfTheDownsampledCloud) {
  // The large-frame FPFH is the organized FPFH on every k-th pixel: PCL's FPFHEstimation on that
  // downsampled cloud gives the same histograms; beside the dense grid's (every 2nd pixel) at the
  // same points it differs by what the sparser neighbours change.
  const auto [cam, points, g, k] = latticeFpfhFrame();
  EXPECT_EQ(k % 2, 0);
  EXPECT_GE(k, 4);  // about 1 cm at a metre, f = 570: every 6th pixel
  const cv::Mat ours = geometry::computeFpfh(points, g.normals, cam, 0.07, k), pcl = geometry::computeFpfhPcl(points, g.normals, 0.07, k);
  const cv::Mat dense = geometry::computeFpfh(points, g.normals, cam, 0.07, 2);
  ASSERT_EQ(ours.size(), pcl.size());
  const int gw = (points.cols + k - 1) / k, dw = (points.cols + 1) / 2;
  double worst = 0;
  std::vector<double> toDense;
  for (int i = 0; i < ours.rows; ++i) {
    ASSERT_EQ(std::isfinite(ours.at<float>(i, 0)), std::isfinite(pcl.at<float>(i, 0))) << i;
    if (!std::isfinite(ours.at<float>(i, 0))) continue;
    worst = std::max(worst, cv::norm(ours.row(i), pcl.row(i), cv::NORM_L1));
    const int j = (i / gw) * (k / 2) * dw + (i % gw) * (k / 2);
    if (std::isfinite(dense.at<float>(j, 0))) toDense.push_back(cv::norm(ours.row(i), dense.row(j), cv::NORM_L1));
  }
  ASSERT_GT(toDense.size(), 2000u);
  std::sort(toDense.begin(), toDense.end());
  std::printf("[ lattice ] FPFH every %dth pixel: largest L1 to PCL %.4f; to the dense grid's median %.2f, 90%% %.2f (of 300)\n", k, worst,
              toDense[toDense.size() / 2], toDense[toDense.size() * 9 / 10]);
  EXPECT_LT(worst, 0.1);  // float rounding at bin boundaries, as on the dense grid
  EXPECT_LT(toDense[toDense.size() / 2], 15.0);
}

TEST(Fpfh, WithNeighboursFromALatticeEveryGridPointGetsTheLatticesSpfhs) {
  // The large-frame FPFH: rows on the classified grid (every 2nd pixel), neighbours and their
  // SPFHs from the lattice (every k-th pixel). At the grid points that are lattice points it is
  // the lattice's own FPFH (the same neighbours in the same order: bit for bit, so PCL's FPFH of
  // the downsampled cloud, test above); between them each row is a full histogram (three thirds
  // of 100) and close to the dense grid's.
  const auto [cam, points, g, k] = latticeFpfhFrame();
  ASSERT_GE(k, 4);
  const cv::Mat mixed = geometry::computeFpfh(points, g.normals, cam, 0.07, 2, {}, k);
  const cv::Mat lattice = geometry::computeFpfh(points, g.normals, cam, 0.07, k), dense = geometry::computeFpfh(points, g.normals, cam, 0.07, 2);
  ASSERT_EQ(mixed.size(), dense.size());
  const int gw = (points.cols + 1) / 2, lw = (points.cols + k - 1) / k, m = k / 2;
  int onLattice = 0, between = 0;
  std::vector<double> toDense;
  for (int i = 0; i < mixed.rows; ++i) {
    const int gx = i % gw, gy = i / gw;
    ASSERT_EQ(std::isfinite(mixed.at<float>(i, 0)), std::isfinite(dense.at<float>(i, 0))) << i;
    if (!std::isfinite(mixed.at<float>(i, 0))) continue;
    if (gx % m == 0 && gy % m == 0) {
      const int j = (gy / m) * lw + gx / m;
      ASSERT_EQ(std::memcmp(mixed.ptr<float>(i), lattice.ptr<float>(j), geometry::kFpfhBins * sizeof(float)), 0) << i;
      ++onLattice;
    } else {
      for (int third = 0; third < 3; ++third) {
        double sum = 0;
        for (int b = 0; b < 11; ++b) sum += mixed.at<float>(i, third * 11 + b);
        ASSERT_NEAR(sum, 100.0, 1e-3) << i;
      }
      ++between;
    }
    toDense.push_back(cv::norm(mixed.row(i), dense.row(i), cv::NORM_L1));
  }
  EXPECT_GT(onLattice, 1000);
  EXPECT_GT(between, 5 * onLattice);  // (k/2)^2 - 1 of every (k/2)^2
  std::sort(toDense.begin(), toDense.end());
  std::printf("[ lattice ] FPFH on the grid, neighbours every %dth pixel: L1 to the dense grid's median %.2f, 90%% %.2f (of 300)\n", k,
              toDense[toDense.size() / 2], toDense[toDense.size() * 9 / 10]);
  EXPECT_LT(toDense[toDense.size() / 2], 15.0);
  // A lattice step that is not a multiple of the grid's is refused.
  EXPECT_THROW(geometry::computeFpfh(points, g.normals, cam, 0.07, 2, {}, 5), InvalidArgumentError);
}

TEST(Fpfh, EightLanesAndFourLanesGiveTheSameHistogramsBitForBit) {
  // The kernels run AVX-512 or AVX2 where the processor has it and SSE otherwise, the same
  // operations lane by lane: every variant (dense grid, lattice as search surface, SPFH sites)
  // the same bytes. (Sixteen lanes against eight: the test below.)
  const auto [cam, points, g, k] = latticeFpfhFrame();
  if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "this processor has no AVX2: only the SSE kernels run";
  geometry::detail::fpfhMaxLanes = 8;
  struct Case {
    int step, lattice;
    geometry::FpfhLattice how;
  };
  for (const Case& c : {Case{2, 2, geometry::FpfhLattice::SearchSurface}, Case{2, 6, geometry::FpfhLattice::SearchSurface}, Case{2, 6, geometry::FpfhLattice::SpfhSites},
                        Case{3, 3, geometry::FpfhLattice::SearchSurface}}) {
    const cv::Mat wide = geometry::computeFpfh(points, g.normals, cam, 0.07, c.step, {}, c.lattice, c.how);
    geometry::detail::fpfhSseOnly = true;
    const cv::Mat narrow = geometry::computeFpfh(points, g.normals, cam, 0.07, c.step, {}, c.lattice, c.how);
    geometry::detail::fpfhSseOnly = false;
    ASSERT_EQ(wide.size(), narrow.size());
    EXPECT_EQ(std::memcmp(wide.data, narrow.data, wide.total() * wide.elemSize()), 0) << c.step << " " << c.lattice;
  }
  geometry::detail::fpfhMaxLanes = 16;
}

TEST(Fpfh, SixteenLanesAndEightLanesGiveTheSameHistogramsBitForBit) {
  // AVX-512 (sixteen lanes) where the processor has it: the same bytes as AVX2's eight and SSE's
  // four, on the grid (steps 2 and 3, a window that ends mid-vector) and on lattices.
  const auto [cam, points, g, k] = latticeFpfhFrame();
  if (!__builtin_cpu_supports("avx512f") || !__builtin_cpu_supports("avx512dq"))
    GTEST_SKIP() << "this processor has no AVX-512 (F and DQ): the AVX2 and SSE kernels run";
  struct Case {
    int step, lattice;
    geometry::FpfhLattice how;
  };
  for (const Case& c : {Case{2, 2, geometry::FpfhLattice::SearchSurface}, Case{2, 6, geometry::FpfhLattice::SearchSurface}, Case{2, 6, geometry::FpfhLattice::SpfhSites},
                        Case{2, 4, geometry::FpfhLattice::SpfhSites}, Case{3, 3, geometry::FpfhLattice::SearchSurface}}) {
    const cv::Mat sixteen = geometry::computeFpfh(points, g.normals, cam, 0.07, c.step, {}, c.lattice, c.how);
    geometry::detail::fpfhMaxLanes = 8;
    const cv::Mat eight = geometry::computeFpfh(points, g.normals, cam, 0.07, c.step, {}, c.lattice, c.how);
    geometry::detail::fpfhMaxLanes = 4;
    const cv::Mat four = geometry::computeFpfh(points, g.normals, cam, 0.07, c.step, {}, c.lattice, c.how);
    geometry::detail::fpfhMaxLanes = 16;
    ASSERT_EQ(sixteen.size(), eight.size());
    ASSERT_EQ(sixteen.size(), four.size());
    int rows = 0;
    for (int i = 0; i < sixteen.rows; ++i) rows += std::isfinite(sixteen.at<float>(i, 0));
    EXPECT_GT(rows, 1000) << c.step << " " << c.lattice;
    EXPECT_EQ(std::memcmp(sixteen.data, eight.data, sixteen.total() * sixteen.elemSize()), 0) << c.step << " " << c.lattice;
    EXPECT_EQ(std::memcmp(sixteen.data, four.data, sixteen.total() * sixteen.elemSize()), 0) << c.step << " " << c.lattice;
  }
}

TEST(Fpfh, WithSpfhSitesOnALatticeEachSpfhPairsWithTheWholeGrid) {
  // FpfhLattice::SpfhSites: SPFHs only at the lattice points, but each from every grid point in
  // the radius (as dense as the grid's own), and every grid row's FPFH summed over them. Against
  // the dense grid's FPFH it is closer than the lattice as search surface (whose SPFHs have a
  // ninth of the pairs); on a lattice that is the grid itself it is the dense FPFH bit for bit.
  const auto [cam, points, g, k] = latticeFpfhFrame();
  ASSERT_GE(k, 4);
  const cv::Mat dense = geometry::computeFpfh(points, g.normals, cam, 0.07, 2);
  const cv::Mat sites = geometry::computeFpfh(points, g.normals, cam, 0.07, 2, {}, k, geometry::FpfhLattice::SpfhSites);
  const cv::Mat surface = geometry::computeFpfh(points, g.normals, cam, 0.07, 2, {}, k, geometry::FpfhLattice::SearchSurface);
  ASSERT_EQ(sites.size(), dense.size());
  EXPECT_EQ(cv::norm(geometry::computeFpfh(points, g.normals, cam, 0.07, 2, {}, 2, geometry::FpfhLattice::SpfhSites), dense, cv::NORM_L1), 0.0);
  std::vector<double> sitesToDense, surfaceToDense;
  for (int i = 0; i < dense.rows; ++i) {
    ASSERT_EQ(std::isfinite(sites.at<float>(i, 0)), std::isfinite(dense.at<float>(i, 0))) << i;
    if (!std::isfinite(dense.at<float>(i, 0))) continue;
    for (int third = 0; third < 3; ++third) {
      double sum = 0;
      for (int b = 0; b < 11; ++b) sum += sites.at<float>(i, third * 11 + b);
      ASSERT_NEAR(sum, 100.0, 1e-3) << i;
    }
    sitesToDense.push_back(cv::norm(sites.row(i), dense.row(i), cv::NORM_L1));
    surfaceToDense.push_back(cv::norm(surface.row(i), dense.row(i), cv::NORM_L1));
  }
  ASSERT_GT(sitesToDense.size(), 10000u);
  std::sort(sitesToDense.begin(), sitesToDense.end());
  std::sort(surfaceToDense.begin(), surfaceToDense.end());
  const size_t mid = sitesToDense.size() / 2, p90 = sitesToDense.size() * 9 / 10;
  std::printf("[ lattice ] FPFH on the grid, every %dth pixel: L1 to the dense grid's, SPFH sites median %.2f, 90%% %.2f; "
              "lattice as search surface median %.2f, 90%% %.2f (of 300)\n",
              k, sitesToDense[mid], sitesToDense[p90], surfaceToDense[mid], surfaceToDense[p90]);
  EXPECT_LT(sitesToDense[mid], surfaceToDense[mid]);
  EXPECT_LT(sitesToDense[p90], surfaceToDense[p90]);
}

}  // namespace
}  // namespace tof
