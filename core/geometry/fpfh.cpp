#include "core/geometry/fpfh.h"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <emmintrin.h>
#include <string>
#include <vector>

#include "core/error/errors.h"
#include "core/geometry/detail/pcl_peers.h"
#include "core/geometry/surface.h"

namespace tof {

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
constexpr int kRow = 36;  ///< an SPFH row: 33 bins and 3 zeros, nine SSE vectors

/// The grid's points and normals, one plane per coordinate; x is NaN where the point or its
/// normal is missing, so a distance test fails there without a check of its own. The planes hold
/// kGridPad more values (NaN), so that four at a time can be read past a row's last point.
constexpr int kGridPad = 4;
struct GridCloud {
  int gw = 0, gh = 0;
  std::vector<float> x, y, z, nx, ny, nz;
};

/// The neighbours of grid point i within the sphere, itself included (as PCL's search returns
/// it), in one pass over its window, row by row and left to right: `visit(j, squared distance)`
/// for each. Four distances at a time (SSE), each computed as the plain (dx^2 + dy^2) + dz^2.
template <class Visit>
inline void forEachNeighbourOf(const GridCloud& c, float px0, float py0, float pz0, int gx, int gy, int hx, int hy, float r2,
                               Visit&& visit) {
  const __m128 qx = _mm_set1_ps(px0), qy = _mm_set1_ps(py0), qz = _mm_set1_ps(pz0), radius2 = _mm_set1_ps(r2);
  const __m128 lane = _mm_setr_ps(0, 1, 2, 3);
  const int x0 = std::max(0, gx - hx), x1 = std::min(c.gw - 1, gx + hx);
  for (int y = std::max(0, gy - hy); y <= std::min(c.gh - 1, gy + hy); ++y) {
    const size_t row = static_cast<size_t>(y) * static_cast<size_t>(c.gw);
    const float *px = &c.x[row], *py = &c.y[row], *pz = &c.z[row];
    for (int x = x0; x <= x1; x += 4) {
      const __m128 dx = _mm_sub_ps(_mm_loadu_ps(px + x), qx), dy = _mm_sub_ps(_mm_loadu_ps(py + x), qy),
                   dz = _mm_sub_ps(_mm_loadu_ps(pz + x), qz);
      const __m128 d = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
      __m128 in = _mm_cmple_ps(d, radius2);  // false for NaN
      if (x + 3 > x1) in = _mm_and_ps(in, _mm_cmple_ps(lane, _mm_set1_ps(static_cast<float>(x1 - x))));
      int hits = _mm_movemask_ps(in);
      if (!hits) continue;
      alignas(16) float dist[4];
      _mm_store_ps(dist, d);
      for (; hits; hits &= hits - 1) {
        const int k = __builtin_ctz(static_cast<unsigned>(hits));
        visit(static_cast<int>(row) + x + k, dist[k]);
      }
    }
  }
}

/// The same for grid point i of the cloud itself.
template <class Visit>
inline void forEachNeighbour(const GridCloud& c, int i, int hx, int hy, float r2, Visit&& visit) {
  const auto u = static_cast<size_t>(i);
  forEachNeighbourOf(c, c.x[u], c.y[u], c.z[u], i % c.gw, i / c.gw, hx, hy, r2, visit);
}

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

/// Four pairs' feature bins at once: PCL's pcl::computePairFeatures (features/src/pfh.cpp) and
/// its binning into 11 bins a feature, for point 1 (p1, n1) and four neighbours (SoA, p2[k] and
/// n2[k] for coordinate k). Returns the mask of lanes whose pair has features (PCL skips a pair
/// of coincident points or of a normal along the line between them); b1, b2, b3 get the bins.
/// The same geometry as PCL's, written without its three inverse trigonometric functions:
/// - PCL swaps the points where acos|angle1| > acos|angle2|: where |angle1| < |angle2|, but for
///   near ties and values over 1, where acos decides as in PCL;
/// - f1 = atan2(w . n2, u . n2) only picks a bin of 2 pi / 11, so the bin is found from the
///   side of each bin boundary that direction lies on (its components scaled by |v| alike);
/// - f2 = v . n2 / |v| with the unnormalised v.
/// Bins can differ from PCL's where a value lies within float rounding of a bin boundary.
inline int pairBins(const __m128 p1[3], const __m128 n1[3], const __m128 p2[3], const __m128 n2[3], const AngleBoundaries& ab,
                    int b1[4], int b2[4], int b3[4]) {
  const auto dot = [](const __m128 a[3], const __m128 b[3]) {
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(a[0], b[0]), _mm_mul_ps(a[1], b[1])), _mm_mul_ps(a[2], b[2]));
  };
  const auto cross = [](const __m128 a[3], const __m128 b[3], __m128 out[3]) {
    out[0] = _mm_sub_ps(_mm_mul_ps(a[1], b[2]), _mm_mul_ps(a[2], b[1]));
    out[1] = _mm_sub_ps(_mm_mul_ps(a[2], b[0]), _mm_mul_ps(a[0], b[2]));
    out[2] = _mm_sub_ps(_mm_mul_ps(a[0], b[1]), _mm_mul_ps(a[1], b[0]));
  };
  const auto select = [](__m128 mask, __m128 a, __m128 b) { return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b)); };
  const __m128 zero = _mm_setzero_ps(), absMask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
  const __m128 sign = _mm_castsi128_ps(_mm_set1_epi32(static_cast<int>(0x80000000u)));
  // PCL's dot products of 4-vectors (4th component 0) add as (x + z) + y (Eigen's SSE reduction):
  // the same order here gives the same angles, hence the same choice of which point is first.
  const auto dotPcl = [](const __m128 a[3], const __m128 b[3]) {
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(a[0], b[0]), _mm_mul_ps(a[2], b[2])), _mm_mul_ps(a[1], b[1]));
  };
  __m128 d[3] = {_mm_sub_ps(p2[0], p1[0]), _mm_sub_ps(p2[1], p1[1]), _mm_sub_ps(p2[2], p1[2])};
  const __m128 f4 = _mm_sqrt_ps(dotPcl(d, d));
  const __m128 angle1 = _mm_div_ps(dotPcl(n1, d), f4), angle2 = _mm_div_ps(dotPcl(n2, d), f4);
  const __m128 abs1 = _mm_and_ps(angle1, absMask), abs2 = _mm_and_ps(angle2, absMask);
  __m128 swap = _mm_cmplt_ps(abs1, abs2);
  // acos is decreasing, but in float two close values can share an arc cosine (then PCL keeps the
  // order), and over 1 it is NaN (PCL keeps it too): those rare lanes ask acos itself.
  const int unsure = _mm_movemask_ps(
      _mm_and_ps(swap, _mm_or_ps(_mm_cmplt_ps(_mm_sub_ps(abs2, abs1), _mm_set1_ps(4e-7f)), _mm_cmpgt_ps(abs2, _mm_set1_ps(1.0f)))));
  if (unsure) {
    alignas(16) float a1[4], a2[4], m[4];
    _mm_store_ps(a1, abs1), _mm_store_ps(a2, abs2), _mm_store_ps(m, swap);
    for (int lane = 0; lane < 4; ++lane)
      if (unsure >> lane & 1) {
        const std::uint32_t keep = std::acos(a1[lane]) > std::acos(a2[lane]) ? 0xffffffffu : 0u;
        std::memcpy(&m[lane], &keep, sizeof keep);
      }
    swap = _mm_load_ps(m);
  }
  __m128 a[3], b[3];
  for (int k = 0; k < 3; ++k) {
    a[k] = select(swap, n2[k], n1[k]), b[k] = select(swap, n1[k], n2[k]);
    d[k] = _mm_xor_ps(d[k], _mm_and_ps(swap, sign));
  }
  const __m128 f3 = select(swap, _mm_xor_ps(angle2, sign), angle1);
  __m128 v[3], w[3];
  cross(d, a, v);
  const __m128 vn = _mm_sqrt_ps(dot(v, v));
  const __m128 f2 = _mm_div_ps(dot(v, b), vn);
  cross(a, v, w);
  // f1's direction turned by pi (bins count from -pi): -(u . n2, w . n2 / |v|), both scaled by |v|.
  const __m128 x = _mm_xor_ps(_mm_mul_ps(dot(a, b), vn), sign), y = _mm_xor_ps(dot(w, b), sign);
  // Upper half plane (angle in [0, pi]): boundaries 1-5 passed; lower: 5 + boundaries 6-10 passed.
  // Lower by the sign bit: w . n2 = +0 with u . n2 < 0 is atan2's +pi, bin 10.
  const __m128 lower = _mm_castsi128_ps(_mm_srai_epi32(_mm_castps_si128(y), 31));
  __m128i bin1 = _mm_and_si128(_mm_castps_si128(lower), _mm_set1_epi32(5));
  for (int k = 0; k < 5; ++k) {
    const __m128 c = select(lower, _mm_set1_ps(ab.c[k + 5]), _mm_set1_ps(ab.c[k]));
    const __m128 s = select(lower, _mm_set1_ps(ab.s[k + 5]), _mm_set1_ps(ab.s[k]));
    const __m128 passed = _mm_cmpge_ps(_mm_sub_ps(_mm_mul_ps(c, y), _mm_mul_ps(s, x)), zero);
    bin1 = _mm_sub_epi32(bin1, _mm_castps_si128(passed));  // all ones: -1
  }
  // f2, f3 in [-1, 1]: bin floor(11 (f + 1) / 2), clamped (truncation is floor from 0 up).
  const auto bin = [&](__m128 f) {
    const __m128 t = _mm_min_ps(_mm_max_ps(_mm_mul_ps(_mm_add_ps(f, _mm_set1_ps(1.0f)), _mm_set1_ps(0.5f * kBins)), zero),
                                _mm_set1_ps(static_cast<float>(kBins - 1)));
    return _mm_cvttps_epi32(t);
  };
  _mm_storeu_si128(reinterpret_cast<__m128i*>(b1), bin1);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(b2), bin(f2));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(b3), bin(f3));
  // Coincident points (f4 = 0) and a normal along the line between them (v = 0): no features.
  return _mm_movemask_ps(_mm_and_ps(_mm_cmpneq_ps(f4, zero), _mm_cmpneq_ps(vn, zero)));
}

}  // namespace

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
  // The SPFHs on the neighbours' lattice (the grid itself unless neighbourStep is coarser).
  const int step = neighbourStep;
  const GridCloud c = gridCloudOf(points, normals, step);
  const int n = c.gw * c.gh;
  const float r2 = static_cast<float>(radius * radius);
  const double fxGrid = camera.intrinsics().fx / step, fyGrid = camera.intrinsics().fy / step;
  // Where the lattice's SPFHs pair with the whole grid (FpfhLattice::SpfhSites), the grid's
  // cloud is their search surface; otherwise the lattice is its own.
  const bool sitesOnly = lattice == FpfhLattice::SpfhSites && neighbourStep != gridStep;
  const GridCloud grid = neighbourStep != gridStep ? gridCloudOf(points, normals, gridStep) : GridCloud{};
  const GridCloud& surface = sitesOnly ? grid : c;
  const int ratio = neighbourStep / gridStep;
  const double fxSurface = camera.intrinsics().fx / (sitesOnly ? gridStep : step),
               fySurface = camera.intrinsics().fy / (sitesOnly ? gridStep : step);
  // Each point's search window (half sizes), found once for both passes; 0 where it has none.
  std::vector<std::array<int, 2>> window(static_cast<size_t>(n), {0, 0});
  const AngleBoundaries boundaries;
  // SPFH of every point: its three angle histograms over pairs with its neighbours, each pair
  // adding 100 / (neighbours - 1) (PCL's increment; counted here, multiplied once at the end).
  std::vector<float> spfh(static_cast<size_t>(n) * kRow, 0.0f);
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 64), [&](const tbb::blocked_range<int>& range) {
    std::vector<float> soa;  // the neighbours' points and normals, six planes of `capacity`
    for (int i = range.begin(); i != range.end(); ++i) {
      const auto u = static_cast<size_t>(i);
      if (!std::isfinite(c.x[u])) continue;
      int hx = 1, hy = 1;
      sphereWindow(radius, fxSurface, fySurface, c.x[u], c.y[u], c.z[u], 64, hx, hy);
      if (!sitesOnly) window[u] = {hx, hy};
      const size_t capacity = static_cast<size_t>((2 * hx + 1) * (2 * hy + 1) + 4);
      if (soa.size() < 6 * capacity) soa.resize(6 * capacity);
      float* plane[6];
      for (size_t k = 0; k < 6; ++k) plane[k] = soa.data() + k * capacity;
      int count = 0, neighbours = 0;
      // The point on its search surface: itself (the lattice), or its own grid pixel.
      const int sx = sitesOnly ? (i % c.gw) * ratio : i % c.gw, sy = sitesOnly ? (i / c.gw) * ratio : i / c.gw;
      const int self = sy * surface.gw + sx;
      forEachNeighbourOf(surface, c.x[u], c.y[u], c.z[u], sx, sy, hx, hy, r2, [&](int j, float) {
        ++neighbours;
        if (j == self) return;
        const auto v = static_cast<size_t>(j);
        plane[0][count] = surface.x[v], plane[1][count] = surface.y[v], plane[2][count] = surface.z[v];
        plane[3][count] = surface.nx[v], plane[4][count] = surface.ny[v], plane[5][count] = surface.nz[v];
        ++count;
      });
      if (neighbours < 2) continue;
      for (int k = count; k % 4 != 0; ++k)  // padding lanes: coincident with the point, no features
        plane[0][k] = c.x[u], plane[1][k] = c.y[u], plane[2][k] = c.z[u], plane[3][k] = plane[4][k] = plane[5][k] = 1;
      const __m128 p1[3] = {_mm_set1_ps(c.x[u]), _mm_set1_ps(c.y[u]), _mm_set1_ps(c.z[u])};
      const __m128 n1[3] = {_mm_set1_ps(c.nx[u]), _mm_set1_ps(c.ny[u]), _mm_set1_ps(c.nz[u])};
      int histogram[3 * kBins] = {};
      for (int k = 0; k < count; k += 4) {
        const __m128 p2[3] = {_mm_loadu_ps(plane[0] + k), _mm_loadu_ps(plane[1] + k), _mm_loadu_ps(plane[2] + k)};
        const __m128 n2[3] = {_mm_loadu_ps(plane[3] + k), _mm_loadu_ps(plane[4] + k), _mm_loadu_ps(plane[5] + k)};
        int b1[4], b2[4], b3[4];
        const int valid = pairBins(p1, n1, p2, n2, boundaries, b1, b2, b3);
        for (int lane = 0; lane < 4; ++lane)
          if (valid >> lane & 1) ++histogram[b1[lane]], ++histogram[kBins + b2[lane]], ++histogram[2 * kBins + b3[lane]];
      }
      const float incr = 100.0f / static_cast<float>(neighbours - 1);
      float* h = &spfh[u * kRow];
      for (int b = 0; b < 3 * kBins; ++b) h[b] = static_cast<float>(histogram[b]) * incr;
    }
  });
  job.checkCancelled();
  // Each angle's histogram of an FPFH normalised to sum 100.
  auto writeNormalised = [](const __m128* acc, float* row) {
    float a[kRow];
    for (int b = 0; b < kRow / 4; ++b) _mm_storeu_ps(a + 4 * b, acc[b]);
    for (int g = 0; g < 3; ++g) {
      float sum = 0;
      for (int b = 0; b < kBins; ++b) sum += a[g * kBins + b];
      for (int b = 0; b < kBins; ++b) row[g * kBins + b] = sum != 0.0f ? a[g * kBins + b] * (100.0f / sum) : 0.0f;
    }
  };
  // A neighbour's SPFH added with weight 1 / squared distance (the point itself, at distance 0,
  // skipped as PCL skips it).
  auto addWeighted = [&spfh](__m128* acc, int j, float d2) {
    if (d2 == 0.0f) return;
    const __m128 w = _mm_set1_ps(1.0f / d2);
    const float* h = &spfh[static_cast<size_t>(j) * kRow];
    for (int b = 0; b < kRow / 4; ++b) acc[b] = _mm_add_ps(acc[b], _mm_mul_ps(_mm_loadu_ps(h + 4 * b), w));
  };
  if (neighbourStep != gridStep) {
    // Every grid point's FPFH from the lattice's SPFHs within the radius (itself skipped where it
    // is a lattice point, at distance 0, as PCL skips it).
    const GridCloud& g = grid;
    const int gn = g.gw * g.gh;
    cv::Mat out(gn, kFpfhBins, CV_32FC1, cv::Scalar(NAN));
    tbb::parallel_for(tbb::blocked_range<int>(0, gn, 64), [&](const tbb::blocked_range<int>& range) {
      for (int i = range.begin(); i != range.end(); ++i) {
        const auto u = static_cast<size_t>(i);
        if (!std::isfinite(g.x[u])) continue;
        int hx = 1, hy = 1;
        sphereWindow(radius, fxGrid, fyGrid, g.x[u], g.y[u], g.z[u], 64, hx, hy);
        __m128 acc[kRow / 4];
        for (__m128& a : acc) a = _mm_setzero_ps();
        // The lattice cell nearest the grid point, and a window one cell wider for the rounding.
        const int lx = ((i % g.gw) + ratio / 2) / ratio, ly = ((i / g.gw) + ratio / 2) / ratio;
        forEachNeighbourOf(c, g.x[u], g.y[u], g.z[u], std::min(lx, c.gw - 1), std::min(ly, c.gh - 1), hx + 1, hy + 1, r2,
                           [&](int j, float d2) { addWeighted(acc, j, d2); });
        writeNormalised(acc, out.ptr<float>(i));
      }
    });
    return out;
  }
  // FPFH: the neighbours' SPFHs weighted by 1 / squared distance (the point itself, at distance
  // 0, is skipped as in PCL), each angle's histogram normalised to sum 100.
  cv::Mat out(n, kFpfhBins, CV_32FC1, cv::Scalar(NAN));
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 64), [&](const tbb::blocked_range<int>& range) {
    for (int i = range.begin(); i != range.end(); ++i) {
      const auto u = static_cast<size_t>(i);
      if (!std::isfinite(c.x[u])) continue;
      __m128 acc[kRow / 4];
      for (__m128& a : acc) a = _mm_setzero_ps();
      forEachNeighbour(c, i, window[u][0], window[u][1], r2, [&](int j, float d2) { addWeighted(acc, j, d2); });
      writeNormalised(acc, out.ptr<float>(i));
    }
  });
  return out;
}

}  // namespace tof
