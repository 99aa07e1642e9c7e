#include "core/preprocess/preprocess.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <immintrin.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/error/errors.h"
#include "core/geometry/point_cloud.h"

namespace tof::preprocess {

void PreprocessSettings::validate() const {
  if (amplitudeFilter && !(minAmplitude >= 0)) throw InvalidArgumentError("the minimum amplitude must be 0 or more");
  if (medianFilter && medianSize != 3 && medianSize != 5)
    throw InvalidArgumentError("the median filter size must be 3 or 5, not " + std::to_string(medianSize));
  if (jumpEdgeFilter && !(jumpEdgeAngleDeg > 0 && jumpEdgeAngleDeg < 90))
    throw InvalidArgumentError("the jump-edge angle must be between 0 and 90 degrees, not " + std::to_string(jumpEdgeAngleDeg));
}

bool PreprocessSettings::operator==(const PreprocessSettings& o) const {
  return amplitudeFilter == o.amplitudeFilter && minAmplitude == o.minAmplitude && medianFilter == o.medianFilter &&
         medianSize == o.medianSize && jumpEdgeFilter == o.jumpEdgeFilter && jumpEdgeAngleDeg == o.jumpEdgeAngleDeg;
}

namespace {

/// Median of the valid values in a size x size window (invalid pixels stay invalid). Rows in parallel.
inline void sort2(float& a, float& b) {
  const float lo = std::min(a, b), hi = std::max(a, b);
  a = lo, b = hi;
}

/// The median of nine values by a fixed network of 19 compare-exchanges (no branches).
inline float median9(float p[9]) {
  sort2(p[1], p[2]), sort2(p[4], p[5]), sort2(p[7], p[8]);
  sort2(p[0], p[1]), sort2(p[3], p[4]), sort2(p[6], p[7]);
  sort2(p[1], p[2]), sort2(p[4], p[5]), sort2(p[7], p[8]);
  sort2(p[0], p[3]), sort2(p[5], p[8]), sort2(p[4], p[7]);
  sort2(p[3], p[6]), sort2(p[1], p[4]), sort2(p[2], p[5]);
  sort2(p[4], p[7]), sort2(p[4], p[2]), sort2(p[6], p[4]);
  sort2(p[4], p[2]);
  return p[4];
}

/// The network of median9 on four pixels at a time, lane by lane the same compare-exchanges
/// (the depths are positive and finite there, so min and max give the same values).
inline __m128 median9x4(__m128 p[9]) {
  const auto s = [&](int a, int b) {
    const __m128 lo = _mm_min_ps(p[a], p[b]), hi = _mm_max_ps(p[a], p[b]);
    p[a] = lo, p[b] = hi;
  };
  s(1, 2), s(4, 5), s(7, 8);
  s(0, 1), s(3, 4), s(6, 7);
  s(1, 2), s(4, 5), s(7, 8);
  s(0, 3), s(5, 8), s(4, 7);
  s(3, 6), s(1, 4), s(2, 5);
  s(4, 7), s(4, 2), s(6, 4);
  s(4, 2);
  return p[4];
}

/// One pixel of medianValid: the network where all nine are valid inside the image, else the
/// median of the valid ones in the window.
inline void medianAt(const cv::Mat& depth, cv::Mat& out, int y, int x, int size) {
  if (!std::isfinite(depth.at<float>(y, x))) return;
  if (size == 3 && y > 0 && x > 0 && y + 1 < depth.rows && x + 1 < depth.cols) {
    // Inside the image with all nine valid (the common case): the network, same result.
    const float* r0 = depth.ptr<float>(y - 1) + x - 1;
    const float* r1 = depth.ptr<float>(y) + x - 1;
    const float* r2 = depth.ptr<float>(y + 1) + x - 1;
    float p[9] = {r0[0], r0[1], r0[2], r1[0], r1[1], r1[2], r2[0], r2[1], r2[2]};
    bool all = true;
    for (float v : p) all = all && std::isfinite(v);
    if (all) {
      out.at<float>(y, x) = median9(p);
      return;
    }
  }
  const int h = size / 2;
  float window[25];
  int n = 0;
  for (int yy = std::max(0, y - h); yy <= std::min(depth.rows - 1, y + h); ++yy) {
    const float* row = depth.ptr<float>(yy);
    for (int xx = std::max(0, x - h); xx <= std::min(depth.cols - 1, x + h); ++xx)
      if (std::isfinite(row[xx])) window[n++] = row[xx];
  }
  std::nth_element(window, window + n / 2, window + n);
  out.at<float>(y, x) = window[n / 2];
}

cv::Mat medianValid(const cv::Mat& depth, int size) {
  cv::Mat out = depth.clone();
  tbb::parallel_for(tbb::blocked_range<int>(0, depth.rows, 8), [&](const tbb::blocked_range<int>& rows) {
    const __m128 inf = _mm_set1_ps(INFINITY), absMask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
    for (int y = rows.begin(); y != rows.end(); ++y) {
      int x = 0;
      if (size == 3 && y > 0 && y + 1 < depth.rows && depth.cols > 5) {
        // Inside the image, four pixels at a time where all nine of each are valid (the common
        // case); the others, the first and the last ones of the row one by one, as before.
        medianAt(depth, out, y, 0, size);
        const float* r0 = depth.ptr<float>(y - 1);
        const float* r1 = depth.ptr<float>(y);
        const float* r2 = depth.ptr<float>(y + 1);
        float* o = out.ptr<float>(y);
        for (x = 1; x + 4 < depth.cols; x += 4) {
          __m128 p[9] = {_mm_loadu_ps(r0 + x - 1), _mm_loadu_ps(r0 + x), _mm_loadu_ps(r0 + x + 1),
                         _mm_loadu_ps(r1 + x - 1), _mm_loadu_ps(r1 + x), _mm_loadu_ps(r1 + x + 1),
                         _mm_loadu_ps(r2 + x - 1), _mm_loadu_ps(r2 + x), _mm_loadu_ps(r2 + x + 1)};
          __m128 all = _mm_cmplt_ps(_mm_and_ps(p[0], absMask), inf);  // finite (false for NaN)
          for (int k = 1; k < 9; ++k) all = _mm_and_ps(all, _mm_cmplt_ps(_mm_and_ps(p[k], absMask), inf));
          if (_mm_movemask_ps(all) == 0xf) {
            _mm_storeu_ps(o + x, median9x4(p));
          } else {
            for (int k = 0; k < 4; ++k) medianAt(depth, out, y, x + k, size);
          }
        }
      }
      for (; x < depth.cols; ++x) medianAt(depth, out, y, x, size);
    }
  });
  return out;
}

/// Jump edges of row y (above and below it exist) at pixels x = 1, 5, 9, ... while all four and
/// their neighbours are inside, four at a time in double as isEdge below computes each (the
/// differences in float, then the products and sums in double in its order; |p|^2 in float):
/// `edge[x - 1 + k]` is set for each lane k that is an edge. Returns the first x not done.
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif
int jumpEdgesAvx2(const float* const X[3], const float* const Y[3], const float* const Z[3], int cols, double cosLimit2,
                  unsigned char* edge) {
  const __m256d limit = _mm256_set1_pd(cosLimit2);
  const __m128 absMask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff)), inf = _mm_set1_ps(INFINITY);
  int x = 1;
  for (; x + 4 < cols; x += 4) {
    const __m128 px = _mm_loadu_ps(X[1] + x), py = _mm_loadu_ps(Y[1] + x), pz = _mm_loadu_ps(Z[1] + x);
    const int valid = _mm_movemask_ps(_mm_cmplt_ps(_mm_and_ps(pz, absMask), inf));
    if (!valid) continue;
    const __m256d pxd = _mm256_cvtps_pd(px), pyd = _mm256_cvtps_pd(py), pzd = _mm256_cvtps_pd(pz);
    const __m128 pp = _mm_add_ps(_mm_add_ps(_mm_mul_ps(px, px), _mm_mul_ps(py, py)), _mm_mul_ps(pz, pz));
    const __m256d rhsScale = _mm256_mul_pd(limit, _mm256_cvtps_pd(pp));
    __m256d any = _mm256_setzero_pd();
    for (int dy = 0; dy < 3; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dy == 1 && dx == 0) continue;
        const __m256d ex = _mm256_cvtps_pd(_mm_sub_ps(_mm_loadu_ps(X[dy] + x + dx), px));
        const __m256d ey = _mm256_cvtps_pd(_mm_sub_ps(_mm_loadu_ps(Y[dy] + x + dx), py));
        const __m256d ez = _mm256_cvtps_pd(_mm_sub_ps(_mm_loadu_ps(Z[dy] + x + dx), pz));
        const __m256d len2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(ex, ex), _mm256_mul_pd(ey, ey)), _mm256_mul_pd(ez, ez));
        const __m256d dot = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(pxd, ex), _mm256_mul_pd(pyd, ey)), _mm256_mul_pd(pzd, ez));
        any = _mm256_or_pd(any, _mm256_cmp_pd(_mm256_mul_pd(dot, dot), _mm256_mul_pd(rhsScale, len2), _CMP_GT_OQ));
      }
    const int hits = _mm256_movemask_pd(any) & valid;
    for (int k = 0; k < 4; ++k) edge[x - 1 + k] = static_cast<unsigned char>(hits >> k & 1);
  }
  return x;
}
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif

}  // namespace

PreprocessResult preprocessDepth(const cv::Mat& depth, const cv::Mat& amplitude, const CameraModel& camera,
                                 const PreprocessSettings& s) {
  s.validate();
  if (depth.type() != CV_32FC1) throw InvalidArgumentError("preprocessing needs CV_32FC1 depth in metres");
  if (!amplitude.empty() && (amplitude.size() != depth.size() || amplitude.type() != CV_16UC1))
    throw InvalidArgumentError("the amplitude image (" + std::to_string(amplitude.cols) + "x" + std::to_string(amplitude.rows) +
                               ") does not match the depth image (" + std::to_string(depth.cols) + "x" +
                               std::to_string(depth.rows) + ")");
  PreprocessResult r;
  r.removed.create(depth.size(), CV_8UC1);
  cv::Mat d(depth.size(), CV_32FC1);
  const bool byAmplitude = s.amplitudeFilter && !amplitude.empty();
  std::atomic<int> lowAmplitude{0};
  tbb::parallel_for(tbb::blocked_range<int>(0, d.rows, 16), [&](const tbb::blocked_range<int>& rows) {
    int local = 0;
    for (int y = rows.begin(); y != rows.end(); ++y) {
      const float* in = depth.ptr<float>(y);
      const std::uint16_t* amp = byAmplitude ? amplitude.ptr<std::uint16_t>(y) : nullptr;
      float* out = d.ptr<float>(y);
      unsigned char* why = r.removed.ptr<unsigned char>(y);
      for (int x = 0; x < d.cols; ++x) {
        float v = in[x];
        Removed reason = Removed::Kept;
        if (!std::isfinite(v) || v <= 0) {
          v = NAN, reason = Removed::NoDepth;
        } else if (amp && amp[x] < s.minAmplitude) {
          v = NAN, reason = Removed::LowAmplitude;
          ++local;
        }
        out[x] = v;
        why[x] = static_cast<unsigned char>(reason);
      }
    }
    lowAmplitude += local;
  });
  r.lowAmplitude = lowAmplitude;
  if (s.medianFilter) d = medianValid(d, s.medianSize);

  if (s.jumpEdgeFilter) {
    // Jump edges (May et al.): the angle at p between its line of sight and the segment to a
    // neighbour q. Points on a surface seen at any sensible angle make this large; the spurious
    // points between a foreground and a background surface lie along the ray, making it small.
    const cv::Mat points = geometry::backProject(d, camera);
    const double cosLimit = std::cos(s.jumpEdgeAngleDeg * M_PI / 180.0), cosLimit2 = cosLimit * cosLimit;
    cv::Mat out = d.clone();
    std::atomic<int> edges{0};
    const auto isEdge = [&](const cv::Vec3f& p, const cv::Vec3f& q) {
      const cv::Vec3d pq(q[0] - p[0], q[1] - p[1], q[2] - p[2]);
      const double len2 = pq.dot(pq);
      // |cos| > cosLimit, squared (both sides are non-negative): no square roots. False for a
      // neighbour without depth (NaN) and for one at the same point (0 > 0).
      const double dot = p[0] * pq[0] + p[1] * pq[1] + p[2] * pq[2];
      return dot * dot > cosLimit2 * static_cast<double>(p.dot(p)) * len2;
    };
    // With AVX2, the rows' inner pixels four at a time in double (the same operations), from
    // planes of X, Y and Z.
    static const bool hasAvx2 = __builtin_cpu_supports("avx2");
    cv::Mat planes[3];
    if (hasAvx2) cv::split(points, planes);
    tbb::parallel_for(tbb::blocked_range<int>(0, d.rows, 8), [&](const tbb::blocked_range<int>& rows) {
      int local = 0;
      std::vector<unsigned char> edges4(static_cast<size_t>(d.cols));
      for (int y = rows.begin(); y != rows.end(); ++y) {
        const cv::Vec3f* row = points.ptr<cv::Vec3f>(y);
        const cv::Vec3f* above = y > 0 ? points.ptr<cv::Vec3f>(y - 1) : nullptr;
        const cv::Vec3f* below = y + 1 < d.rows ? points.ptr<cv::Vec3f>(y + 1) : nullptr;
        int vectorEnd = 0;  // pixels 1 .. vectorEnd - 1 are in edges4
        if (hasAvx2 && above && below) {
          const float* const X[3] = {planes[0].ptr<float>(y - 1), planes[0].ptr<float>(y), planes[0].ptr<float>(y + 1)};
          const float* const Y[3] = {planes[1].ptr<float>(y - 1), planes[1].ptr<float>(y), planes[1].ptr<float>(y + 1)};
          const float* const Z[3] = {planes[2].ptr<float>(y - 1), planes[2].ptr<float>(y), planes[2].ptr<float>(y + 1)};
          vectorEnd = jumpEdgesAvx2(X, Y, Z, d.cols, cosLimit2, edges4.data());
        }
        for (int x = 0; x < d.cols; ++x) {
          const cv::Vec3f p = row[x];
          if (!std::isfinite(p[2])) continue;
          bool edge = false;
          if (x >= 1 && x < vectorEnd) {
            edge = edges4[static_cast<size_t>(x - 1)] != 0;
          } else if (above && below && x > 0 && x + 1 < d.cols) {
            // Inside: all eight neighbours, without branches.
            edge = isEdge(p, above[x - 1]) | isEdge(p, above[x]) | isEdge(p, above[x + 1]) | isEdge(p, row[x - 1]) |
                   isEdge(p, row[x + 1]) | isEdge(p, below[x - 1]) | isEdge(p, below[x]) | isEdge(p, below[x + 1]);
          } else {
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx) {
                const int yy = y + dy, xx = x + dx;
                if ((dx == 0 && dy == 0) || yy < 0 || xx < 0 || yy >= d.rows || xx >= d.cols) continue;
                edge = edge || isEdge(p, points.at<cv::Vec3f>(yy, xx));
              }
          }
          if (edge) {
            out.at<float>(y, x) = NAN;
            r.removed.at<unsigned char>(y, x) = static_cast<unsigned char>(Removed::JumpEdge);
            ++local;
          }
        }
      }
      edges += local;
    });
    r.jumpEdges = edges;
    d = out;
  }
  r.depth = d;
  return r;
}

}  // namespace tof::preprocess
