#include "core/features/frame_features.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "core/error/errors.h"
#include "core/geometry/fpfh.h"
#include "core/geometry/point_cloud.h"

namespace tof::features {

FrameFeatures prepareFrame(const Frame& frame, const Rig& rig, const FeatureSpec& spec, const PreprocessSettings& pre,
                           const JobControl& job) {
  spec.validate();
  FrameFeatures ff;
  ff.tof = rig.tof;
  PreprocessResult pr = preprocessDepth(frame.depth, frame.amplitude, rig.tof, pre);
  ff.removed = pr.removed;
  ff.points = backProject(pr.depth, rig.tof);
  job.checkCancelled();
  ff.surface = computeSurface(ff.points, rig.tof, spec.surface);
  if (spec.uses(FeatureKind::Fpfh)) {
    ff.fpfhStep = spec.subsampling;
    ff.fpfh = computeFpfh(ff.points, ff.surface.normals, rig.tof, spec.fpfhRadius, ff.fpfhStep, job);
  }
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
    cv::Mat f32;
    image->convertTo(f32, CV_32FC3, 1.0 / 255.0);
    cv::cvtColor(f32, ff.lab, cv::COLOR_BGR2Lab);
    const Eigen::Matrix3d R = pose.rotation();
    for (int r = 0; r < 3; ++r) {
      ff.textureT[r] = static_cast<float>(pose.translation()[r]);
      for (int c = 0; c < 3; ++c) ff.textureR[r * 3 + c] = static_cast<float>(R(r, c));
    }
    ff.texturePixel.create(ff.points.size(), CV_32FC2);
    for (int y = 0; y < ff.points.rows; ++y)
      for (int x = 0; x < ff.points.cols; ++x) {
        const cv::Vec3f p = ff.points.at<cv::Vec3f>(y, x);
        Eigen::Vector2d px;
        const bool ok = std::isfinite(p[2]) && ff.textureCamera.project(pose * Eigen::Vector3d(p[0], p[1], p[2]), px) &&
                        ff.textureCamera.contains(px);
        ff.texturePixel.at<cv::Vec2f>(y, x) = ok ? cv::Vec2f(static_cast<float>(px.x()), static_cast<float>(px.y()))
                                                 : cv::Vec2f(NAN, NAN);
      }
  }
  return ff;
}

namespace {

inline void rotate(const float* R, const float o[3], float out[3]) {
  out[0] = R[0] * o[0] + R[1] * o[1] + R[2] * o[2];
  out[1] = R[3] * o[0] + R[4] * o[1] + R[5] * o[2];
  out[2] = R[6] * o[0] + R[7] * o[1] + R[8] * o[2];
}

/// CIELab channel at colour pixel (u, v) (nearest), NaN outside.
inline float labAt(const FrameFeatures& ff, double u, double v, int channel) {
  const int x = static_cast<int>(std::lround(u)), y = static_cast<int>(std::lround(v));
  if (!(x >= 0 && y >= 0 && x < ff.lab.cols && y < ff.lab.rows)) return NAN;
  return ff.lab.ptr<float>(y)[3 * x + channel];
}

/// Texture value at the query offset o (metres, on the surface plane) of pixel (x, y).
float textureQuery(const FrameFeatures& ff, int x, int y, const float o[3], int channel) {
  const float* R = ff.surface.rotation.ptr<float>(y) + 9 * x;
  if (!std::isfinite(R[0])) return NAN;
  const cv::Vec3f P = ff.points.at<cv::Vec3f>(y, x);
  float d[3];
  rotate(R, o, d);
  const float q[3] = {P[0] + d[0], P[1] + d[1], P[2] + d[2]};
  float c[3];
  rotate(ff.textureR, q, c);
  Eigen::Vector2d px;
  if (!ff.textureCamera.project(Eigen::Vector3d(c[0] + ff.textureT[0], c[1] + ff.textureT[1], c[2] + ff.textureT[2]), px))
    return NAN;
  return labAt(ff, px.x(), px.y(), channel);
}

float standardTextureQuery(const FrameFeatures& ff, int x, int y, const float o[3], int channel) {
  const cv::Vec2f c = ff.texturePixel.at<cv::Vec2f>(y, x);
  if (!std::isfinite(c[0])) return NAN;
  return labAt(ff, c[0] + o[0], c[1] + o[1], channel);
}

/// The pixel whose 3D point is nearest the query point: the query is projected into the ToF
/// image and the 3 x 3 pixels (or grid cells) around the projection are compared in 3D.
bool nearestPixel(const FrameFeatures& ff, int x, int y, const float o[3], int step, int& bx, int& by) {
  const float* R = ff.surface.rotation.ptr<float>(y) + 9 * x;
  if (!std::isfinite(R[0])) return false;
  const cv::Vec3f P = ff.points.at<cv::Vec3f>(y, x);
  float d[3];
  rotate(R, o, d);
  const cv::Vec3f q(P[0] + d[0], P[1] + d[1], P[2] + d[2]);
  Eigen::Vector2d px;
  if (!ff.tof.project(Eigen::Vector3d(q[0], q[1], q[2]), px)) return false;
  const int gx = static_cast<int>(std::lround(px.x() / step)), gy = static_cast<int>(std::lround(px.y() / step));
  float best = INFINITY;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int cx = (gx + dx) * step, cy = (gy + dy) * step;
      if (cx < 0 || cy < 0 || cx >= ff.points.cols || cy >= ff.points.rows) continue;
      const cv::Vec3f v = ff.points.at<cv::Vec3f>(cy, cx) - q;
      const float dist = v.dot(v);  // NaN for invalid points: never below best
      if (dist < best) best = dist, bx = cx, by = cy;
    }
  return std::isfinite(best);
}

float shapeQuery(const FrameFeatures& ff, int x, int y, const float o[3], int channel) {
  int bx = 0, by = 0;
  if (!nearestPixel(ff, x, y, o, 1, bx, by)) return NAN;
  return ff.surface.shape.ptr<float>(by)[4 * bx + channel];
}

const float* fpfhQuery(const FrameFeatures& ff, int x, int y, const float o[3]) {
  int bx = 0, by = 0;
  if (!nearestPixel(ff, x, y, o, ff.fpfhStep, bx, by)) return nullptr;
  const int gw = (ff.points.cols + ff.fpfhStep - 1) / ff.fpfhStep;
  const float* h = ff.fpfh.ptr<float>((by / ff.fpfhStep) * gw + bx / ff.fpfhStep);
  return std::isfinite(h[0]) ? h : nullptr;
}

float combine(Function fn, float a, float b) {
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
  switch (f.kind) {
    case FeatureKind::Texture: {
      const float a = textureQuery(ff, x, y, f.p, f.channel);
      return f.binary() ? combine(f.fn, a, textureQuery(ff, x, y, f.q, f.channel)) : combine(f.fn, a, 0);
    }
    case FeatureKind::StandardTexture: {
      const float a = standardTextureQuery(ff, x, y, f.p, f.channel);
      return f.binary() ? combine(f.fn, a, standardTextureQuery(ff, x, y, f.q, f.channel)) : combine(f.fn, a, 0);
    }
    case FeatureKind::Shape: {
      const float a = shapeQuery(ff, x, y, f.p, f.channel);
      return f.binary() ? combine(f.fn, a, shapeQuery(ff, x, y, f.q, f.channel)) : combine(f.fn, a, 0);
    }
    case FeatureKind::Fpfh: {
      const float* hp = fpfhQuery(ff, x, y, f.p);
      if (!hp) return NAN;
      if (!f.binary()) return combine(f.fn, hp[f.channel], 0);
      const float* hq = fpfhQuery(ff, x, y, f.q);
      if (!hq) return NAN;
      if (f.fn != Function::ChiSquared) return combine(f.fn, hp[f.channel], hq[f.channel]);
      float chi = 0;
      for (int k = 0; k < kFpfhBins; ++k) {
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
  cv::Mat m(static_cast<int>(pixels.size()), static_cast<int>(functions.size()), CV_32FC1);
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
