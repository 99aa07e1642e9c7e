#include "core/registration/registration.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error/errors.h"

namespace tof {
namespace {

/// Radius (colour pixels) over which one ToF point is splatted: half the spacing of
/// neighbouring ToF points in the colour image, rounded (`cover`: rounded up, so that splats
/// leave no holes), at least one pixel.
int splatRadius(const ColourProjection& p, bool cover) {
  std::vector<float> d;
  for (int y = 0; y < p.uv.rows; y += 4)
    for (int x = 1; x < p.uv.cols; x += 4) {
      const cv::Vec2f a = p.uv.at<cv::Vec2f>(y, x - 1), b = p.uv.at<cv::Vec2f>(y, x);
      if (std::isfinite(a[0]) && std::isfinite(b[0])) d.push_back(static_cast<float>(cv::norm(a - b)));
    }
  if (d.empty()) return 1;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  const double half = 0.5 * d[d.size() / 2];
  return std::max(1, static_cast<int>(cover ? std::ceil(half) : std::lround(half)));
}

/// The nearest depth (and the index of its ToF pixel) over each colour pixel.
void zBuffer(const ColourProjection& p, const CameraModel& cam, int radius, cv::Mat& z, cv::Mat& owner) {
  z.create(cam.height(), cam.width(), CV_32FC1);
  z.setTo(std::numeric_limits<float>::infinity());
  owner.create(cam.height(), cam.width(), CV_32SC1);
  owner.setTo(-1);
  for (int y = 0; y < p.uv.rows; ++y)
    for (int x = 0; x < p.uv.cols; ++x) {
      if (!p.inImage.at<std::uint8_t>(y, x)) continue;
      const cv::Vec2f uv = p.uv.at<cv::Vec2f>(y, x);
      const float d = p.depth.at<float>(y, x);
      const int u0 = static_cast<int>(std::lround(uv[0])), v0 = static_cast<int>(std::lround(uv[1]));
      for (int v = std::max(0, v0 - radius); v <= std::min(cam.height() - 1, v0 + radius); ++v)
        for (int u = std::max(0, u0 - radius); u <= std::min(cam.width() - 1, u0 + radius); ++u)
          if (d < z.at<float>(v, u)) {
            z.at<float>(v, u) = d;
            owner.at<int>(v, u) = y * p.uv.cols + x;
          }
    }
}

}  // namespace

bool isLeftOfToF(const ColourCamera& camera) { return camera.colourFromTof.inverse().translation().x() < 0; }

ColourProjection projectIntoColour(const cv::Mat& points, const ColourCamera& camera) {
  if (points.type() != CV_32FC3) throw InvalidArgumentError("projectIntoColour needs a CV_32FC3 organized cloud");
  ColourProjection p;
  p.uv.create(points.size(), CV_32FC2);
  p.depth.create(points.size(), CV_32FC1);
  p.inImage = cv::Mat::zeros(points.size(), CV_8UC1);
  for (int y = 0; y < points.rows; ++y)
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
  return p;
}

cv::Mat detectOcclusion(const ColourProjection& p, const ColourCamera& camera, OcclusionMethod method,
                        bool cameraIsLeftOfToF, double toleranceColourPx, double depthTolerance) {
  cv::Mat occluded = cv::Mat::zeros(p.uv.size(), CV_8UC1);
  if (method == OcclusionMethod::None) return occluded;
  if (method == OcclusionMethod::ScanOrder) {
    // A camera left of the ToF camera sees near things shifted right: scanning a ToF row left
    // to right, the colour column normally grows; where it falls back behind the furthest
    // column reached so far, the colour camera's view there is blocked by what came before.
    // For a camera on the right, scan right to left with the column decreasing.
    const int w = p.uv.cols;
    const float sign = cameraIsLeftOfToF ? 1.0f : -1.0f;  // scan so that the colour column grows
    for (int y = 0; y < p.uv.rows; ++y) {
      // `reached` is the furthest column seen so far, `halfStep` half the column step there.
      // Inside a hidden band its far end is the occluder's true edge, which lies up to half a
      // step beyond the occluder's last pixel; continuous surfaces never run back at all.
      float reached = -std::numeric_limits<float>::infinity(), halfStep = 0, previous = NAN;
      bool inBand = false;
      for (int i = 0; i < w; ++i) {
        const int x = cameraIsLeftOfToF ? i : w - 1 - i;
        const float u = sign * p.uv.at<cv::Vec2f>(y, x)[0];
        if (!std::isfinite(u)) {
          previous = NAN;
          continue;
        }
        inBand = u < reached + (inBand ? halfStep : 0.0f) - static_cast<float>(toleranceColourPx);
        if (inBand) {
          if (p.inImage.at<std::uint8_t>(y, x)) occluded.at<std::uint8_t>(y, x) = 255;
        } else {
          halfStep = std::isfinite(previous) && u > previous ? 0.5f * std::min(u - previous, 8.0f) : 0.0f;
          reached = std::max(reached, u);
        }
        previous = u;
      }
    }
    return occluded;
  }
  // Depth test in the colour image with each ToF pixel's footprint there (a little over half
  // its neighbours' spacing each way, so footprints close up): a point is hidden when a point
  // nearer by more than the tolerance covers its projection.
  const int W = camera.camera.width(), H = camera.camera.height(), cell = 4;
  const int gw = (W + cell - 1) / cell, gh = (H + cell - 1) / cell;
  std::vector<std::vector<int>> grid(static_cast<size_t>(gw * gh));
  const float fallback = 0.5f * static_cast<float>(splatRadius(p, false));
  cv::Mat half(p.uv.size(), CV_32FC2, cv::Scalar(fallback, fallback));
  for (int y = 0; y < p.uv.rows; ++y)
    for (int x = 0; x < p.uv.cols; ++x) {
      const cv::Vec2f c = p.uv.at<cv::Vec2f>(y, x);
      if (!std::isfinite(c[0])) continue;
      auto spacing = [&](int dx, int dy, int axis) {
        float s = 0;
        int n = 0;
        for (int k : {-1, 1}) {
          const int nx = x + k * dx, ny = y + k * dy;
          if (nx < 0 || ny < 0 || nx >= p.uv.cols || ny >= p.uv.rows) continue;
          const cv::Vec2f q = p.uv.at<cv::Vec2f>(ny, nx);
          if (std::isfinite(q[0]) && std::abs(p.depth.at<float>(ny, nx) - p.depth.at<float>(y, x)) < 0.05f) {
            s += std::abs(q[axis] - c[axis]);
            ++n;
          }
        }
        return n ? 0.55f * s / static_cast<float>(n) : fallback;
      };
      half.at<cv::Vec2f>(y, x) = cv::Vec2f(std::min(spacing(1, 0, 0), 4.0f), std::min(spacing(0, 1, 1), 4.0f));
      const int gx = std::clamp(static_cast<int>(c[0]) / cell, 0, gw - 1), gy = std::clamp(static_cast<int>(c[1]) / cell, 0, gh - 1);
      if (c[0] > -8 && c[1] > -8 && c[0] < W + 8 && c[1] < H + 8) grid[static_cast<size_t>(gy * gw + gx)].push_back(y * p.uv.cols + x);
    }
  for (int y = 0; y < p.uv.rows; ++y)
    for (int x = 0; x < p.uv.cols; ++x) {
      if (!p.inImage.at<std::uint8_t>(y, x)) continue;
      const cv::Vec2f c = p.uv.at<cv::Vec2f>(y, x);
      const float d = p.depth.at<float>(y, x);
      const float limit = d / (1 + static_cast<float>(depthTolerance)) - 0.01f;
      const int gx = static_cast<int>(c[0]) / cell, gy = static_cast<int>(c[1]) / cell;
      bool hidden = false;
      for (int j = std::max(0, gy - 2); j <= std::min(gh - 1, gy + 2) && !hidden; ++j)
        for (int i = std::max(0, gx - 2); i <= std::min(gw - 1, gx + 2) && !hidden; ++i)
          for (int q : grid[static_cast<size_t>(j * gw + i)]) {
            const int qy = q / p.uv.cols, qx = q % p.uv.cols;
            if (p.depth.at<float>(qy, qx) >= limit) continue;
            const cv::Vec2f cq = p.uv.at<cv::Vec2f>(qy, qx), h = half.at<cv::Vec2f>(qy, qx);
            if (std::abs(cq[0] - c[0]) <= h[0] && std::abs(cq[1] - c[1]) <= h[1]) {
              hidden = true;
              break;
            }
          }
      if (hidden) occluded.at<std::uint8_t>(y, x) = 255;
    }
  return occluded;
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
  for (size_t c : order) {
    const ColourCamera& cam = rig.colour[c];
    const cv::Mat& img = colourImages[c];
    if (img.type() != CV_8UC3 || img.cols != cam.camera.width() || img.rows != cam.camera.height())
      throw InvalidArgumentError("colour image " + std::to_string(c) + " does not match camera '" + cam.camera.name() + "'");
    const ColourProjection p = projectIntoColour(points, cam);
    const cv::Mat occ = detectOcclusion(p, cam, method, isLeftOfToF(cam));
    for (int y = 0; y < points.rows; ++y)
      for (int x = 0; x < points.cols; ++x) {
        if (occ.at<std::uint8_t>(y, x)) out.occluded.at<std::uint8_t>(y, x) |= static_cast<std::uint8_t>(1u << c);
        if (out.valid.at<std::uint8_t>(y, x) || !p.inImage.at<std::uint8_t>(y, x) || occ.at<std::uint8_t>(y, x)) continue;
        const cv::Vec2f uv = p.uv.at<cv::Vec2f>(y, x);
        out.colour.at<cv::Vec3b>(y, x) = img.at<cv::Vec3b>(static_cast<int>(std::lround(uv[1])), static_cast<int>(std::lround(uv[0])));
        out.valid.at<std::uint8_t>(y, x) = 255;
        out.source.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(1 + c);
      }
  }
  return out;
}

void mapOntoColourImage(const cv::Mat& points, const cv::Mat& labels, const ColourCamera& camera, cv::Mat& depthOut,
                        cv::Mat& labelsOut) {
  if (!labels.empty() && (labels.type() != CV_16UC1 || labels.size() != points.size()))
    throw InvalidArgumentError("mapOntoColourImage: labels must be CV_16UC1 on the ToF grid");
  const ColourProjection p = projectIntoColour(points, camera);
  cv::Mat z, owner;
  zBuffer(p, camera.camera, splatRadius(p, true), z, owner);
  depthOut.create(z.size(), CV_32FC1);
  labelsOut = cv::Mat::zeros(z.size(), CV_16UC1);
  for (int v = 0; v < z.rows; ++v)
    for (int u = 0; u < z.cols; ++u) {
      const int o = owner.at<int>(v, u);
      depthOut.at<float>(v, u) = o < 0 ? NAN : z.at<float>(v, u);
      if (o >= 0 && !labels.empty()) labelsOut.at<std::uint16_t>(v, u) = labels.at<std::uint16_t>(o / points.cols, o % points.cols);
    }
}

cv::Mat depthEdgesOnColour(const cv::Mat& points, const ColourCamera& camera, double jump) {
  cv::Mat depth, labels;
  mapOntoColourImage(points, cv::Mat(), camera, depth, labels);
  cv::Mat edges = cv::Mat::zeros(depth.size(), CV_8UC1);
  const float j = static_cast<float>(jump);
  for (int v = 0; v + 1 < depth.rows; ++v)
    for (int u = 0; u + 1 < depth.cols; ++u) {
      const float a = depth.at<float>(v, u), r = depth.at<float>(v, u + 1), b = depth.at<float>(v + 1, u);
      if (!std::isfinite(a)) continue;
      if ((std::isfinite(r) && std::abs(r - a) > j) || (std::isfinite(b) && std::abs(b - a) > j)) edges.at<std::uint8_t>(v, u) = 255;
    }
  return edges;
}

}  // namespace tof
