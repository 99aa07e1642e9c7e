// Surface geometry of organized clouds: normals, curvature and moment invariants of surfaces
// whose answers are known in closed form (a tilted plane, a sphere), both neighbourhoods, against
// PCL, and on a metric lattice for large frames (FPFH: fpfh_test.cpp; preprocessing:
// tests/core/preprocess/preprocess_test.cpp).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>
#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/geometry/pcl_reference.h"
#include "core/synth/generator.h"
#include "core/geometry/point_cloud.h"
#include "core/geometry/surface.h"
#include "core/preprocess/preprocess.h"
#include "core/synth/synthetic_rig.h"
#include "tests/core/geometry/analytic_scene.h"
#include "tests/core/geometry/test_clouds.h"
#include "tests/support/test_support.h"
#include "core/features/feature_spec.h"
#include "core/features/frame_features.h"
#include "core/importers/import_plan.h"
#include <tbb/task_arena.h>
#include <cstring>

namespace tof {
namespace {

using test::analyticCloud;
using test::planeDepth;
using test::tabletopCloud;

TEST(Surface, TiltedPlaneHasItsNormalAndNoCurvatureWithBothNeighbourhoods) {
  const CameraModel cam = synth::syntheticRig().tof;
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.2, -1).normalized();  // faces the camera
  const cv::Mat points = geometry::backProject(planeDepth(cam, -n, 1.2), cam);
  for (geometry::Neighbourhood method : {geometry::Neighbourhood::Exact, geometry::Neighbourhood::IntegralImage}) {
    geometry::SurfaceSettings s;
    s.radius = 0.05;
    s.neighbourhood = method;
    const geometry::SurfaceGeometry g = geometry::computeSurface(points, cam, s);
    for (int y = 10; y < points.rows - 10; y += 7)
      for (int x = 10; x < points.cols - 10; x += 7) {
        const cv::Vec3f nn = g.normals.at<cv::Vec3f>(y, x);
        ASSERT_GT(nn.dot(cv::Vec3f(static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z()))), 0.9999f)
            << x << "," << y;
        EXPECT_LT(g.shape.at<cv::Vec4f>(y, x)[0], 1e-4f);  // curvature
        EXPECT_NEAR(g.shape.at<cv::Vec4f>(y, x)[3], 0.0f, 1e-12f);  // I3 = det = 0 on a plane
        // The rotation carries the image-plane normal onto the surface normal.
        const float* R = g.rotation.ptr<float>(y) + 9 * x;
        EXPECT_NEAR(-R[2], nn[0], 1e-5);
        EXPECT_NEAR(-R[5], nn[1], 1e-5);
        EXPECT_NEAR(-R[8], nn[2], 1e-5);
      }
  }
}

TEST(Surface, SmallestEigenpairAgreesWithEigensSolverOrDeclines) {
  // Covariances of planar, curved, line-like and isotropic neighbourhoods (random rotations of
  // diagonal matrices): Newton's eigenpair matches Eigen's solver wherever it answers, and it
  // answers for every neighbourhood that has a surface (smallest eigenvalue well apart).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-1, 1);
  int answered = 0, surfaces = 0;
  std::vector<double> all;  // every matrix, for the batched solver below
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Matrix3d Q = Eigen::Quaterniond(uni(rng), uni(rng), uni(rng), uni(rng)).normalized().toRotationMatrix();
    const double scale = std::pow(10.0, -2 - 3 * (uni(rng) + 1) / 2);  // 1e-2 .. 1e-5 m^2
    Eigen::Vector3d ev(std::abs(uni(rng)), 1 + std::abs(uni(rng)), 1 + 2 * std::abs(uni(rng)));
    if (i % 4 == 0) ev[0] *= 1e-4;                        // flat
    if (i % 4 == 1) ev[0] = ev[1] * (1 - 1e-9);           // a line: the two smallest equal
    if (i % 4 == 2) ev = Eigen::Vector3d(1, 1, 1);        // isotropic
    const Eigen::Matrix3d C = Q * (scale * ev).asDiagonal() * Q.transpose();
    const double c[6] = {C(0, 0), C(1, 1), C(2, 2), C(0, 1), C(0, 2), C(1, 2)};
    all.insert(all.end(), c, c + 6);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
    const bool separated = es.eigenvalues()[1] - es.eigenvalues()[0] > 1e-3 * es.eigenvalues()[2];
    surfaces += separated;
    double l = 0, v[3];
    if (!geometry::smallestEigenpair(c, l, v)) {
      EXPECT_FALSE(separated) << i;
      continue;
    }
    ++answered;
    EXPECT_NEAR(l, std::max(0.0, es.eigenvalues()[0]), 1e-9 * es.eigenvalues()[2]) << i;
    if (separated) {
      const Eigen::Vector3d e = es.eigenvectors().col(0);
      EXPECT_GT(std::abs(e.dot(Eigen::Vector3d(v[0], v[1], v[2]))), 1 - 1e-9) << i;
    }
  }
  EXPECT_GE(answered, surfaces);
  EXPECT_GT(surfaces, 900);

  // The batched solver (Newton iterations of several matrices interleaved) answers exactly as
  // one at a time, also for a zero and a NaN matrix and a count that is not a multiple of its groups.
  for (double z : {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, std::nan(""), 1.0, 1.0, 0.0, 0.0, 0.0, 1e-3, 2e-3, 3e-3, 0.0, 0.0, 0.0}) all.push_back(z);
  const int n = static_cast<int>(all.size() / 6);
  std::vector<double> lambda(static_cast<size_t>(n), -1), v(3 * static_cast<size_t>(n), -1);
  std::vector<unsigned char> ok(static_cast<size_t>(n), 2);
  geometry::smallestEigenpairs(n, all.data(), lambda.data(), v.data(), ok.data());
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<size_t>(i);
    double l = -1, e[3] = {-1, -1, -1};
    const bool one = geometry::smallestEigenpair(&all[6 * k], l, e);
    ASSERT_EQ(ok[k] != 0, one) << i;
    if (!one) continue;
    ASSERT_EQ(lambda[k], l) << i;
    for (int j = 0; j < 3; ++j) ASSERT_EQ(v[3 * k + static_cast<size_t>(j)], e[j]) << i;
  }
}

TEST(Surface, RotationOntoTheSurfaceIsTheShortestOneAndARotation) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-1, 1);
  for (int i = 0; i < 500; ++i) {
    Eigen::Vector3d n(uni(rng), uni(rng), -std::abs(uni(rng)) - 1e-3);
    if (i == 0) n = Eigen::Vector3d(0, 0, 1);  // facing away: no shortest rotation, one is picked
    n.normalize();
    const float nf[3] = {static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z())};
    float R[9];
    geometry::rotationOntoSurface(nf, R);
    Eigen::Matrix3d M;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) M(r, c) = R[r * 3 + c];
    EXPECT_LT((M * M.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-5) << i;
    EXPECT_NEAR(M.determinant(), 1.0, 1e-5) << i;
    EXPECT_LT((M * Eigen::Vector3d(0, 0, -1) - n).norm(), 1e-5) << i;
    if (i == 0) continue;
    // The shortest rotation: Eigen's quaternion between the two vectors.
    const Eigen::Matrix3d ref = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d(0, 0, -1), n).toRotationMatrix();
    EXPECT_LT((M - ref).norm(), 1e-5) << i;
  }
}

TEST(Surface, SphereCurvatureAndInvariantsMatchTheory) {
  // Points of a sphere of radius 0.2 m at 1 m, its near cap filling the centre of the image.
  const CameraModel cam = synth::syntheticRig().tof;
  const cv::Mat rays = geometry::rayMap(cam);
  const Eigen::Vector3d c(0, 0, 1.0);
  const double R = 0.2;
  cv::Mat depth(cam.height(), cam.width(), CV_32FC1, cv::Scalar(NAN));
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      const cv::Vec3f r = rays.at<cv::Vec3f>(y, x);
      const Eigen::Vector3d d = Eigen::Vector3d(r[0], r[1], r[2]).normalized();
      const double b = d.dot(c), disc = b * b - c.squaredNorm() + R * R;
      if (disc > 0) depth.at<float>(y, x) = static_cast<float>((b - std::sqrt(disc)) * d.z());
    }
  const cv::Mat points = geometry::backProject(depth, cam);
  geometry::SurfaceSettings s;
  s.radius = 0.03;
  const geometry::SurfaceGeometry g = geometry::computeSurface(points, cam, s);
  const int x = cam.width() / 2, y = cam.height() / 2;
  const cv::Vec3f nn = g.normals.at<cv::Vec3f>(y, x);
  EXPECT_NEAR(nn[2], -1.0f, 1e-3f);
  // A spherical cap of half-width a (a ~ r) has curvature ~ a^2 / (8 R^2) relative to its spread;
  // for a uniform disc sample: lambda_min/lambda_sum ~ (a^4 / 180 R^2) / (a^2 / 2) = a^2 / (90 R^2).
  const float curvature = g.shape.at<cv::Vec4f>(y, x)[0];
  EXPECT_GT(curvature, 0.0003f);
  EXPECT_LT(curvature, 0.01f);
  // I1 = trace of the covariance = mean squared distance from the centroid, ~ r^2 / 2 for a disc.
  EXPECT_NEAR(g.shape.at<cv::Vec4f>(y, x)[1], 0.03 * 0.03 / 2, 0.3 * 0.03 * 0.03 / 2);
  // Where there is no depth (the image corner misses the sphere) there is no geometry at all,
  // whichever neighbourhood (the outputs are not pre-filled; each pixel writes its own).
  for (const geometry::Neighbourhood nb : {geometry::Neighbourhood::Exact, geometry::Neighbourhood::IntegralImage}) {
    s.neighbourhood = nb;
    const geometry::SurfaceGeometry h = geometry::computeSurface(points, cam, s);
    ASSERT_TRUE(std::isnan(depth.at<float>(0, 0)));
    for (int py = 0; py < depth.rows; ++py)
      for (int px = 0; px < depth.cols; ++px) {
        if (!std::isnan(depth.at<float>(py, px))) continue;
        for (int k = 0; k < 3; ++k) ASSERT_TRUE(std::isnan(h.normals.at<cv::Vec3f>(py, px)[k])) << px << "," << py;
        for (int k = 0; k < 4; ++k) ASSERT_TRUE(std::isnan(h.shape.at<cv::Vec4f>(py, px)[k])) << px << "," << py;
        for (int k = 0; k < 9; ++k) ASSERT_TRUE(std::isnan(h.rotation.ptr<float>(py)[9 * px + k])) << px << "," << py;
      }
    EXPECT_FALSE(std::isnan(h.rotation.ptr<float>(y)[9 * x]));
  }
}

TEST(Surface, IntegralImageNormalsAgreeWithExactOnesAwayFromEdges) {
  const CameraModel cam = synth::syntheticRig().tof;
  const cv::Mat points = geometry::backProject(planeDepth(cam, Eigen::Vector3d(-0.1, 0.4, 1).normalized(), 1.0), cam);
  geometry::SurfaceSettings exact, fast;
  fast.neighbourhood = geometry::Neighbourhood::IntegralImage;
  const geometry::SurfaceGeometry a = geometry::computeSurface(points, cam, exact), b = geometry::computeSurface(points, cam, fast);
  EXPECT_LT(geometry::medianNormalAngleDeg(a.normals, b.normals), 0.01);
}

TEST(Surface, RefusesBadSettingsAndMismatchedClouds) {
  const CameraModel cam = synth::syntheticRig().tof;
  geometry::SurfaceSettings s;
  s.radius = 0;
  EXPECT_THROW(geometry::computeSurface(cv::Mat(cam.height(), cam.width(), CV_32FC3), cam, s), InvalidArgumentError);
  EXPECT_THROW(geometry::computeSurface(cv::Mat(10, 10, CV_32FC3), cam, geometry::SurfaceSettings{}), InvalidArgumentError);
}

TEST(Surface, ExactNeighbourhoodGivesPclsKdTreeNormalsOnARealisticFrame) {
  CameraModel cam;
  const cv::Mat points = tabletopCloud(cam);
  const geometry::SurfaceGeometry g = geometry::computeSurface(points, cam, geometry::SurfaceSettings{});
  const cv::Mat pcl = geometry::pclNormals(points, geometry::PclNormalMethod::KdTreeRadius, 0.07);
  // Same sphere, same PCA: the same normals (float rounding only).
  EXPECT_LT(geometry::medianNormalAngleDeg(g.normals, pcl), 0.01);
  geometry::SurfaceSettings fast;
  fast.neighbourhood = geometry::Neighbourhood::IntegralImage;
  // The box window mixes surfaces at depth edges; away from them it agrees (measured 0.98 deg).
  EXPECT_LT(geometry::medianNormalAngleDeg(g.normals, geometry::computeSurface(points, cam, fast).normals), 2.0);
}

/// The exact neighbourhood's plain definition at one pixel: the points of its (capped) window
/// whose float squared distance is below the double radius squared, their covariance in double.
bool plainSphereCovariance(const cv::Mat& points, const CameraModel& cam, const geometry::SurfaceSettings& s, int x, int y, double c[6]) {
  const cv::Vec3f p = points.at<cv::Vec3f>(y, x);
  int hx = 1, hy = 1;
  geometry::sphereWindow(s.radius, cam.intrinsics().fx, cam.intrinsics().fy, p[0], p[1], p[2], s.maxWindowHalf, hx, hy);
  double n = 0, m[3] = {0, 0, 0}, mm[6] = {0, 0, 0, 0, 0, 0};
  for (int yy = std::max(0, y - hy); yy <= std::min(points.rows - 1, y + hy); ++yy)
    for (int xx = std::max(0, x - hx); xx <= std::min(points.cols - 1, x + hx); ++xx) {
      const cv::Vec3f q = points.at<cv::Vec3f>(yy, xx);
      const float dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
      if (!(dx * dx + dy * dy + dz * dz < s.radius * s.radius)) continue;
      const double d[3] = {dx, dy, dz};
      n += 1;
      for (int k = 0; k < 3; ++k) m[k] += d[k];
      mm[0] += d[0] * d[0], mm[1] += d[1] * d[1], mm[2] += d[2] * d[2], mm[3] += d[0] * d[1], mm[4] += d[0] * d[2], mm[5] += d[1] * d[2];
    }
  if (n < s.minNeighbours) return false;
  const int a[6] = {0, 1, 2, 0, 0, 1}, b[6] = {0, 1, 2, 1, 2, 2};
  for (int k = 0; k < 6; ++k) c[k] = mm[k] / n - (m[a[k]] / n) * (m[b[k]] / n);
  return true;
}

TEST(Surface, ExactNeighbourhoodMomentsAreThoseOfAPlainSumOverTheSphere) {
  // Every 7th pixel of a synthetic tabletop frame (core/synth object-mix, seed 2), with the
  // default window cap and with a cap small enough that windows cut the sphere (then a window's
  // last, partial group of four columns must stop at its edge).
  CameraModel cam;
  const cv::Mat points = tabletopCloud(cam);
  for (int cap : {30, 6}) {
    geometry::SurfaceSettings s;
    s.maxWindowHalf = cap;
    const geometry::SurfaceGeometry g = geometry::computeSurface(points, cam, s);
    int compared = 0;
    double worstI1 = 0, worstI2 = 0;
    for (int i = 0; i < points.rows * points.cols; i += 7) {
      const int x = i % points.cols, y = i / points.cols;
      if (!std::isfinite(points.at<cv::Vec3f>(y, x)[2])) continue;
      double c[6];
      const bool has = plainSphereCovariance(points, cam, s, x, y, c);
      const cv::Vec4f shape = g.shape.at<cv::Vec4f>(y, x);
      ASSERT_EQ(has, std::isfinite(shape[1])) << "pixel " << x << "," << y << " cap " << cap;
      if (!has) continue;
      const double i1 = c[0] + c[1] + c[2];
      const double i2 = c[0] * c[1] + c[1] * c[2] + c[2] * c[0] - c[3] * c[3] - c[4] * c[4] - c[5] * c[5];
      worstI1 = std::max(worstI1, std::abs(shape[1] - i1) / i1);
      worstI2 = std::max(worstI2, std::abs(shape[2] - i2) / i2);
      ++compared;
    }
    EXPECT_GT(compared, 3000) << "cap " << cap;
    // Float sums of a row's offsets, float storage: measured 1.0e-7 (I1) and 3.4e-7 (I2) at
    // worst; a window's partial last group read past its edge gives 0.38 and 0.77 at cap 6.
    EXPECT_LT(worstI1, 1e-6) << "cap " << cap;
    EXPECT_LT(worstI2, 1e-5) << "cap " << cap;
  }
}


// ---- Large frames (issue 19): the exact sphere on a metric lattice, FPFH on a lattice ----

bool sameBytes(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int y = 0; y < a.rows; ++y)
    if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) return false;
  return true;
}

bool sameGeometry(const geometry::SurfaceGeometry& a, const geometry::SurfaceGeometry& b) {
  return sameBytes(a.normals, b.normals) && sameBytes(a.shape, b.shape) && sameBytes(a.rotation, b.rotation) &&
         a.withoutNormal == b.withoutNormal;
}

TEST(SurfaceLattice, StrideOneIsTheExactSphereBitForBitAndTheGridItsPixels) {
  CameraModel cam;
  const cv::Mat points = tabletopCloud(cam);
  geometry::SurfaceSettings s;
  const geometry::SurfaceGeometry exact = geometry::computeSurface(points, cam, s);
  geometry::SurfaceEvaluation fine;
  fine.latticeSpacing = 1e-4;  // under a pixel everywhere: stride 1
  EXPECT_TRUE(sameGeometry(exact, geometry::computeSurface(points, cam, s, fine)));
  geometry::SurfaceEvaluation grid;
  grid.step = 2;
  const geometry::SurfaceGeometry g = geometry::computeSurface(points, cam, s, grid);
  int onGrid = 0;
  for (int y = 0; y < points.rows; ++y)
    for (int x = 0; x < points.cols; ++x) {
      const bool mine = x % 2 == 0 && y % 2 == 0;
      const cv::Vec4f a = exact.shape.at<cv::Vec4f>(y, x), b = g.shape.at<cv::Vec4f>(y, x);
      if (mine) {
        ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << x << "," << y;
        onGrid += std::isfinite(a[0]);
      } else {
        ASSERT_TRUE(std::isnan(b[0]) && std::isnan(g.normals.at<cv::Vec3f>(y, x)[0]) && std::isnan(g.rotation.ptr<float>(y)[9 * x]));
      }
    }
  EXPECT_GT(onGrid, 5000);
}

/// The lattice's plain definition at one pixel: every sample (i k, j k) of the exact sphere's window
/// (capped at maxWindowHalf pixels) whose float squared distance is below the radius squared.
bool plainLatticeCovariance(const cv::Mat& points, const CameraModel& cam, const geometry::SurfaceSettings& s, double spacing, int x, int y,
                            double c[6], int& count) {
  const cv::Vec3f p = points.at<cv::Vec3f>(y, x);
  int hx = 1, hy = 1;
  geometry::sphereWindow(s.radius, cam.intrinsics().fx, cam.intrinsics().fy, p[0], p[1], p[2], s.maxWindowHalf, hx, hy);
  const int k = geometry::latticeStride(spacing, cam.intrinsics().fx, p[2], std::min(hx, hy));
  double n = 0, m[3] = {0, 0, 0}, mm[6] = {0, 0, 0, 0, 0, 0};
  for (int yy = std::max(0, y - hy); yy <= std::min(points.rows - 1, y + hy); ++yy)
    for (int xx = std::max(0, x - hx); xx <= std::min(points.cols - 1, x + hx); ++xx) {
      if (xx % k != 0 || yy % k != 0) continue;
      const cv::Vec3f q = points.at<cv::Vec3f>(yy, xx);
      const float dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
      if (!(dx * dx + dy * dy + dz * dz < s.radius * s.radius)) continue;
      const double d[3] = {dx, dy, dz};
      n += 1;
      for (int i = 0; i < 3; ++i) m[i] += d[i];
      mm[0] += d[0] * d[0], mm[1] += d[1] * d[1], mm[2] += d[2] * d[2], mm[3] += d[0] * d[1], mm[4] += d[0] * d[2], mm[5] += d[1] * d[2];
    }
  count = static_cast<int>(n);
  if (n < s.minNeighbours) return false;
  const int a[6] = {0, 1, 2, 0, 0, 1}, b[6] = {0, 1, 2, 1, 2, 2};
  for (int i = 0; i < 6; ++i) c[i] = mm[i] / n - (m[a[i]] / n) * (m[b[i]] / n);
  return true;
}

TEST(SurfaceLattice, MomentsAreThoseOfAPlainSumOverTheSampledSphere) {
  // Every 61st pixel of the analytic tabletop at 640x480 and 1280x720: no sample inside the sphere
  // may be missed or counted twice, whichever kernel (four or eight columns at a time) runs.
  for (int width : {640, 1280}) {
    const CameraModel cam = test::analyticCamera(width, width == 640 ? 480 : 720);
    const cv::Mat points = analyticCloud(cam);
    geometry::SurfaceSettings s;
    geometry::SurfaceEvaluation e;
    e.latticeSpacing = 0.01;
    const geometry::SurfaceGeometry g = geometry::computeSurface(points, cam, s, e);
    int compared = 0, minCount = 1 << 30;
    double worstI1 = 0, worstI2 = 0;
    for (int i = 0; i < points.rows * points.cols; i += 61) {
      const int x = i % points.cols, y = i / points.cols;
      if (!std::isfinite(points.at<cv::Vec3f>(y, x)[2])) continue;
      double c[6];
      int count = 0;
      const bool has = plainLatticeCovariance(points, cam, s, e.latticeSpacing, x, y, c, count);
      const cv::Vec4f shape = g.shape.at<cv::Vec4f>(y, x);
      ASSERT_EQ(has, std::isfinite(shape[1])) << "pixel " << x << "," << y;
      if (!has) continue;
      const double i1 = c[0] + c[1] + c[2];
      const double i2 = c[0] * c[1] + c[1] * c[2] + c[2] * c[0] - c[3] * c[3] - c[4] * c[4] - c[5] * c[5];
      worstI1 = std::max(worstI1, std::abs(shape[1] - i1) / i1);
      worstI2 = std::max(worstI2, std::abs(shape[2] - i2) / i2);
      minCount = std::min(minCount, count);
      ++compared;
    }
    EXPECT_GT(compared, 2000) << width;
    // One missed or extra sample among ~150 moves I1 by about 1e-2: float rounding is 1e-7.
    EXPECT_LT(worstI1, 1e-5) << width;
    EXPECT_LT(worstI2, 1e-4) << width;
  }
}

/// How far the lattice's geometry is from the exact sphere's (the same window) on every 8th pixel:
/// median normal angle (degrees), median |curvature difference| and median relative I1 difference.
struct LatticeAgreement {
  double angle = 0, curvature = 0, i1 = 0;
};
LatticeAgreement latticeAgreement(const cv::Mat& points, const CameraModel& cam) {
  geometry::SurfaceEvaluation reference, lattice;
  reference.step = 8;
  lattice.latticeSpacing = 0.01;
  lattice.step = 2;
  const geometry::SurfaceGeometry a = geometry::computeSurface(points, cam, geometry::SurfaceSettings{}, reference);
  const geometry::SurfaceGeometry b = geometry::computeSurface(points, cam, geometry::SurfaceSettings{}, lattice);
  std::vector<double> curvature, i1;
  for (int y = 0; y < points.rows; y += 8)
    for (int x = 0; x < points.cols; x += 8) {
      const cv::Vec4f sa = a.shape.at<cv::Vec4f>(y, x), sb = b.shape.at<cv::Vec4f>(y, x);
      if (!std::isfinite(sa[0]) || !std::isfinite(sb[0])) continue;
      curvature.push_back(std::abs(sa[0] - sb[0]));
      i1.push_back(std::abs(sa[1] - sb[1]) / sa[1]);
    }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  return {geometry::medianNormalAngleDeg(a.normals, b.normals), median(curvature), median(i1)};
}

TEST(SurfaceLattice, AgreesWithTheExactSphereOnLargeFrames) {
  // The lattice reads the exact sphere's window (capped at maxWindowHalf pixels, as every model
  // trained so far has it), so its features keep their distribution: the real-frame table lost
  // up to 0.18 of class-average accuracy when the lattice read the whole uncapped sphere instead
  // (I1 20 % larger). Analytic tabletop, every 8th pixel: measured 640x480 / 1280x720 median
  // normal angle 0.31 / 0.50 deg, curvature difference 1.2e-4 / 3.1e-4 (curvature there is about
  // 0.003 on the table), relative I1 difference 1.9 % / 4.0 % (the lattice's outermost samples lie
  // up to a stride inside the window's edge; at 1280x720 the 30-pixel window holds 13 x 13 samples).
  for (int width : {640, 1280}) {
    const CameraModel cam = test::analyticCamera(width, width == 640 ? 480 : 720);
    const LatticeAgreement d = latticeAgreement(analyticCloud(cam), cam);
    std::printf("[ lattice ] %dx%d: median normal angle to the exact sphere %.3f deg, |curvature difference| %.5f, I1 %.4f\n",
                cam.width(), cam.height(), d.angle, d.curvature, d.i1);
    EXPECT_LT(d.angle, 0.75) << width;
    EXPECT_LT(d.curvature, 0.003) << width;
    EXPECT_LT(d.i1, 0.06) << width;
  }
}

TEST(SurfaceLattice, AgreesWithTheExactSphereOnARealKinectFrame) {
  std::string folder;
  TOF_REQUIRE_SHARED_DATA("washington_rgbd_samples/rgbd-uncropped-dataset/apple/apple_1", folder);
  importers::ImportOptions o;
  o.format = "washington";
  const importers::ImportPlan plan = importers::planImport(folder, o);
  const io::Frame f = importers::loadImportedFrame(plan, 0);
  const CameraModel& cam = plan.info.rig.tof;
  const cv::Mat points = geometry::backProject(preprocess::preprocessDepth(f.depth, f.amplitude, cam, {}).depth, cam);
  const LatticeAgreement d = latticeAgreement(points, cam);
  std::printf("[ lattice ] UW apple_1_1_1: median normal angle to the exact sphere %.3f deg, |curvature difference| %.5f, I1 %.4f\n",
              d.angle, d.curvature, d.i1);
  // Measured 0.46 deg, curvature difference 4.1e-4, I1 2.6 % (Kinect noise, depth in millimetre steps).
  EXPECT_LT(d.angle, 1.0);
  EXPECT_LT(d.i1, 0.05);
}

TEST(SurfaceLattice, IsDeterministicOnAnyNumberOfThreads) {
  const CameraModel cam = test::analyticCamera(640, 480);
  const cv::Mat points = analyticCloud(cam);
  geometry::SurfaceEvaluation e;
  e.latticeSpacing = 0.01;
  e.step = 2;
  const geometry::SurfaceGeometry a = geometry::computeSurface(points, cam, geometry::SurfaceSettings{}, e);
  geometry::SurfaceGeometry b;
  tbb::task_arena one(1);
  one.execute([&] { b = geometry::computeSurface(points, cam, geometry::SurfaceSettings{}, e); });
  EXPECT_TRUE(sameGeometry(a, b));
  EXPECT_TRUE(sameGeometry(a, geometry::computeSurface(points, cam, geometry::SurfaceSettings{}, e)));
}


}  // namespace
}  // namespace tof
