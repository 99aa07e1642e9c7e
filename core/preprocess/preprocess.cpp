#include "core/preprocess/preprocess.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>

#include "core/error/errors.h"
#include "core/geometry/point_cloud.h"

namespace tof {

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

cv::Mat medianValid(const cv::Mat& depth, int size) {
  cv::Mat out = depth.clone();
  const int h = size / 2;
  tbb::parallel_for(tbb::blocked_range<int>(0, depth.rows, 8), [&](const tbb::blocked_range<int>& rows) {
    float window[25];
    for (int y = rows.begin(); y != rows.end(); ++y)
      for (int x = 0; x < depth.cols; ++x) {
        if (!std::isfinite(depth.at<float>(y, x))) continue;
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
            continue;
          }
        }
        int n = 0;
        for (int yy = std::max(0, y - h); yy <= std::min(depth.rows - 1, y + h); ++yy) {
          const float* row = depth.ptr<float>(yy);
          for (int xx = std::max(0, x - h); xx <= std::min(depth.cols - 1, x + h); ++xx)
            if (std::isfinite(row[xx])) window[n++] = row[xx];
        }
        std::nth_element(window, window + n / 2, window + n);
        out.at<float>(y, x) = window[n / 2];
      }
  });
  return out;
}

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
    const cv::Mat points = backProject(d, camera);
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
    tbb::parallel_for(tbb::blocked_range<int>(0, d.rows, 8), [&](const tbb::blocked_range<int>& rows) {
      int local = 0;
      for (int y = rows.begin(); y != rows.end(); ++y) {
        const cv::Vec3f* row = points.ptr<cv::Vec3f>(y);
        const cv::Vec3f* above = y > 0 ? points.ptr<cv::Vec3f>(y - 1) : nullptr;
        const cv::Vec3f* below = y + 1 < d.rows ? points.ptr<cv::Vec3f>(y + 1) : nullptr;
        for (int x = 0; x < d.cols; ++x) {
          const cv::Vec3f p = row[x];
          if (!std::isfinite(p[2])) continue;
          bool edge = false;
          if (above && below && x > 0 && x + 1 < d.cols) {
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

}  // namespace tof
