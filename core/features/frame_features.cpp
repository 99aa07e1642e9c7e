#include "core/features/frame_features.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>
#if defined(__SSE__)
#include <xmmintrin.h>
#endif

#include "core/error/errors.h"
#include "core/geometry/fpfh.h"
#include "core/geometry/point_cloud.h"
#include "core/imaging/lab.h"
#include "core/memory/huge_pages.h"

namespace tof::features {

int fpfhLatticeStep(const cv::Mat& points, const cv::Mat& normals, const CameraModel& camera, const FeatureSpec& spec) {
  const int s = spec.subsampling;
  if (!(spec.largeFrames.fpfhSpacing > 0)) return s;
  std::vector<float> z;
  for (int y = 0; y < points.rows; y += s)
    for (int x = 0; x < points.cols; x += s)
      if (std::isfinite(points.at<cv::Vec3f>(y, x)[2]) && std::isfinite(normals.at<cv::Vec3f>(y, x)[0]))
        z.push_back(points.at<cv::Vec3f>(y, x)[2]);
  if (z.empty()) return s;
  auto mid = z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2);
  std::nth_element(z.begin(), mid, z.end());
  const double pixels = spec.largeFrames.fpfhSpacing * camera.intrinsics().fx / static_cast<double>(*mid);
  const long multiple = std::lround(pixels / s);
  return s * static_cast<int>(std::clamp(multiple, 1L, 64L));
}

FrameFeatures prepareFrame(const io::Frame& frame, const Rig& rig, const FeatureSpec& spec, const preprocess::PreprocessSettings& pre,
                           const JobControl& job) {
  spec.validate();
  FrameFeatures ff;
  ff.tof = rig.tof;
  preprocess::PreprocessResult pr = preprocess::preprocessDepth(frame.depth, frame.amplitude, rig.tof, pre);
  ff.removed = pr.removed;
  ff.points = geometry::backProject(pr.depth, rig.tof);
  job.checkCancelled();
  // Large frames: the exact sphere on a metric lattice, and (depth on the grid) only the classified
  // grid's pixels, which are all that the queries and FPFH then read.
  const int W = ff.points.cols, H = ff.points.rows;
  ff.largeFrame = spec.largeFrames.appliesTo(W, H);
  geometry::SurfaceEvaluation evaluation;
  if (ff.largeFrame) {
    evaluation.latticeSpacing = spec.largeFrames.surfaceSpacing;
    if (spec.largeFrames.depthOnGrid) evaluation.step = spec.subsampling;
  }
  ff.surface = geometry::computeSurface(ff.points, rig.tof, spec.surface, evaluation);
  int valid = 0;
  if (evaluation.step == 1) {
    valid = io::countValidDepth(pr.depth);
  } else {
    for (int y = 0; y < H; y += evaluation.step)
      for (int x = 0; x < W; x += evaluation.step) valid += std::isfinite(ff.points.at<cv::Vec3f>(y, x)[2]);
  }
  // Judged only on frames with enough points for the fraction to mean something.
  if (valid >= 200 && ff.surface.withoutNormal > valid / 2)
    throw InvalidArgumentError("the surface radius of " + std::to_string(spec.surface.radius * 1000) + " mm finds fewer than " +
                               std::to_string(spec.surface.minNeighbours) + " neighbours for " +
                               std::to_string(ff.surface.withoutNormal) + " of " + std::to_string(valid) +
                               " valid pixels; at this depth it needs to span several pixels (try 0.02 m or more)");
  if (spec.uses(FeatureKind::Fpfh)) {
    // On the classified grid; on large frames its neighbours drawn from a lattice of about
    // fpfhSpacing (fpfhLatticeStep).
    ff.fpfhStep = spec.subsampling;
    const int neighbourStep = ff.largeFrame ? fpfhLatticeStep(ff.points, ff.surface.normals, rig.tof, spec) : spec.subsampling;
    ff.fpfh = geometry::computeFpfh(ff.points, ff.surface.normals, rig.tof, spec.fpfhRadius, ff.fpfhStep, job, neighbourStep,
                                    spec.largeFrames.fpfhSpfhSites ? geometry::FpfhLattice::SpfhSites : geometry::FpfhLattice::SearchSurface);
    // The grid's points, padded, for the queries' nearest-cell search.
    const int step = ff.fpfhStep, gw = (ff.width() + step - 1) / step, gh = (ff.height() + step - 1) / step;
    const int stride = gw + 2 * kQueryPad;
    ff.fpfhCloud.assign(static_cast<size_t>(stride) * static_cast<size_t>(gh + 2 * kQueryPad),
                        QueryPoint{{NAN, NAN, NAN, 0}, {0, 0, 0, 0}});
    for (int cy = 0; cy < gh; ++cy)
      for (int cx = 0; cx < gw; ++cx) {
        const cv::Vec3f p = ff.points.at<cv::Vec3f>(cy * step, cx * step);
        ff.fpfhCloud[static_cast<size_t>(cy + kQueryPad) * static_cast<size_t>(stride) + static_cast<size_t>(cx + kQueryPad)] =
            QueryPoint{{p[0], p[1], p[2], 0}, {0, 0, 0, 0}};
      }
  }
  float textureR[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, textureT[3] = {0, 0, 0};  // texture camera from ToF
  if (spec.uses(FeatureKind::Texture) || spec.uses(FeatureKind::StandardTexture)) {
    const cv::Mat* image = nullptr;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    const auto cam = static_cast<size_t>(spec.textureCamera);
    if (cam < rig.colour.size()) {
      if (cam >= frame.colour.size() || frame.colour[cam].empty())
        throw InvalidArgumentError("the frame has no image from colour camera " + std::to_string(cam) + " ('" +
                                   rig.colour[cam].camera.name() + "') that the texture features read");
      image = &frame.colour[cam];
      ff.textureCamera = rig.colour[cam].camera;
      pose = rig.colour[cam].colourFromTof;
      if (image->cols != ff.textureCamera.width() || image->rows != ff.textureCamera.height())
        throw InvalidArgumentError("colour image " + std::to_string(cam) + " is " + std::to_string(image->cols) + "x" +
                                   std::to_string(image->rows) + " but its camera is " +
                                   std::to_string(ff.textureCamera.width()) + "x" + std::to_string(ff.textureCamera.height()));
    } else if (!frame.colour.empty() && frame.colour[0].size() == frame.depth.size()) {
      image = &frame.colour[0];  // already registered onto the depth grid
      ff.textureCamera = rig.tof;
    } else {
      throw InvalidArgumentError("texture features need a colour camera in the rig (there are " +
                                 std::to_string(rig.colour.size()) + ") or a colour image registered on the depth grid");
    }
    // 8-bit CIELab (OpenCV's table-driven conversion), a quarter of the memory of floats: the
    // texture queries land all over the image, and what fits the cache is read faster.
    imaging::bgrToLab(*image, ff.lab);  // frames are prepared in parallel: see bgrToLab
    const Eigen::Matrix3d R = pose.rotation();
    for (int r = 0; r < 3; ++r) {
      textureT[r] = static_cast<float>(pose.translation()[r]);
      for (int c = 0; c < 3; ++c) textureR[r * 3 + c] = static_cast<float>(R(r, c));
    }
  }
  // Everything a query needs per pixel, packed.
  ff.tofProjector = FastProjector::of(ff.tof);
  const bool texture = !ff.lab.empty();
  if (texture) {
    ff.textureProjector = FastProjector::of(ff.textureCamera);
    ff.texturePixel.create(ff.points.size(), CV_32FC2);
  }
  ff.geometry.resize(ff.points.total());
  const bool shape = spec.uses(FeatureKind::Shape);
  ff.queryStep = ff.largeFrame && spec.largeFrames.depthOnGrid ? spec.subsampling : 1;
  const int qs = ff.queryStep, qw = (W + qs - 1) / qs, qh = (H + qs - 1) / qs, stride = qw + 2 * kQueryPad;
  const QueryPoint padding{{NAN, NAN, NAN, 0}, {NAN, NAN, NAN, NAN}};
  if (shape) {
    ff.queryCloud.resize(static_cast<size_t>(stride) * static_cast<size_t>(qh + 2 * kQueryPad));
    std::fill_n(ff.queryCloud.begin(), kQueryPad * stride, padding);
    std::fill_n(ff.queryCloud.end() - kQueryPad * stride, kQueryPad * stride, padding);
  }
  // Rows in parallel: at 640x480 this packing is a tenth of the frame's preparation.
  tbb::parallel_for(tbb::blocked_range<int>(0, H, 8), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y != rows.end(); ++y) {
      for (int x = 0; x < W; ++x) {
        PixelGeometry& g = ff.geometry[static_cast<size_t>(y * W + x)];
        const cv::Vec3f p = ff.points.at<cv::Vec3f>(y, x);
        const float* R = ff.surface.rotation.ptr<float>(y) + 9 * x;
        for (int i = 0; i < 3; ++i) g.P[i] = p[i];
        for (int i = 0; i < 9; ++i) g.R[i] = R[i];
        for (int r = 0; r < 3; ++r) {
          const float* T = textureR + 3 * r;
          g.Pc[r] = T[0] * p[0] + T[1] * p[1] + T[2] * p[2] + textureT[r];
          for (int col = 0; col < 2; ++col) g.M[2 * r + col] = T[0] * R[col] + T[1] * R[3 + col] + T[2] * R[6 + col];
        }
        if (texture) {
          float u = NAN, v = NAN;
          const bool inside = ff.textureProjector.project(g.Pc[0], g.Pc[1], g.Pc[2], u, v) && u > -0.5f && v > -0.5f &&
                              u < static_cast<float>(ff.textureProjector.width) - 0.5f &&
                              v < static_cast<float>(ff.textureProjector.height) - 0.5f;
          ff.texturePixel.at<cv::Vec2f>(y, x) = inside ? cv::Vec2f(u, v) : cv::Vec2f(NAN, NAN);
        }
      }
      if (shape && y % qs == 0) {
        QueryPoint* row = ff.queryCloud.data() + static_cast<size_t>(y / qs + kQueryPad) * static_cast<size_t>(stride);
        std::fill_n(row, kQueryPad, padding);
        std::fill_n(row + kQueryPad + qw, kQueryPad, padding);
        const cv::Vec3f* p = ff.points.ptr<cv::Vec3f>(y);
        const cv::Vec4f* s = ff.surface.shape.ptr<cv::Vec4f>(y);
        for (int c = 0; c < qw; ++c) {
          const int x = c * qs;
          row[kQueryPad + c] = QueryPoint{{p[x][0], p[x][1], p[x][2], 0}, {s[x][0], s[x][1], s[x][2], s[x][3]}};
        }
      }
    }
  });
  return ff;
}

namespace {

/// CIELab channel at colour pixel (u, v) (nearest), NaN outside.
inline float labAt(const FrameFeatures& ff, float u, float v, int channel) {
  if (!(u > -0.5f && v > -0.5f && u < static_cast<float>(ff.lab.cols) - 0.5f && v < static_cast<float>(ff.lab.rows) - 0.5f))
    return NAN;
  return labChannel(ff.lab.ptr<std::uint8_t>(static_cast<int>(v + 0.5f))[3 * static_cast<int>(u + 0.5f) + channel], channel);
}

/// Texture value at the query offset o (metres, on the surface plane) of the pixel with geometry g.
inline float textureQuery(const FrameFeatures& ff, const PixelGeometry& g, const float o[3], int channel) {
  const float* M = g.M;
  const float X = g.Pc[0] + M[0] * o[0] + M[1] * o[1], Y = g.Pc[1] + M[2] * o[0] + M[3] * o[1],
              Z = g.Pc[2] + M[4] * o[0] + M[5] * o[1];
  float u, v;
  if (!ff.textureProjector.project(X, Y, Z, u, v)) return NAN;  // NaN geometry fails here too
  return labAt(ff, u, v, channel);
}

inline float standardTextureQuery(const FrameFeatures& ff, int x, int y, const float o[3], int channel) {
  const cv::Vec2f c = ff.texturePixel.at<cv::Vec2f>(y, x);
  return labAt(ff, c[0] + o[0], c[1] + o[1], channel);  // NaN projection: comparisons fail, NaN
}

/// The depth query point (the pixel's point plus the offset rotated onto its surface) and its
/// projection (u, v) into the ToF image; false when it projects nowhere or more than two grid
/// steps outside the image (also when not finite: no float-to-int conversion of such a value).
inline bool projectQuery(const FrameFeatures& ff, const PixelGeometry& g, const float o[3], int step, float& qx, float& qy,
                         float& qz, float& u, float& v) {
  const float* R = g.R;
  qx = g.P[0] + R[0] * o[0] + R[1] * o[1] + R[2] * o[2];
  qy = g.P[1] + R[3] * o[0] + R[4] * o[1] + R[5] * o[2];
  qz = g.P[2] + R[6] * o[0] + R[7] * o[1] + R[8] * o[2];
  if (!ff.tofProjector.project(qx, qy, qz, u, v)) return false;
  const int W = ff.tofProjector.width, H = ff.tofProjector.height;
  return u > -2.0f * step && v > -2.0f * step && u < static_cast<float>(W + 2 * step) && v < static_cast<float>(H + 2 * step);
}

#if defined(__SSE__)
/// FastProjector::project on four points at once (lanes), the same float operations in the same
/// order lane by lane; the mask of lanes in front of the camera.
inline int projectLanes(const FastProjector& c, __m128 X, __m128 Y, __m128 Z, __m128& u, __m128& v) {
  const int front = _mm_movemask_ps(_mm_cmpgt_ps(Z, _mm_set1_ps(1e-6f)));  // false for NaN
  __m128 x = _mm_div_ps(X, Z), y = _mm_div_ps(Y, Z);
  if (c.distorted) {
    const auto k = [&](int i) { return _mm_set1_ps(c.k[i]); };
    const __m128 one = _mm_set1_ps(1.0f), two = _mm_set1_ps(2.0f);
    const __m128 r2 = _mm_add_ps(_mm_mul_ps(x, x), _mm_mul_ps(y, y)), r4 = _mm_mul_ps(r2, r2), r6 = _mm_mul_ps(r4, r2);
    __m128 radial = _mm_add_ps(_mm_add_ps(_mm_add_ps(one, _mm_mul_ps(k(0), r2)), _mm_mul_ps(k(1), r4)), _mm_mul_ps(k(4), r6));
    if (c.rational)
      radial = _mm_div_ps(radial, _mm_add_ps(_mm_add_ps(_mm_add_ps(one, _mm_mul_ps(k(5), r2)), _mm_mul_ps(k(6), r4)), _mm_mul_ps(k(7), r6)));
    const __m128 twoK2 = _mm_mul_ps(two, k(2)), twoK3 = _mm_mul_ps(two, k(3));
    const __m128 xd = _mm_add_ps(_mm_add_ps(_mm_mul_ps(x, radial), _mm_mul_ps(_mm_mul_ps(twoK2, x), y)),
                                 _mm_mul_ps(k(3), _mm_add_ps(r2, _mm_mul_ps(_mm_mul_ps(two, x), x))));
    const __m128 yd = _mm_add_ps(_mm_add_ps(_mm_mul_ps(y, radial), _mm_mul_ps(k(2), _mm_add_ps(r2, _mm_mul_ps(_mm_mul_ps(two, y), y)))),
                                 _mm_mul_ps(_mm_mul_ps(twoK3, x), y));
    x = xd, y = yd;
  }
  u = _mm_add_ps(_mm_mul_ps(_mm_set1_ps(c.fx), x), _mm_set1_ps(c.cx));
  v = _mm_add_ps(_mm_mul_ps(_mm_set1_ps(c.fy), y), _mm_set1_ps(c.cy));
  return front;
}

/// textureQuery at the offsets o1 and o2 at once (lanes 0 and 1): the same values.
inline void textureQuery2(const FrameFeatures& ff, const PixelGeometry& g, const float o1[3], const float o2[3], int channel, float& a,
                          float& b) {
  const float* M = g.M;
  const __m128 ox = _mm_setr_ps(o1[0], o2[0], o1[0], o2[0]), oy = _mm_setr_ps(o1[1], o2[1], o1[1], o2[1]);
  const __m128 X = _mm_add_ps(_mm_add_ps(_mm_set1_ps(g.Pc[0]), _mm_mul_ps(_mm_set1_ps(M[0]), ox)), _mm_mul_ps(_mm_set1_ps(M[1]), oy));
  const __m128 Y = _mm_add_ps(_mm_add_ps(_mm_set1_ps(g.Pc[1]), _mm_mul_ps(_mm_set1_ps(M[2]), ox)), _mm_mul_ps(_mm_set1_ps(M[3]), oy));
  const __m128 Z = _mm_add_ps(_mm_add_ps(_mm_set1_ps(g.Pc[2]), _mm_mul_ps(_mm_set1_ps(M[4]), ox)), _mm_mul_ps(_mm_set1_ps(M[5]), oy));
  __m128 u, v;
  const int front = projectLanes(ff.textureProjector, X, Y, Z, u, v);
  alignas(16) float uu[4], vv[4];
  _mm_store_ps(uu, u), _mm_store_ps(vv, v);
  a = front & 1 ? labAt(ff, uu[0], vv[0], channel) : NAN;
  b = front & 2 ? labAt(ff, uu[1], vv[1], channel) : NAN;
}

/// projectQuery at the offsets o1 and o2 at once (lanes 0 and 1): the query points and their
/// projections, and which of the two are in range (bit 0: o1, bit 1: o2).
inline int projectQuery2(const FrameFeatures& ff, const PixelGeometry& g, const float o1[3], const float o2[3], int step, float q[2][3],
                         float uv[2][2]) {
  const float* R = g.R;
  const __m128 ox = _mm_setr_ps(o1[0], o2[0], o1[0], o2[0]), oy = _mm_setr_ps(o1[1], o2[1], o1[1], o2[1]),
               oz = _mm_setr_ps(o1[2], o2[2], o1[2], o2[2]);
  const auto row = [&](int r) {
    return _mm_add_ps(_mm_add_ps(_mm_add_ps(_mm_set1_ps(g.P[r]), _mm_mul_ps(_mm_set1_ps(R[3 * r]), ox)), _mm_mul_ps(_mm_set1_ps(R[3 * r + 1]), oy)),
                      _mm_mul_ps(_mm_set1_ps(R[3 * r + 2]), oz));
  };
  const __m128 X = row(0), Y = row(1), Z = row(2);
  __m128 u, v;
  int ok = projectLanes(ff.tofProjector, X, Y, Z, u, v);
  const float lo = -2.0f * static_cast<float>(step);
  const __m128 inside = _mm_and_ps(
      _mm_and_ps(_mm_cmpgt_ps(u, _mm_set1_ps(lo)), _mm_cmpgt_ps(v, _mm_set1_ps(lo))),
      _mm_and_ps(_mm_cmplt_ps(u, _mm_set1_ps(static_cast<float>(ff.tofProjector.width + 2 * step))),
                 _mm_cmplt_ps(v, _mm_set1_ps(static_cast<float>(ff.tofProjector.height + 2 * step)))));
  ok &= _mm_movemask_ps(inside);
  alignas(16) float x[4], y[4], z[4], uu[4], vv[4];
  _mm_store_ps(x, X), _mm_store_ps(y, Y), _mm_store_ps(z, Z), _mm_store_ps(uu, u), _mm_store_ps(vv, v);
  for (int i = 0; i < 2; ++i) q[i][0] = x[i], q[i][1] = y[i], q[i][2] = z[i], uv[i][0] = uu[i], uv[i][1] = vv[i];
  return ok & 3;
}
#endif

/// The queries' search is inlined into each query: GCC otherwise keeps nearestInCloud a call
/// (measured in one process: prediction 2.75 -> 2.56 ms at 176x144, 29.1 -> 27.4 ms at 640x480).
#if defined(__GNUC__)
#define TOF_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define TOF_ALWAYS_INLINE inline
#endif

/// std::floor for |x| < 2^31, without the branch the library's takes for large values (SSE2
/// has no rounding instruction).
inline int floorToInt(float x) {
  const int t = static_cast<int>(x);  // towards zero
  return t - (x < static_cast<float>(t));
}

/// Of the 3 x 3 records from `first` (rows `stride` records apart) of a padded cloud, the first
/// in row order at the smallest squared distance to (qx, qy, qz), as 4 * row + column; -1 where
/// none is valid (NaN records: invalid points and padding). One vector of distances per row of
/// candidates; the same float operations, in the same order, as a plain loop over the nine.
TOF_ALWAYS_INLINE int nearestOf3x3(const QueryPoint* first, int stride, float qx, float qy, float qz) {
#if defined(__SSE__)
  const __m128 q = _mm_setr_ps(qx, qy, qz, 0), inf = _mm_set1_ps(INFINITY);
  // Squared distances of a row's three candidates in lanes 0-2 (lane 3 repeats lane 2).
  const auto row = [&](const QueryPoint* c) {
    __m128 a = _mm_sub_ps(_mm_load_ps(c[0].p), q), b = _mm_sub_ps(_mm_load_ps(c[1].p), q), e = _mm_sub_ps(_mm_load_ps(c[2].p), q);
    a = _mm_mul_ps(a, a), b = _mm_mul_ps(b, b), e = _mm_mul_ps(e, e);
    // Transposed: the squared x, y and z differences of the three candidates.
    const __m128 ab01 = _mm_unpacklo_ps(a, b), ab23 = _mm_unpackhi_ps(a, b);
    const __m128 x2 = _mm_shuffle_ps(ab01, e, _MM_SHUFFLE(0, 0, 1, 0));
    const __m128 y2 = _mm_shuffle_ps(ab01, e, _MM_SHUFFLE(1, 1, 3, 2));
    const __m128 z2 = _mm_shuffle_ps(ab23, e, _MM_SHUFFLE(2, 2, 1, 0));
    // minps returns its second operand where the first is NaN: invalid and padding -> infinity.
    return _mm_min_ps(_mm_add_ps(_mm_add_ps(x2, y2), z2), inf);
  };
  const __m128 d0 = row(first), d1 = row(first + stride), d2 = row(first + 2 * stride);
  __m128 m = _mm_min_ps(d0, _mm_min_ps(d1, d2));
  m = _mm_min_ps(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(2, 3, 0, 1)));
  m = _mm_min_ps(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(1, 0, 3, 2)));
  if (!(_mm_cvtss_f32(m) < INFINITY)) return -1;
  // The first candidate in row order at the minimum: the lowest set bit, 4 per row.
  const unsigned hits = static_cast<unsigned>(_mm_movemask_ps(_mm_cmpeq_ps(d0, m))) |
                        static_cast<unsigned>(_mm_movemask_ps(_mm_cmpeq_ps(d1, m))) << 4 |
                        static_cast<unsigned>(_mm_movemask_ps(_mm_cmpeq_ps(d2, m))) << 8;
  return __builtin_ctz(hits);
#else
  float best = INFINITY;
  int nearest = -1;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      const QueryPoint* p = first + r * stride + c;
      const float ex = p->p[0] - qx, ey = p->p[1] - qy, ez = p->p[2] - qz;
      const float dist = ex * ex + ey * ey + ez * ez;
      if (dist < best) best = dist, nearest = 4 * r + c;
    }
  return nearest;
#endif
}

/// The pixel of the padded cloud (`stride` records a row) nearest the query point: the query is
/// projected into the ToF image, its nearest cell (gx, gy) of the grid (every step-th pixel)
/// found, and the 3 x 3 cells around it compared in 3D. The first of the nine in row order at
/// the smallest distance; -1 where the query projects nowhere, more than two grid steps outside
/// the image, or no candidate is valid. (gx, gy) get the centre cell.
TOF_ALWAYS_INLINE int nearestInCloud(const FrameFeatures& ff, const QueryPoint* cloud, int gridWidth, const PixelGeometry& g, const float o[3],
                          int step, int& gx, int& gy) {
  float qx, qy, qz, u, v;
  if (!projectQuery(ff, g, o, step, qx, qy, qz, u, v)) return -1;
  // Centre within two grid steps of the image, so the candidates are within three: inside the padding.
  const float inv = 1.0f / static_cast<float>(step);
  gx = floorToInt(u * inv + 0.5f), gy = floorToInt(v * inv + 0.5f);
  const int stride = gridWidth + 2 * kQueryPad;
  const QueryPoint* first = cloud + static_cast<ptrdiff_t>(gy - 1 + kQueryPad) * stride + (gx - 1 + kQueryPad);
  return nearestOf3x3(first, stride, qx, qy, qz);
}

/// The FPFH queries' search, on their grid's padded cloud: the grid cell (row-major, ceil(W /
/// step) a row) whose pixel's 3D point is nearest the query point, or -1.
inline int nearestGridCell(const FrameFeatures& ff, const PixelGeometry& g, const float o[3]) {
  const int gw = (ff.width() + ff.fpfhStep - 1) / ff.fpfhStep;
  int gx = 0, gy = 0;
  const int hit = nearestInCloud(ff, ff.fpfhCloud.data(), gw, g, o, ff.fpfhStep, gx, gy);
  return hit < 0 ? -1 : (gy - 1 + (hit >> 2)) * gw + gx - 1 + (hit & 3);
}

/// The shape queries' search, at queryStep on the padded query cloud: the record of the nearest
/// pixel, whose shape channels are on the line just loaded; nullptr where there is none.
inline const QueryPoint* nearestQueryPoint(const FrameFeatures& ff, const PixelGeometry& g, const float o[3]) {
  const int step = ff.queryStep, qw = (ff.width() + step - 1) / step;
  int gx = 0, gy = 0;
  const int hit = nearestInCloud(ff, ff.queryCloud.data(), qw, g, o, step, gx, gy);
  if (hit < 0) return nullptr;
  return ff.queryCloud.data() + static_cast<ptrdiff_t>(gy - 1 + kQueryPad + (hit >> 2)) * (qw + 2 * kQueryPad) + gx - 1 + kQueryPad + (hit & 3);
}

#if defined(__SSE__)
/// nearestInCloud for the offsets o1 and o2 at once: hit[i] and the centre cells (gx[i], gy[i]).
TOF_ALWAYS_INLINE void nearestInCloud2(const FrameFeatures& ff, const QueryPoint* cloud, int gridWidth, const PixelGeometry& g, const float o1[3],
                                       const float o2[3], int step, int hit[2], int gx[2], int gy[2]) {
  float q[2][3], uv[2][2];
  const int ok = projectQuery2(ff, g, o1, o2, step, q, uv);
  const float inv = 1.0f / static_cast<float>(step);
  const int stride = gridWidth + 2 * kQueryPad;
  for (int i = 0; i < 2; ++i) {
    hit[i] = -1;
    if (!(ok >> i & 1)) continue;
    gx[i] = floorToInt(uv[i][0] * inv + 0.5f), gy[i] = floorToInt(uv[i][1] * inv + 0.5f);
    const QueryPoint* first = cloud + static_cast<ptrdiff_t>(gy[i] - 1 + kQueryPad) * stride + (gx[i] - 1 + kQueryPad);
    hit[i] = nearestOf3x3(first, stride, q[i][0], q[i][1], q[i][2]);
  }
}

/// shapeQuery at o1 and o2 at once.
inline void shapeQuery2(const FrameFeatures& ff, const PixelGeometry& g, const float o1[3], const float o2[3], int channel, float& a,
                        float& b) {
  const int step = ff.queryStep, qw = (ff.width() + step - 1) / step;
  int hit[2], gx[2] = {0, 0}, gy[2] = {0, 0};
  nearestInCloud2(ff, ff.queryCloud.data(), qw, g, o1, o2, step, hit, gx, gy);
  float out[2];
  for (int i = 0; i < 2; ++i)
    out[i] = hit[i] < 0 ? NAN
                        : ff.queryCloud.data()[static_cast<ptrdiff_t>(gy[i] - 1 + kQueryPad + (hit[i] >> 2)) * (qw + 2 * kQueryPad) + gx[i] - 1 +
                                               kQueryPad + (hit[i] & 3)]
                              .shape[channel];
  a = out[0], b = out[1];
}

/// fpfhQuery at o1 and o2 at once.
inline void fpfhQuery2(const FrameFeatures& ff, const PixelGeometry& g, const float o1[3], const float o2[3], const float*& hp,
                       const float*& hq) {
  const int gw = (ff.width() + ff.fpfhStep - 1) / ff.fpfhStep;
  int hit[2], gx[2] = {0, 0}, gy[2] = {0, 0};
  nearestInCloud2(ff, ff.fpfhCloud.data(), gw, g, o1, o2, ff.fpfhStep, hit, gx, gy);
  const float* h[2] = {nullptr, nullptr};
  for (int i = 0; i < 2; ++i) {
    if (hit[i] < 0) continue;
    const float* row = ff.fpfh.ptr<float>((gy[i] - 1 + (hit[i] >> 2)) * gw + gx[i] - 1 + (hit[i] & 3));
    h[i] = std::isfinite(row[0]) ? row : nullptr;
  }
  hp = h[0], hq = h[1];
}
#endif

inline float shapeQuery(const FrameFeatures& ff, const PixelGeometry& g, const float o[3], int channel) {
  const QueryPoint* p = nearestQueryPoint(ff, g, o);
  return p ? p->shape[channel] : NAN;
}

inline const float* fpfhQuery(const FrameFeatures& ff, const PixelGeometry& g, const float o[3]) {
  const int cell = nearestGridCell(ff, g, o);
  if (cell < 0) return nullptr;
  const float* h = ff.fpfh.ptr<float>(cell);
  return std::isfinite(h[0]) ? h : nullptr;
}

inline float combine(Function fn, float a, float b) {
  switch (fn) {
    case Function::Value: return a;
    case Function::Abs: return std::abs(a);
    case Function::Sum: return a + b;
    case Function::Difference: return a - b;
    case Function::Product: return a * b;
    case Function::AbsSum: return std::abs(a + b);
    case Function::AbsDifference: return std::abs(a - b);
    case Function::AbsProduct: return std::abs(a * b);
    case Function::ChiSquared: break;
  }
  return NAN;
}

}  // namespace

float evaluate(const NodeFunction& f, const FrameFeatures& ff, int x, int y) {
  const PixelGeometry& g = ff.geometry[static_cast<size_t>(y * ff.tofProjector.width + x)];
  switch (f.kind) {
    case FeatureKind::Texture: {
#if defined(__SSE__)
      // Two queries: projected together (the same values as one by one).
      if (f.binary()) {
        float a, b;
        textureQuery2(ff, g, f.p, f.q, f.channel, a, b);
        return combine(f.fn, a, b);
      }
#endif
      const float a = textureQuery(ff, g, f.p, f.channel);
      return f.binary() ? combine(f.fn, a, textureQuery(ff, g, f.q, f.channel)) : combine(f.fn, a, 0);
    }
    case FeatureKind::StandardTexture: {
      const float a = standardTextureQuery(ff, x, y, f.p, f.channel);
      return f.binary() ? combine(f.fn, a, standardTextureQuery(ff, x, y, f.q, f.channel)) : combine(f.fn, a, 0);
    }
    case FeatureKind::Shape: {
#if defined(__SSE__)
      if (f.binary()) {
        float a, b;
        shapeQuery2(ff, g, f.p, f.q, f.channel, a, b);
        return combine(f.fn, a, b);
      }
#endif
      const float a = shapeQuery(ff, g, f.p, f.channel);
      return f.binary() ? combine(f.fn, a, shapeQuery(ff, g, f.q, f.channel)) : combine(f.fn, a, 0);
    }
    case FeatureKind::Fpfh: {
#if defined(__SSE__)
      const float *hp = nullptr, *hq = nullptr;
      if (f.binary()) {
        fpfhQuery2(ff, g, f.p, f.q, hp, hq);
        if (!hp || !hq) return NAN;
      } else {
        hp = fpfhQuery(ff, g, f.p);
        if (!hp) return NAN;
        return combine(f.fn, hp[f.channel], 0);
      }
#else
      const float* hp = fpfhQuery(ff, g, f.p);
      if (!hp) return NAN;
      if (!f.binary()) return combine(f.fn, hp[f.channel], 0);
      const float* hq = fpfhQuery(ff, g, f.q);
      if (!hq) return NAN;
#endif
      if (f.fn != Function::ChiSquared) return combine(f.fn, hp[f.channel], hq[f.channel]);
      float chi = 0;
      for (int k = 0; k < geometry::kFpfhBins; ++k) {
        const float s = hp[k] + hq[k];
        if (s > 0) chi += (hp[k] - hq[k]) * (hp[k] - hq[k]) / s;
      }
      return chi;
    }
  }
  return NAN;
}

PixelSet gridPixels(const std::vector<FrameFeatures>& frames, int step, const std::vector<cv::Mat>* labels) {
  if (step < 1) throw InvalidArgumentError("subsampling must be at least 1");
  if (labels && labels->size() != frames.size()) throw InvalidArgumentError("one label image per frame is needed");
  PixelSet s;
  for (size_t f = 0; f < frames.size(); ++f) {
    const cv::Mat& pts = frames[f].points;
    const cv::Mat* lab = labels ? &(*labels)[f] : nullptr;
    if (lab && (lab->size() != pts.size() || lab->type() != CV_16UC1))
      throw InvalidArgumentError("the label image of frame " + std::to_string(f) + " (" + std::to_string(lab->cols) + "x" +
                                 std::to_string(lab->rows) + ") does not match its depth image (" +
                                 std::to_string(pts.cols) + "x" + std::to_string(pts.rows) + ")");
    for (int y = 0; y < pts.rows; y += step)
      for (int x = 0; x < pts.cols; x += step)
        if (std::isfinite(pts.at<cv::Vec3f>(y, x)[2]) && (!lab || lab->at<std::uint16_t>(y, x) != 0))
          s.add(static_cast<int>(f), x, y);
  }
  return s;
}

cv::Mat featureMatrix(const std::vector<NodeFunction>& functions, const std::vector<FrameFeatures>& frames,
                      const PixelSet& pixels, const JobControl& job) {
  cv::Mat m = memory::hugePageMat(static_cast<int>(pixels.size()), static_cast<int>(functions.size()), CV_32FC1);
  std::atomic<long> done{0};
  const long total = static_cast<long>(pixels.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, pixels.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
    job.checkCancelled();
    for (size_t i = r.begin(); i != r.end(); ++i) {
      const FrameFeatures& ff = frames[static_cast<size_t>(pixels.frame[i])];
      float* row = m.ptr<float>(static_cast<int>(i));
      for (size_t k = 0; k < functions.size(); ++k) row[k] = evaluate(functions[k], ff, pixels.x[i], pixels.y[i]);
    }
    job.report(done += static_cast<long>(r.size()), total, "features");
  });
  return m;
}

}  // namespace tof::features
