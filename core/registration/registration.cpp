#include "core/registration/registration.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "core/error/errors.h"
#include "core/imaging/lab.h"

namespace tof::registration {
namespace {

/// Largest depth step (metres) between neighbouring ToF pixels on one surface.
inline float continuity(float depth) { return std::max(0.01f, 0.025f * depth); }

/// One ToF pixel's footprint (or the unseen wall behind a depth step) projected into the
/// colour image: four corners in order around it, in colour pixels, and their depth in the
/// colour camera's frame.
struct ProjectedQuad {
  float u[4], v[4], z[4];
  int owner;
};

/// Projects the four 3D corners (ToF frame) of a planar-ish patch; false when one cannot be projected.
bool projectQuad(const ColourCamera& camera, const Eigen::Vector3d (&q)[4], int owner, ProjectedQuad& out) {
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d pc = camera.colourFromTof * q[k];
    Eigen::Vector2d c;
    if (!camera.camera.project(pc, c)) return false;
    out.u[k] = static_cast<float>(c.x());
    out.v[k] = static_cast<float>(c.y());
    out.z[k] = static_cast<float>(pc.z());
  }
  out.owner = owner;
  return true;
}

/// A z-buffer in the colour image: triangles drawn with their depth interpolated
/// (perspective-correct, through 1/z), the nearest kept with the index of its ToF pixel.
/// Draws only colour rows [rowBegin, rowEnd), so bands of rows can be drawn in parallel; each
/// band sees the quads in the same order, so the result is the same as one pass over all.
class ColourZBuffer {
 public:
  ColourZBuffer(cv::Mat& z, cv::Mat& owner, int rowBegin, int rowEnd) : z_(z), owner_(owner), rowBegin_(rowBegin), rowEnd_(rowEnd) {}

  void drawQuad(const ProjectedQuad& q) {
    drawTriangle(q, 0, 1, 2);
    drawTriangle(q, 0, 2, 3);
  }

 private:
  void drawTriangle(const ProjectedQuad& q, int ia, int ib, int ic) {
    const double ax = q.u[ia], ay = q.v[ia], bx = q.u[ib], by = q.v[ib], cx = q.u[ic], cy = q.v[ic];
    const double u0 = std::min({ax, bx, cx}), u1 = std::max({ax, bx, cx});
    const double v0 = std::min({ay, by, cy}), v1 = std::max({ay, by, cy});
    if (u1 - u0 > 256 || v1 - v0 > 256) return;  // a point at the edge of the view, thrown wide
    const int vs = std::max(rowBegin_, static_cast<int>(std::ceil(v0))), ve = std::min(rowEnd_ - 1, static_cast<int>(std::floor(v1)));
    const int us = std::max(0, static_cast<int>(std::ceil(u0))), ue = std::min(z_.cols - 1, static_cast<int>(std::floor(u1)));
    if (vs > ve || us > ue) return;  // no pixel centre inside (most of a small footprint's triangles)
    const double area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    if (std::abs(area) < 1e-9) return;
    // Barycentric weights as affine functions of the pixel, w = e(p, q; u, v) / area with
    // e = (q - p) x ((u, v) - p): w(u, v) = gu * u + gv * v + g0, stepped along each row.
    struct Weight { double gu, gv, g0; };
    const double inv = 1.0 / area;
    auto weight = [inv](double px, double py, double qx, double qy) {
      return Weight{-(qy - py) * inv, (qx - px) * inv, ((qy - py) * px - (qx - px) * py) * inv};
    };
    const Weight wa = weight(bx, by, cx, cy), wb = weight(cx, cy, ax, ay), wc = weight(ax, ay, bx, by);
    const double iza = 1.0 / q.z[ia], izb = 1.0 / q.z[ib], izc = 1.0 / q.z[ic];
    const double slack = -1e-6;  // shared edges belong to both triangles: no cracks
    for (int v = vs; v <= ve; ++v) {
      float* zRow = z_.ptr<float>(v);
      int* ownerRow = owner_.ptr<int>(v);
      double a = wa.gu * us + wa.gv * v + wa.g0, b = wb.gu * us + wb.gv * v + wb.g0, c = wc.gu * us + wc.gv * v + wc.g0;
      for (int u = us; u <= ue; ++u, a += wa.gu, b += wb.gu, c += wc.gu) {
        if (a < slack || b < slack || c < slack) continue;
        const float depth = static_cast<float>(1.0 / (a * iza + b * izb + c * izc));
        if (depth < zRow[u]) {
          zRow[u] = depth;
          ownerRow[u] = q.owner;
        }
      }
    }
  }

  cv::Mat& z_;
  cv::Mat& owner_;
  const int rowBegin_, rowEnd_;
};

/// The ToF surface drawn into the colour image, nearest first: every valid pixel's square
/// (corners half a pixel each way), each corner at the mean depth of the pixels around it on
/// the same surface, so neighbours share corners exactly and close up (at their own depths,
/// a millimetre's parallax opens cracks a tenth of a pixel wide); a silhouette ends half a
/// ToF pixel past its last point, which is where the true edge lies on average. With
/// `wallDepth` > 0, each depth step between neighbours also gets the wall the ToF camera
/// cannot see behind it (from the near pixel's edge back along the ToF rays, at most
/// `wallDepth` metres): the unseen side of a solid object, which a camera beside the ToF
/// camera does see and which hides what lies behind.
/// `z` (CV_32FC1, +inf where nothing lands) is the depth in the colour camera's frame,
/// `owner` (CV_32SC1, -1 where none) the index y * width + x of the ToF pixel drawn there
/// (for a wall, its near pixel).
/// Two passes, each on every core: the quads of each ToF row projected, then bands of colour
/// rows drawn from the ToF rows whose quads reach them.
void rasteriseFootprints(const cv::Mat& points, const CameraModel& tof, const ColourCamera& camera, double wallDepth,
                         cv::Mat& z, cv::Mat& owner) {
  const int w = points.cols, h = points.rows;
  // Rays through the ToF pixel corners, distortion removed once for the whole grid.
  std::vector<Eigen::Vector3d> ray(static_cast<size_t>((w + 1) * (h + 1)));
  tbb::parallel_for(tbb::blocked_range<int>(0, h + 1, 8), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y != rows.end(); ++y)
      for (int x = 0; x <= w; ++x) ray[static_cast<size_t>(y * (w + 1) + x)] = tof.ray(Eigen::Vector2d(x - 0.5, y - 0.5));
  });
  auto depthAt = [&](int x, int y) { return points.at<cv::Vec3f>(y, x)[2]; };
  auto valid = [&](int x, int y) { const float d = depthAt(x, y); return std::isfinite(d) && d > 0; };
  // The 3D corner k (0 top left, then clockwise) of pixel (x, y) on its own surface.
  const int dx[4] = {0, 1, 1, 0}, dy[4] = {0, 0, 1, 1};
  auto corner = [&](int x, int y, int k) {
    const int cx = x + dx[k], cy = y + dy[k];
    const float own = depthAt(x, y);
    double sum = 0;
    int n = 0;
    for (int ny = std::max(0, cy - 1); ny <= std::min(h - 1, cy); ++ny)
      for (int nx = std::max(0, cx - 1); nx <= std::min(w - 1, cx); ++nx)
        if (valid(nx, ny) && std::abs(depthAt(nx, ny) - own) <= continuity(own)) {
          sum += depthAt(nx, ny);
          ++n;
        }
    return Eigen::Vector3d(ray[static_cast<size_t>(cy * (w + 1) + cx)] * (sum / n));
  };
  // A grid corner where every valid pixel around it lies on one surface (most of them) is the
  // same point for all of them: projected once here. `shared` tells which.
  std::vector<float> cornerU(static_cast<size_t>((w + 1) * (h + 1))), cornerV(cornerU.size()), cornerZ(cornerU.size());
  std::vector<std::uint8_t> shared(cornerU.size(), 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, h + 1, 8), [&](const tbb::blocked_range<int>& rows) {
    for (int cy = rows.begin(); cy != rows.end(); ++cy)
      for (int cx = 0; cx <= w; ++cx) {
        float lo = std::numeric_limits<float>::infinity(), hi = -lo;
        double sum = 0;
        int n = 0;
        for (int ny = std::max(0, cy - 1); ny <= std::min(h - 1, cy); ++ny)
          for (int nx = std::max(0, cx - 1); nx <= std::min(w - 1, cx); ++nx)
            if (valid(nx, ny)) {
              sum += depthAt(nx, ny);
              ++n;
              lo = std::min(lo, depthAt(nx, ny));
              hi = std::max(hi, depthAt(nx, ny));
            }
        // Each pixel takes the neighbours within continuity(own depth) of its own: all of them
        // when the nearest and the farthest are within reach of each other.
        if (n == 0 || hi - lo > continuity(lo) || hi - lo > continuity(hi)) continue;
        const size_t i = static_cast<size_t>(cy * (w + 1) + cx);
        const Eigen::Vector3d pc = camera.colourFromTof * Eigen::Vector3d(ray[i] * (sum / n));
        Eigen::Vector2d c;
        if (!camera.camera.project(pc, c)) continue;
        cornerU[i] = static_cast<float>(c.x());
        cornerV[i] = static_cast<float>(c.y());
        cornerZ[i] = static_cast<float>(pc.z());
        shared[i] = 1;
      }
  });
  // Pass 1: each ToF row's quads in drawing order (a pixel's square, then its walls) and the
  // colour rows they span.
  std::vector<std::vector<ProjectedQuad>> quads(static_cast<size_t>(h));
  std::vector<float> rowTop(static_cast<size_t>(h), std::numeric_limits<float>::infinity());
  std::vector<float> rowBottom(static_cast<size_t>(h), -std::numeric_limits<float>::infinity());
  tbb::parallel_for(tbb::blocked_range<int>(0, h, 4), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y != rows.end(); ++y) {
      std::vector<ProjectedQuad>& row = quads[static_cast<size_t>(y)];
      row.reserve(static_cast<size_t>(w));
      auto bound = [&](const ProjectedQuad& pq) {
        for (float v : pq.v) {
          rowTop[static_cast<size_t>(y)] = std::min(rowTop[static_cast<size_t>(y)], v);
          rowBottom[static_cast<size_t>(y)] = std::max(rowBottom[static_cast<size_t>(y)], v);
        }
      };
      auto add = [&](const Eigen::Vector3d (&q)[4], int ownerIndex) {
        ProjectedQuad pq;
        if (!projectQuad(camera, q, ownerIndex, pq)) return;
        row.push_back(pq);
        bound(pq);
      };
      for (int x = 0; x < w; ++x) {
        if (!valid(x, y)) continue;
        ProjectedQuad pq;
        bool projected = true;
        for (int k = 0; k < 4 && projected; ++k) {
          const size_t i = static_cast<size_t>((y + dy[k]) * (w + 1) + x + dx[k]);
          if (shared[i]) {
            pq.u[k] = cornerU[i];
            pq.v[k] = cornerV[i];
            pq.z[k] = cornerZ[i];
            continue;
          }
          const Eigen::Vector3d pc = camera.colourFromTof * corner(x, y, k);
          Eigen::Vector2d c;
          projected = camera.camera.project(pc, c);
          pq.u[k] = static_cast<float>(c.x());
          pq.v[k] = static_cast<float>(c.y());
          pq.z[k] = static_cast<float>(pc.z());
        }
        if (projected) {
          pq.owner = y * w + x;
          row.push_back(pq);
          bound(pq);
        }
        if (wallDepth <= 0) continue;
        // Right and lower neighbours: the shared edge is corners 1-2 / 3-2 of this pixel and
        // 0-3 / 0-1 of the neighbour.
        for (const auto& [nx, ny, a, b, na, nb] : {std::array<int, 6>{x + 1, y, 1, 2, 0, 3}, std::array<int, 6>{x, y + 1, 3, 2, 0, 1}}) {
          if (nx >= w || ny >= h || !valid(nx, ny) || std::abs(depthAt(nx, ny) - depthAt(x, y)) <= continuity(std::min(depthAt(x, y), depthAt(nx, ny))))
            continue;
          // Near edge first; the far edge comes forward to at most `wallDepth` behind it.
          const bool own = depthAt(x, y) < depthAt(nx, ny);
          Eigen::Vector3d wall[4] = {corner(x, y, a), corner(x, y, b), corner(nx, ny, nb), corner(nx, ny, na)};
          if (!own) {
            std::swap(wall[0], wall[3]);
            std::swap(wall[1], wall[2]);
          }
          for (int k : {2, 3})
            if (wall[k].z() > wall[3 - k].z() + wallDepth) wall[k] *= (wall[3 - k].z() + wallDepth) / wall[k].z();
          add(wall, own ? y * w + x : ny * w + nx);
        }
      }
    }
  });
  // Pass 2: bands of colour rows, each drawn from every ToF row that reaches it, in order.
  z.create(camera.camera.height(), camera.camera.width(), CV_32FC1);
  z.setTo(std::numeric_limits<float>::infinity());
  owner.create(z.size(), CV_32SC1);
  owner.setTo(-1);
  const int band = 64;
  tbb::parallel_for(tbb::blocked_range<int>(0, (z.rows + band - 1) / band, 1), [&](const tbb::blocked_range<int>& bands) {
    for (int b = bands.begin(); b != bands.end(); ++b) {
      const int top = b * band, bottom = std::min(z.rows, top + band);
      ColourZBuffer buffer(z, owner, top, bottom);
      for (int y = 0; y < h; ++y) {
        if (rowBottom[static_cast<size_t>(y)] < static_cast<float>(top) - 1 || rowTop[static_cast<size_t>(y)] > static_cast<float>(bottom) + 1) continue;
        for (const ProjectedQuad& q : quads[static_cast<size_t>(y)]) buffer.drawQuad(q);
      }
    }
  });
}

/// The seed's scan order along epipolar lines. From a ToF pixel's point P the line of sight
/// to the colour camera's centre C runs, in the ToF image, along P's epipolar line towards the
/// side the colour camera sits on; the seed scans ToF rows because its cameras sit beside the
/// ToF camera, and a rig whose cameras also sit a little above or below tilts those lines.
/// Walking the line in half-pixel steps, P is hidden where a ToF point passed on the way lies
/// in front of the line of sight (nearer to the ToF camera than the sight line at that pixel):
/// that point then lands beyond P in the colour image, the order of the colour positions
/// along the line breaks, and it is the nearer of the two that the colour camera sees. Each
/// pass is the pixel nearest the step, so an occluder reaches half a pixel past its last point.
/// `nearby` holds, at each ToF pixel, the nearest depth within kSkipRadius pixels (+inf where
/// none): where even that lies behind the line of sight, no pixel that close can be passed in
/// front of it, now or further on (the line only comes nearer), and the walk jumps ahead.
constexpr int kSkipRadius = 4;

bool hiddenAlongEpipolarLine(const cv::Mat& points, const cv::Mat& nearby, const CameraModel& tof, const Eigen::Vector3d& C,
                             int x, int y, double nearest, double depthTolerance, double occluderDepth) {
  const cv::Vec3f q = points.at<cv::Vec3f>(y, x);
  const Eigen::Vector3d P(q[0], q[1], q[2]), D = C - P;
  const double length = D.norm();
  if (length <= 0) return false;
  const Intrinsics& k = tof.intrinsics();
  // Along the sight line X(s) = P + s D, near P (a few per cent of the way) is the surface
  // P lies on; an occluder must be nearer to the colour camera by the tolerance and a centimetre.
  double s = depthTolerance + 0.01 / length;
  for (int steps = 0; steps < 4 * (points.cols + points.rows); ++steps) {
    const Eigen::Vector3d X = P + s * D;
    if (X.z() < nearest || X.z() <= 0) return false;  // nothing in the frame is that near
    Eigen::Vector2d px;
    if (!tof.project(X, px) || !tof.contains(px)) return false;
    const int qx = static_cast<int>(std::lround(px.x())), qy = static_cast<int>(std::lround(px.y()));
    const float d = points.at<cv::Vec3f>(qy, qx)[2];
    const double front = X.z() * (1 - 0.25 * depthTolerance);
    if ((qx != x || qy != y) && std::isfinite(d) && d < front && X.z() - d < occluderDepth) return true;
    // Next step: half a pixel further in the image (pinhole derivative of the projection).
    const double du = k.fx * (D.x() * X.z() - X.x() * D.z()) / (X.z() * X.z());
    const double dv = k.fy * (D.y() * X.z() - X.y() * D.z()) / (X.z() * X.z());
    const double speed = std::max(std::abs(du), std::abs(dv));
    if (speed < 1e-9) return false;  // the line of sight is the ToF ray itself
    double next = s + 0.5 / speed;
    if (nearby.at<float>(qy, qx) >= front) {
      // Nothing within kSkipRadius pixels is in front: on to where the line leaves that square
      // (the steps that land inside it could only find what is not there).
      for (double jump = (kSkipRadius - 1) / speed; jump > 0.5 / speed; jump *= 0.5) {
        Eigen::Vector2d ahead;
        if (!tof.project(P + (s + jump) * D, ahead)) continue;
        if (std::max(std::abs(ahead.x() - qx), std::abs(ahead.y() - qy)) <= kSkipRadius - 1) {
          next = s + jump;
          break;
        }
      }
    }
    s = next;
  }
  return false;
}

/// Bilinear CIELab (OpenCV's 8-bit scale) of `lab` at (u, v); false outside.
bool labAt(const cv::Mat& lab, float u, float v, float out[3]) {
  if (!(u >= 0 && v >= 0 && u <= static_cast<float>(lab.cols - 1) && v <= static_cast<float>(lab.rows - 1))) return false;
  const int u0 = std::min(static_cast<int>(u), lab.cols - 2), v0 = std::min(static_cast<int>(v), lab.rows - 2);
  const float fu = u - static_cast<float>(u0), fv = v - static_cast<float>(v0);
  const cv::Vec3b a = lab.at<cv::Vec3b>(v0, u0), b = lab.at<cv::Vec3b>(v0, u0 + 1), c = lab.at<cv::Vec3b>(v0 + 1, u0),
                  d = lab.at<cv::Vec3b>(v0 + 1, u0 + 1);
  for (int k = 0; k < 3; ++k)
    out[k] = (1 - fv) * ((1 - fu) * a[k] + fu * b[k]) + fv * ((1 - fu) * c[k] + fu * d[k]);
  return true;
}

/// 255 where the 3 x 3 neighbourhood of a pixel holds both answers of `mask` (0 / 255): where
/// its 3 x 3 maximum and minimum differ.
cv::Mat boundaryBand(const cv::Mat& mask) {
  cv::Mat high, low;
  const cv::Mat square = cv::Mat::ones(3, 3, CV_8UC1);
  cv::dilate(mask, high, square, cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
  cv::erode(mask, low, square, cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
  return high != low;
}

/// The depth (colour camera's frame) something must be nearer than to hide a point at `depth`.
inline float hidingDepth(float depth, double depthTolerance) {
  return depth / (1 + static_cast<float>(depthTolerance)) - 0.01f;
}

/// A point is hidden where what the z-buffer `z` holds over its own projection is nearer by the
/// tolerance (relative) and a centimetre: the coverage between the four colour pixels around
/// the projection (bilinear weights), hidden when most of it is nearer.
cv::Mat hiddenInZBuffer(const ColourProjection& p, const cv::Mat& z, double depthTolerance) {
  cv::Mat occluded = cv::Mat::zeros(p.uv.size(), CV_8UC1);
  for (int y = 0; y < p.uv.rows; ++y)
    for (int x = 0; x < p.uv.cols; ++x) {
      if (!p.inImage.at<std::uint8_t>(y, x)) continue;
      const cv::Vec2f c = p.uv.at<cv::Vec2f>(y, x);
      const float limit = hidingDepth(p.depth.at<float>(y, x), depthTolerance);
      const int u0 = static_cast<int>(std::floor(c[0])), v0 = static_cast<int>(std::floor(c[1]));
      const float fu = c[0] - static_cast<float>(u0), fv = c[1] - static_cast<float>(v0);
      float nearer = 0;
      for (int j = 0; j <= 1; ++j)
        for (int i = 0; i <= 1; ++i) {
          const int u = std::clamp(u0 + i, 0, z.cols - 1), v = std::clamp(v0 + j, 0, z.rows - 1);
          if (z.at<float>(v, u) < limit) nearer += (i ? fu : 1 - fu) * (j ? fv : 1 - fv);
        }
      if (nearer > 0.5f) occluded.at<std::uint8_t>(y, x) = 255;
    }
  return occluded;
}

/// refineOcclusionByColour with each camera's z-buffer (`z`, `owner` from rasteriseFootprints) given.
void refineByColour(int tofWidth, const std::vector<cv::Mat>& colourImages, const std::vector<ColourProjection>& projections,
                    const std::vector<cv::Mat>& z, const std::vector<cv::Mat>& owner, std::vector<cv::Mat>& occluded,
                    double contrast, double match) {
  const size_t n = colourImages.size();
  std::vector<cv::Mat> lab(n), band(n);
  for (size_t c = 0; c < n; ++c) {
    imaging::bgrToLab(colourImages[c], lab[c]);  // beside training's own conversions: see bgrToLab
    band[c] = boundaryBand(occluded[c]);
  }
  auto dist2 = [](const float* a, const float* b) {
    return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]);
  };
  const float minContrast = static_cast<float>(contrast * contrast), maxMismatch = static_cast<float>(match * match);
  std::vector<cv::Mat> refined(n);
  for (size_t c = 0; c < n; ++c) refined[c] = occluded[c].clone();
  for (size_t a = 0; a < n; ++a)
    for (int y = 0; y < occluded[a].rows; ++y)
      for (int x = 0; x < occluded[a].cols; ++x) {
        if (!band[a].at<std::uint8_t>(y, x) || !projections[a].inImage.at<std::uint8_t>(y, x)) continue;
        const cv::Vec2f ua = projections[a].uv.at<cv::Vec2f>(y, x);
        float seen[3];  // what camera a shows where the point lands
        if (!labAt(lab[a], ua[0], ua[1], seen)) continue;
        // The point's own colour, from a camera that clearly sees it (away from its band).
        float own[3];
        bool witness = false;
        for (size_t b = 0; b < n && !witness; ++b) {
          if (b == a || !projections[b].inImage.at<std::uint8_t>(y, x) || occluded[b].at<std::uint8_t>(y, x) || band[b].at<std::uint8_t>(y, x))
            continue;
          const cv::Vec2f ub = projections[b].uv.at<cv::Vec2f>(y, x);
          witness = labAt(lab[b], ub[0], ub[1], own);
        }
        if (!witness) continue;
        // The would-be occluder: the nearest surface drawn within a colour pixel of the
        // projection, nearer by the detectors' default tolerance; its colour where its own
        // point lands in a (it must be seen there itself).
        const float limit = hidingDepth(projections[a].depth.at<float>(y, x), kDepthTolerance);
        int occluder = -1;
        float nearest = limit;
        const int u0 = static_cast<int>(std::lround(ua[0])), v0 = static_cast<int>(std::lround(ua[1]));
        for (int dv = -1; dv <= 1; ++dv)
          for (int du = -1; du <= 1; ++du) {
            const int u = u0 + du, v = v0 + dv;
            if (u < 0 || v < 0 || u >= z[a].cols || v >= z[a].rows) continue;
            if (z[a].at<float>(v, u) < nearest) nearest = z[a].at<float>(v, u), occluder = owner[a].at<int>(v, u);
          }
        if (occluder < 0) continue;
        const int ox = occluder % tofWidth, oy = occluder / tofWidth;
        if (occluded[a].at<std::uint8_t>(oy, ox)) continue;
        const cv::Vec2f uo = projections[a].uv.at<cv::Vec2f>(oy, ox);
        float front[3];
        if (!labAt(lab[a], uo[0], uo[1], front) || dist2(own, front) < minContrast) continue;  // the colours cannot tell
        // Hidden if a shows the occluder's colour rather than the point's; seen only if a
        // shows the point's own colour closely (a colour far from both says nothing).
        const float toFront = dist2(seen, front), toOwn = dist2(seen, own);
        if (toFront < toOwn) refined[a].at<std::uint8_t>(y, x) = 255;
        else if (toOwn < maxMismatch) refined[a].at<std::uint8_t>(y, x) = 0;
      }
  occluded = refined;
}

}  // namespace

ColourProjection projectIntoColour(const cv::Mat& points, const ColourCamera& camera) {
  if (points.type() != CV_32FC3) throw InvalidArgumentError("projectIntoColour needs a CV_32FC3 organized cloud");
  ColourProjection p;
  p.uv.create(points.size(), CV_32FC2);
  p.depth.create(points.size(), CV_32FC1);
  p.inImage = cv::Mat::zeros(points.size(), CV_8UC1);
  tbb::parallel_for(tbb::blocked_range<int>(0, points.rows, 8), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y != rows.end(); ++y)
      for (int x = 0; x < points.cols; ++x) {
        const cv::Vec3f q = points.at<cv::Vec3f>(y, x);
        p.uv.at<cv::Vec2f>(y, x) = cv::Vec2f(NAN, NAN);
        p.depth.at<float>(y, x) = NAN;
        if (!std::isfinite(q[2])) continue;
        // Equations 1-3 of the seed, with the lens distortion of the colour camera.
        const Eigen::Vector3d pc = camera.colourFromTof * Eigen::Vector3d(q[0], q[1], q[2]);
        Eigen::Vector2d px;
        if (!camera.camera.project(pc, px)) continue;
        p.uv.at<cv::Vec2f>(y, x) = cv::Vec2f(static_cast<float>(px.x()), static_cast<float>(px.y()));
        p.depth.at<float>(y, x) = static_cast<float>(pc.z());
        if (camera.camera.contains(px)) p.inImage.at<std::uint8_t>(y, x) = 255;
      }
  });
  return p;
}

cv::Mat detectOcclusion(const cv::Mat& points, const CameraModel& tof, const ColourProjection& p,
                        const ColourCamera& camera, OcclusionMethod method, double depthTolerance, double occluderDepth) {
  if (points.type() != CV_32FC3 || p.uv.size() != points.size())
    throw InvalidArgumentError("detectOcclusion needs the organized cloud the projection was made from");
  if (!(occluderDepth > 0)) throw InvalidArgumentError("detectOcclusion: the occluder depth must be positive (metres)");
  cv::Mat occluded = cv::Mat::zeros(p.uv.size(), CV_8UC1);
  if (method == OcclusionMethod::None) return occluded;
  if (method == OcclusionMethod::ScanOrder) {
    double nearest = std::numeric_limits<double>::infinity();
    for (int y = 0; y < points.rows; ++y)
      for (int x = 0; x < points.cols; ++x) {
        const float d = points.at<cv::Vec3f>(y, x)[2];
        if (std::isfinite(d) && d > 0) nearest = std::min(nearest, static_cast<double>(d));
      }
    const Eigen::Vector3d C = camera.colourFromTof.inverse().translation();  // the colour camera's centre
    cv::Mat depth(points.size(), CV_32FC1), nearby;
    for (int y = 0; y < points.rows; ++y)
      for (int x = 0; x < points.cols; ++x) {
        const float d = points.at<cv::Vec3f>(y, x)[2];
        depth.at<float>(y, x) = std::isfinite(d) && d > 0 ? d : std::numeric_limits<float>::infinity();
      }
    cv::erode(depth, nearby, cv::Mat::ones(2 * kSkipRadius + 1, 2 * kSkipRadius + 1, CV_8UC1), cv::Point(-1, -1), 1,
              cv::BORDER_CONSTANT, cv::Scalar(std::numeric_limits<float>::infinity()));
    tbb::parallel_for(tbb::blocked_range<int>(0, points.rows, 4), [&](const tbb::blocked_range<int>& rows) {
      for (int y = rows.begin(); y != rows.end(); ++y)
        for (int x = 0; x < points.cols; ++x)
          if (p.inImage.at<std::uint8_t>(y, x) &&
              hiddenAlongEpipolarLine(points, nearby, tof, C, x, y, nearest, depthTolerance, occluderDepth))
            occluded.at<std::uint8_t>(y, x) = 255;
    });
    return occluded;
  }
  // Z-buffer: every point's footprint drawn into the colour image, nearest kept.
  cv::Mat z, owner;
  rasteriseFootprints(points, tof, camera, occluderDepth, z, owner);
  return hiddenInZBuffer(p, z, depthTolerance);
}

void refineOcclusionByColour(const cv::Mat& points, const Rig& rig, const std::vector<cv::Mat>& colourImages,
                             const std::vector<ColourProjection>& projections, std::vector<cv::Mat>& occluded, double contrast,
                             double match) {
  const size_t n = rig.colour.size();
  if (points.type() != CV_32FC3 || colourImages.size() != n || projections.size() != n || occluded.size() != n)
    throw InvalidArgumentError("refineOcclusionByColour: the organized cloud, and one image, projection and mask per colour camera");
  std::vector<cv::Mat> z(n), owner(n);
  for (size_t c = 0; c < n; ++c) rasteriseFootprints(points, rig.tof, rig.colour[c], kOccluderDepth, z[c], owner[c]);
  refineByColour(points.cols, colourImages, projections, z, owner, occluded, contrast, match);
}

RegisteredColour registerColour(const cv::Mat& points, const Rig& rig, const std::vector<cv::Mat>& colourImages,
                                OcclusionMethod method, size_t main) {
  if (colourImages.size() != rig.colour.size())
    throw InvalidArgumentError("registerColour: one colour image per colour camera of the rig");
  if (main >= rig.colour.size()) throw InvalidArgumentError("registerColour: the rig has no colour camera " + std::to_string(main));
  RegisteredColour out;
  out.colour = cv::Mat::zeros(points.size(), CV_8UC3);
  out.valid = cv::Mat::zeros(points.size(), CV_8UC1);
  out.source = cv::Mat::zeros(points.size(), CV_8UC1);
  out.occluded = cv::Mat::zeros(points.size(), CV_8UC1);
  // Main camera first, then the others fill what is still empty.
  std::vector<size_t> order = {main};
  for (size_t c = 0; c < rig.colour.size(); ++c)
    if (c != main) order.push_back(c);
  const bool refine = rig.colour.size() >= 2;  // the colours' second opinion needs two cameras
  std::vector<ColourProjection> projections(rig.colour.size());
  std::vector<cv::Mat> occlusion(rig.colour.size()), z(rig.colour.size()), owner(rig.colour.size());
  for (size_t c = 0; c < rig.colour.size(); ++c) {
    const ColourCamera& cam = rig.colour[c];
    const cv::Mat& img = colourImages[c];
    if (img.type() != CV_8UC3 || img.cols != cam.camera.width() || img.rows != cam.camera.height())
      throw InvalidArgumentError("colour image " + std::to_string(c) + " does not match camera '" + cam.camera.name() + "'");
    projections[c] = projectIntoColour(points, cam);
    // The z-buffer serves the detector (if it is the one chosen) and the colours' second opinion.
    if (method == OcclusionMethod::ZBuffer || (refine && method != OcclusionMethod::None))
      rasteriseFootprints(points, rig.tof, cam, kOccluderDepth, z[c], owner[c]);
    occlusion[c] = method == OcclusionMethod::ZBuffer ? hiddenInZBuffer(projections[c], z[c], kDepthTolerance)
                                                      : detectOcclusion(points, rig.tof, projections[c], cam, method);
  }
  if (refine && method != OcclusionMethod::None)
    refineByColour(points.cols, colourImages, projections, z, owner, occlusion, kColourContrast, kColourMatch);
  for (size_t c : order) {
    const cv::Mat& img = colourImages[c];
    const ColourProjection& p = projections[c];
    const cv::Mat& occ = occlusion[c];
    for (int y = 0; y < points.rows; ++y)
      for (int x = 0; x < points.cols; ++x) {
        if (occ.at<std::uint8_t>(y, x)) out.occluded.at<std::uint8_t>(y, x) |= static_cast<std::uint8_t>(1u << c);
        if (out.valid.at<std::uint8_t>(y, x) || !p.inImage.at<std::uint8_t>(y, x) || occ.at<std::uint8_t>(y, x)) continue;
        // The nearest colour pixel. inImage is decided on the projection in double; stored as a
        // float, a u of 3839.49998 becomes 3839.5 at 4K and rounds to 3840, one past the image
        // (on its last row, past the buffer: the workbench crashed registering 4K frames).
        const cv::Vec2f uv = p.uv.at<cv::Vec2f>(y, x);
        const int u = std::clamp(static_cast<int>(std::lround(uv[0])), 0, img.cols - 1);
        const int v = std::clamp(static_cast<int>(std::lround(uv[1])), 0, img.rows - 1);
        out.colour.at<cv::Vec3b>(y, x) = img.at<cv::Vec3b>(v, u);
        out.valid.at<std::uint8_t>(y, x) = 255;
        out.source.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(1 + c);
      }
  }
  return out;
}

void mapOntoColourImage(const cv::Mat& points, const CameraModel& tof, const cv::Mat& labels, const ColourCamera& camera,
                        cv::Mat& depthOut, cv::Mat& labelsOut) {
  if (points.type() != CV_32FC3) throw InvalidArgumentError("mapOntoColourImage needs a CV_32FC3 organized cloud");
  if (!labels.empty() && (labels.type() != CV_16UC1 || labels.size() != points.size()))
    throw InvalidArgumentError("mapOntoColourImage: labels must be CV_16UC1 on the ToF grid");
  cv::Mat z, owner;
  rasteriseFootprints(points, tof, camera, kOccluderDepth, z, owner);
  depthOut.create(z.size(), CV_32FC1);
  labelsOut = cv::Mat::zeros(z.size(), CV_16UC1);
  for (int v = 0; v < z.rows; ++v)
    for (int u = 0; u < z.cols; ++u) {
      const int o = owner.at<int>(v, u);
      depthOut.at<float>(v, u) = o < 0 ? NAN : z.at<float>(v, u);
      if (o >= 0 && !labels.empty()) labelsOut.at<std::uint16_t>(v, u) = labels.at<std::uint16_t>(o / points.cols, o % points.cols);
    }
}

cv::Mat tofPixelsOnColour(const cv::Mat& points, const CameraModel& tof, const ColourCamera& camera) {
  if (points.type() != CV_32FC3) throw InvalidArgumentError("tofPixelsOnColour needs a CV_32FC3 organized cloud");
  cv::Mat z, owner;
  rasteriseFootprints(points, tof, camera, kOccluderDepth, z, owner);
  return owner;
}

cv::Mat depthEdgesOnColour(const cv::Mat& points, const CameraModel& tof, const ColourCamera& camera, double jump) {
  if (points.type() != CV_32FC3) throw InvalidArgumentError("depthEdgesOnColour needs a CV_32FC3 organized cloud");
  // Without the unseen walls: their depth runs smoothly from the near surface to the far one,
  // which would leave no step to find on the sides the colour camera sees.
  cv::Mat depth, owner;
  rasteriseFootprints(points, tof, camera, 0, depth, owner);
  cv::Mat edges = cv::Mat::zeros(depth.size(), CV_8UC1);
  const float j = static_cast<float>(jump);
  // Each pixel against the next drawn pixel to its right and below. Between an object and what
  // lies behind it the colour camera often sees a strip the ToF camera could not (a hole in
  // the drawing); across a strip of up to `bridge` pixels the step still counts, on the near side.
  const int bridge = 6;
  auto mark = [&](int u, int v, int du, int dv) {
    const float a = depth.at<float>(v, u);
    for (int k = 1; k <= bridge; ++k) {
      const int uu = u + k * du, vv = v + k * dv;
      if (uu >= depth.cols || vv >= depth.rows) return;
      const float b = depth.at<float>(vv, uu);
      if (!std::isfinite(b)) continue;
      if (std::abs(b - a) > j) {
        if (a < b) edges.at<std::uint8_t>(v, u) = 255;
        else edges.at<std::uint8_t>(vv, uu) = 255;
      }
      return;
    }
  };
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u)
      if (std::isfinite(depth.at<float>(v, u))) {
        mark(u, v, 1, 0);
        mark(u, v, 0, 1);
      }
  return edges;
}

}  // namespace tof::registration
