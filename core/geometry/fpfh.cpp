// GCC 12's AVX-512 intrinsics initialise their "undefined" operands from themselves, which
// -Wmaybe-uninitialized reports where they are inlined (the kernels' third copy below): the
// warning is off for the headers' lines only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include "core/geometry/fpfh.h"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/error/errors.h"
#include "core/geometry/detail/pcl_peers.h"
#include "core/geometry/surface.h"

namespace tof::geometry {

cv::Mat computeFpfhPcl(const cv::Mat& points, const cv::Mat& normals, double radius, int step, const JobControl& job) {
  if (points.type() != CV_32FC3 || normals.type() != CV_32FC3 || points.size() != normals.size())
    throw InvalidArgumentError("FPFH needs an organized cloud and normals (CV_32FC3) of one size");
  if (!(radius > 0)) throw InvalidArgumentError("the FPFH radius must be positive");
  if (step < 1) throw InvalidArgumentError("the FPFH grid step must be at least 1");
  const int gw = (points.cols + step - 1) / step, gh = (points.rows + step - 1) / step;
  cv::Mat out(gh * gw, kFpfhBins, CV_32FC1, cv::Scalar(NAN));
  job.checkCancelled();
  // PCL itself, from the module loaded on first use (core/geometry/detail/pcl_peers.h)
  detail::pclPeers().fpfh(points, normals, radius, step, static_cast<unsigned>(tbb::info::default_concurrency()), out);
  return out;
}

namespace {

constexpr int kBins = 11;
constexpr int kRow = 48;  ///< an SPFH row: 33 bins and 15 zeros, whole SSE, AVX and AVX-512 vectors

/// The grid's points and normals, one plane per coordinate; x is NaN where the point or its
/// normal is missing, so a distance test fails there without a check of its own. The planes hold
/// kGridPad more values (NaN), so that sixteen at a time can be read past a row's last point.
constexpr int kGridPad = 16;
struct GridCloud {
  int gw = 0, gh = 0;
  std::vector<float> x, y, z, nx, ny, nz;
};

/// The grid of every step-th pixel's point and normal (x NaN where either is missing).
GridCloud gridCloudOf(const cv::Mat& points, const cv::Mat& normals, int step) {
  GridCloud c;
  c.gw = (points.cols + step - 1) / step, c.gh = (points.rows + step - 1) / step;
  const int n = c.gw * c.gh;
  for (auto* plane : {&c.x, &c.y, &c.z, &c.nx, &c.ny, &c.nz}) plane->assign(static_cast<size_t>(n + kGridPad), NAN);
  for (int gy = 0; gy < c.gh; ++gy)
    for (int gx = 0; gx < c.gw; ++gx) {
      const cv::Vec3f a = points.at<cv::Vec3f>(gy * step, gx * step), b = normals.at<cv::Vec3f>(gy * step, gx * step);
      const size_t i = static_cast<size_t>(gy * c.gw + gx);
      c.x[i] = std::isfinite(a[2]) && std::isfinite(b[0]) ? a[0] : NAN;
      c.y[i] = a[1], c.z[i] = a[2], c.nx[i] = b[0], c.ny[i] = b[1], c.nz[i] = b[2];
    }
  return c;
}

/// Unit directions of the ten inner bin boundaries of the f1 histogram, for the binning below.
struct AngleBoundaries {
  float c[10], s[10];
  AngleBoundaries() {
    for (int k = 1; k <= 10; ++k) {
      const double phi = 2.0 * M_PI * k / kBins;
      c[k - 1] = static_cast<float>(std::cos(phi)), s[k - 1] = static_cast<float>(std::sin(phi));
    }
  }
};

}  // namespace

// The kernels three times: SSE (four lanes), AVX2 (eight) and AVX-512 (sixteen), the same
// operations lane by lane.
namespace {
namespace sse {
#include "core/geometry/detail/fpfh_kernels.inc"
}  // namespace sse
}  // namespace
#if defined(__clang__)  // clang ignores GCC's target pragma (the fuzz preset builds with clang)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif
namespace {
namespace avx2 {
#define TOF_FPFH_AVX2 1  // (GCC does not define __AVX2__ under the pragma in C++)
#include "core/geometry/detail/fpfh_kernels.inc"
#undef TOF_FPFH_AVX2
}  // namespace avx2
}  // namespace
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx512f,avx512dq"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq")
// AVX-512F has fused multiply-adds, which GCC would otherwise form from the kernels' separate
// multiplications and additions (other roundings than the SSE and AVX2 copies').
#pragma GCC optimize("fp-contract=off")
#endif
namespace {
namespace avx512 {
#define TOF_FPFH_AVX512 1
#include "core/geometry/detail/fpfh_kernels.inc"
#undef TOF_FPFH_AVX512
}  // namespace avx512
}  // namespace
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif

namespace detail {
std::atomic<bool> fpfhSseOnly{false};
std::atomic<int> fpfhMaxLanes{16};
}  // namespace detail

cv::Mat computeFpfh(const cv::Mat& points, const cv::Mat& normals, const CameraModel& camera, double radius, int gridStep,
                    const JobControl& job, int neighbourStep, FpfhLattice lattice) {
  if (points.type() != CV_32FC3 || normals.type() != CV_32FC3 || points.size() != normals.size())
    throw InvalidArgumentError("FPFH needs an organized cloud and normals (CV_32FC3) of one size");
  if (!(radius > 0)) throw InvalidArgumentError("the FPFH radius must be positive");
  if (gridStep < 1) throw InvalidArgumentError("the FPFH grid step must be at least 1");
  if (neighbourStep <= 0) neighbourStep = gridStep;
  if (neighbourStep % gridStep != 0)
    throw InvalidArgumentError("the FPFH neighbour lattice step (" + std::to_string(neighbourStep) +
                               ") must be a multiple of its grid step (" + std::to_string(gridStep) + ")");
  // The SPFHs on the neighbours' lattice (the grid itself unless neighbourStep is coarser); where
  // the lattice's SPFHs pair with the whole grid (FpfhLattice::SpfhSites), the grid's cloud is
  // their search surface, otherwise the lattice is its own.
  const int step = neighbourStep, ratio = neighbourStep / gridStep;
  const GridCloud c = gridCloudOf(points, normals, step);
  const GridCloud grid = neighbourStep != gridStep ? gridCloudOf(points, normals, gridStep) : GridCloud{};
  const bool sitesOnly = lattice == FpfhLattice::SpfhSites && neighbourStep != gridStep;
  const double fx = camera.intrinsics().fx, fy = camera.intrinsics().fy;
  const int surfaceStep = sitesOnly ? gridStep : step;
  const AngleBoundaries boundaries;
  static const bool hasAvx2 = __builtin_cpu_supports("avx2");
  static const bool hasAvx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
  const int maxLanes = detail::fpfhSseOnly.load(std::memory_order_relaxed) ? 4 : detail::fpfhMaxLanes.load(std::memory_order_relaxed);
  const int lanes = hasAvx512 && maxLanes >= 16 ? 16 : hasAvx2 && maxLanes >= 8 ? 8 : 4;
  // SPFH of every lattice point: its three angle histograms over pairs with its neighbours, each
  // pair adding 100 / (neighbours - 1) (PCL's increment).
  std::vector<float> spfh(static_cast<size_t>(c.gw) * static_cast<size_t>(c.gh) * kRow, 0.0f);
  // On the grid itself, each point's search window, found once for both passes.
  std::vector<std::array<int, 2>> window(neighbourStep == gridStep ? static_cast<size_t>(c.gw) * static_cast<size_t>(c.gh) : 0);
  auto* keep = window.empty() ? nullptr : &window;
  const GridCloud& surface = sitesOnly ? grid : c;
  if (lanes == 16)
    avx512::spfhPass(c, surface, sitesOnly ? ratio : 1, radius, fx / surfaceStep, fy / surfaceStep, boundaries, spfh, keep);
  else if (lanes == 8)
    avx2::spfhPass(c, surface, sitesOnly ? ratio : 1, radius, fx / surfaceStep, fy / surfaceStep, boundaries, spfh, keep);
  else
    sse::spfhPass(c, surface, sitesOnly ? ratio : 1, radius, fx / surfaceStep, fy / surfaceStep, boundaries, spfh, keep);
  job.checkCancelled();
  // FPFH of every grid point from the lattice's SPFHs within the radius.
  const GridCloud& rows = neighbourStep == gridStep ? c : grid;
  cv::Mat out(rows.gw * rows.gh, kFpfhBins, CV_32FC1, cv::Scalar(NAN));
  if (lanes == 16)
    avx512::fpfhPass(rows, c, ratio, spfh, radius, fx / step, fy / step, keep, out);
  else if (lanes == 8)
    avx2::fpfhPass(rows, c, ratio, spfh, radius, fx / step, fy / step, keep, out);
  else
    sse::fpfhPass(rows, c, ratio, spfh, radius, fx / step, fy / step, keep, out);
  return out;
}

}  // namespace tof::geometry
