#include "core/objects/tracking.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/geometry/point_cloud.h"
#include "core/objects/camshift.h"
#include "core/objects/object_classifier.h"
#include "core/objects/plane_fit.h"

namespace tof::objects {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) { return 1000 * std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string fmt(const char* f, double a = 0, double b = 0, double c = 0) {
  char buf[200];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

/// The histogram bin of a BGR colour: hue bins for coloured pixels, then dark, grey, bright.
int colourCode(const cv::Vec3b& bgr, const TrackerSettings& s) {
  const int b = bgr[0], g = bgr[1], r = bgr[2];
  const int mx = std::max({r, g, b}), mn = std::min({r, g, b});
  const double v = mx / 255.0, sat = mx > 0 ? static_cast<double>(mx - mn) / mx : 0.0;
  if (sat < s.minSaturation || mx == mn) return s.hueBins + (v < s.darkValue ? 0 : v > s.brightValue ? 2 : 1);
  double h;  // degrees
  const double d = mx - mn;
  if (mx == r)
    h = 60.0 * (g - b) / d;
  else if (mx == g)
    h = 120.0 + 60.0 * (b - r) / d;
  else
    h = 240.0 + 60.0 * (r - g) / d;
  if (h < 0) h += 360;
  return std::min(s.hueBins - 1, static_cast<int>(h / 360.0 * s.hueBins));
}

/// The colour camera a tracker reads, or null when the rig or the frame lacks it.
const cv::Mat* colourImage(const io::Frame& frame, const Rig& rig, int camera) {
  const auto c = static_cast<size_t>(camera);
  if (c >= rig.colour.size() || c >= frame.colour.size() || frame.colour[c].empty() || frame.colour[c].type() != CV_8UC3) return nullptr;
  return &frame.colour[c];
}

/// The colour the colour camera sees at a ToF point, false when outside its image.
bool colourAt(const cv::Vec3f& p, const ColourCamera& cam, const cv::Mat& image, cv::Vec3b& out) {
  const Eigen::Vector3d pc = cam.colourFromTof * Eigen::Vector3d(p[0], p[1], p[2]);
  Eigen::Vector2d px;
  if (!cam.camera.project(pc, px)) return false;
  const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
  if (u < 0 || v < 0 || u >= image.cols || v >= image.rows) return false;
  out = image.at<cv::Vec3b>(v, u);
  return true;
}

/// Centroid and principal axes (largest variance first, right-handed) of points.
void poseOf(const std::vector<Eigen::Vector3f>& pts, Eigen::Vector3f& centroid, Eigen::Matrix3f& axes) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& p : pts) sum += p.cast<double>();
  const Eigen::Vector3d mean = sum / std::max<size_t>(1, pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) {
    const Eigen::Vector3d e = p.cast<double>() - mean;
    cov.noalias() += e * e.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov / std::max<size_t>(1, pts.size()));
  Eigen::Matrix3d a;
  a.col(0) = eig.eigenvectors().col(2);
  a.col(1) = eig.eigenvectors().col(1);
  a.col(2) = a.col(0).cross(a.col(1));
  centroid = mean.cast<float>();
  axes = a.allFinite() ? Eigen::Matrix3f(a.cast<float>()) : Eigen::Matrix3f::Identity();
}

/// Axes with the signs of the previous frame's (eigenvectors' signs are arbitrary).
Eigen::Matrix3f keepSigns(Eigen::Matrix3f axes, const Eigen::Matrix3f& previous) {
  for (int i = 0; i < 2; ++i)
    if (axes.col(i).dot(previous.col(i)) < 0) axes.col(i) = -axes.col(i);
  axes.col(2) = axes.col(0).cross(axes.col(1));
  return axes;
}

double iou(const cv::Rect& a, const cv::Rect& b) {
  const double i = (a & b).area();
  const double u = a.area() + b.area() - i;
  return u > 0 ? i / u : 0.0;
}

std::string nameOf(const TrackedObject& t) {
  return "track " + std::to_string(t.id) + (t.className.empty() ? std::string() : " (" + t.className + ")");
}

/// What the tracker reads of a frame: its back-projected cloud and the colour camera's image.
struct FrameView {
  const cv::Mat& points;
  const cv::Mat* colour;
  const Rig& rig;
  cv::Mat* codes = nullptr;  ///< CV_8UC1 on the depth grid, each pixel's colour code once looked up (kUnknown before), shared by the tracks
};
constexpr std::uint8_t kUnknownCode = 255, kOutsideCode = 254;

/// The back-projection over `roi` of the depth grid: colour histogram x depth band x table band.
cv::Mat backProjection(const ObjectTracker::Track& t, const FrameView& f, const cv::Rect& roi, float zPredicted, const Plane& plane,
                       const TrackerSettings& s, const SegmentationSettings& seg) {
  cv::Mat prob = cv::Mat::zeros(roi.size(), CV_32FC1);
  const bool colour = !t.histogram.empty() && f.colour;
  const ColourCamera* cam = colour ? &f.rig.colour[static_cast<size_t>(s.colourCamera)] : nullptr;
  const float inner = t.depthHalf + static_cast<float>(s.depthMargin), margin = static_cast<float>(s.depthMargin);
  for (int y = 0; y < roi.height; ++y) {
    const auto* p = f.points.ptr<cv::Vec3f>(roi.y + y) + roi.x;
    auto* out = prob.ptr<float>(y);
    for (int x = 0; x < roi.width; ++x) {
      const cv::Vec3f q = p[x];
      if (!std::isfinite(q[2])) continue;
      if (plane.found()) {
        const float h = plane.height(Eigen::Vector3f(q[0], q[1], q[2]));
        if (h < seg.bandMin || h > seg.bandMax) continue;
      }
      const float dz = std::abs(q[2] - zPredicted);
      const float wd = dz <= inner ? 1.0f : std::max(0.0f, 1.0f - (dz - inner) / margin);
      if (wd <= 0) continue;
      float wc = 1;
      if (colour) {
        std::uint8_t code = f.codes ? f.codes->at<std::uint8_t>(roi.y + y, roi.x + x) : kUnknownCode;
        if (code == kUnknownCode) {
          cv::Vec3b c;
          code = colourAt(q, *cam, *f.colour, c) ? static_cast<std::uint8_t>(colourCode(c, s)) : kOutsideCode;
          if (f.codes) f.codes->at<std::uint8_t>(roi.y + y, roi.x + x) = code;
        }
        wc = code == kOutsideCode ? 0.3f : t.histogram[code];
      }
      out[x] = wd * wc;
    }
  }
  return prob;
}

/// The points of `window` (depth grid) whose back-projection (over `roi`) passes, within `gate` of `centre`.
std::vector<Eigen::Vector3f> posePoints(const cv::Mat& points, const cv::Mat& prob, const cv::Rect& roi, const cv::Rect& window,
                                        const Eigen::Vector3f& centre, float gate, float minProbability) {
  std::vector<Eigen::Vector3f> out;
  const cv::Rect w = window & roi;
  const float gate2 = gate * gate;
  for (int y = w.y; y < w.y + w.height; ++y) {
    const auto* p = points.ptr<cv::Vec3f>(y);
    const auto* b = prob.ptr<float>(y - roi.y);
    for (int x = w.x; x < w.x + w.width; ++x) {
      if (b[x - roi.x] < minProbability) continue;
      const Eigen::Vector3f q(p[x][0], p[x][1], p[x][2]);
      if ((q - centre).squaredNorm() <= gate2) out.push_back(q);
    }
  }
  return out;
}

cv::Rect searchRegion(const cv::Rect& window, int margin, const cv::Size& size) {
  const int mx = margin + window.width / 4, my = margin + window.height / 4;
  return cv::Rect(window.x - mx, window.y - my, window.width + 2 * mx, window.height + 2 * my) & cv::Rect(0, 0, size.width, size.height);
}

bool touches(const cv::Rect& r, const cv::Size& size) {
  return r.x <= 0 || r.y <= 0 || r.x + r.width >= size.width || r.y + r.height >= size.height;
}

/// The fraction of sampled valid points within the plane's tolerance.
double planeFraction(const cv::Mat& points, const Plane& plane, double tolerance) {
  int valid = 0, near = 0;
  for (int y = 0; y < points.rows; y += 8) {
    const auto* p = points.ptr<cv::Vec3f>(y);
    for (int x = 0; x < points.cols; x += 8) {
      if (!std::isfinite(p[x][2])) continue;
      ++valid;
      near += std::abs(plane.height(Eigen::Vector3f(p[x][0], p[x][1], p[x][2]))) <= tolerance;
    }
  }
  return valid > 0 ? static_cast<double>(near) / valid : 0.0;
}

}  // namespace

std::string trackStateName(TrackState s) {
  switch (s) {
    case TrackState::Tracked: return "tracked";
    case TrackState::Redetected: return "redetected";
    case TrackState::Lost: return "lost";
  }
  return "?";
}

void TrackerSettings::validate() const {
  auto range = [](const char* name, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi))
      throw InvalidArgumentError(std::string("tracker setting ") + name + " is " + fmt("%g", v) + "; it must lie within " + fmt("%g", lo) +
                                 ".." + fmt("%g", hi));
  };
  range("hueBins", hueBins, 4, 180);
  range("minSaturation", minSaturation, 0, 1);
  range("darkValue", darkValue, 0, 1);
  range("brightValue", brightValue, darkValue, 1);
  range("depthMargin", depthMargin, 0.001, 2);
  range("searchMargin", searchMargin, 0, 1000);
  range("camShiftIterations", camShiftIterations, 1, 1000);
  range("poseMinProbability", poseMinProbability, 0, 1);
  range("poseGate", poseGate, 0.1, 20);
  range("lostMass", lostMass, 0, 1);
  range("lostPoints", lostPoints, 0, 1);
  range("minPoints", minPoints, 1, 1e7);
  range("minWindow", minWindow, 1, 1000);
  range("maxStep", maxStep, 0.001, 10);
  range("duplicateDistance", duplicateDistance, 0, 1);
  range("mergeOverlap", mergeOverlap, 0, 1);
  range("touchDistance", touchDistance, 0, 1);
  range("redetectEvery", redetectEvery, 1, 100000);
  range("idleRedetectEvery", idleRedetectEvery, 1, 100000);
  range("redetectRadius", redetectRadius, 0.001, 10);
  range("redetectGrowth", redetectGrowth, 0, 1);
  range("maxLostFrames", maxLostFrames, 0, 100000);
  range("planeRefit", planeRefit, 0, 1);
  range("colourCamera", colourCamera, 0, 16);
}

ObjectTracker::ObjectTracker(TrackerSettings settings, SegmentationSettings segmentation, std::shared_ptr<const ObjectClassifier> classifier)
    : settings_(std::move(settings)), segmentation_(std::move(segmentation)), classifier_(std::move(classifier)) {
  settings_.validate();
  segmentation_.validate();
}

ObjectTracker::Track ObjectTracker::newTrack(const SegmentedObject& o, const cv::Mat& points, const cv::Mat& colour, const Rig& rig) {
  Track t;
  TrackedObject& r = t.last;
  r.id = nextId_++;
  r.className = o.className;
  r.classIndex = o.classId > 0 ? o.classId - 1 : -1;
  r.confidence = o.confidence;
  r.state = TrackState::Redetected;
  r.measured = true;
  r.box = o.box;
  r.ellipse = cv::RotatedRect(cv::Point2f(o.box.x + 0.5f * o.box.width, o.box.y + 0.5f * o.box.height),
                              cv::Size2f(static_cast<float>(o.box.width), static_cast<float>(o.box.height)), 0);
  r.centroid = o.centroid;
  r.axes = o.axes;
  r.points = o.pixelCount;
  r.quality = 1;
  r.touchesBorder = o.touchesBorder;
  t.radius = std::max(0.02f, o.halfExtent.norm());
  float zmin = o.centroid.z(), zmax = zmin;
  for (int i = 0; i < o.cloud.rows; ++i) {
    const float z = o.cloud.at<cv::Vec3f>(i)[2];
    zmin = std::min(zmin, z), zmax = std::max(zmax, z);
  }
  t.depthHalf = std::clamp(0.5f * (zmax - zmin), 0.02f, 0.3f);
  // The colour histogram of the object's own points, as the colour camera sees them.
  if (!colour.empty()) {
    const ColourCamera& cam = rig.colour[static_cast<size_t>(settings_.colourCamera)];
    std::vector<float> h(static_cast<size_t>(settings_.hueBins + 3), 0.0f);
    int seen = 0;
    for (int i = 0; i < o.cloud.rows; ++i) {
      cv::Vec3b c;
      if (colourAt(o.cloud.at<cv::Vec3f>(i), cam, colour, c)) h[static_cast<size_t>(colourCode(c, settings_))] += 1, ++seen;
    }
    const float peak = *std::max_element(h.begin(), h.end());
    if (seen >= settings_.minPoints && peak > 0) {
      for (float& v : h) v /= peak;
      t.histogram = std::move(h);
    }
  }
  // References: the back-projection mass in the box and the pose's points, measured as tracking will.
  const FrameView f{points, colour.empty() ? nullptr : &colour, rig};
  const cv::Rect roi = searchRegion(o.box, settings_.searchMargin, points.size());
  const cv::Mat prob = backProjection(t, f, roi, o.centroid.z(), plane_, settings_, segmentation_);
  t.referenceMass = cv::sum(prob((o.box & roi) - roi.tl()))[0];
  t.referencePoints = static_cast<double>(
      posePoints(points, prob, roi, o.box, o.centroid, static_cast<float>(settings_.poseGate) * t.radius, static_cast<float>(settings_.poseMinProbability))
          .size());
  return t;
}

FrameTracks ObjectTracker::begin(const io::Frame& frame, const Rig& rig, const FrameObjects& objects, double detectMs) {
  tracks_.clear();
  mergedPairs_.clear();
  started_ = true;
  frame_ = std::max(frame_, -1) + 1;
  lastDetection_ = frame_;
  plane_ = objects.plane;
  const cv::Mat points = geometry::backProject(frame.depth, rig.tof);
  planeFraction_ = plane_.found() ? planeFraction(points, plane_, segmentation_.planeTolerance) : 0;
  const cv::Mat* colour = colourImage(frame, rig, settings_.colourCamera);
  FrameTracks out;
  out.segmented = true;
  out.detectMs = detectMs;
  ++summary_.detections;
  summary_.detectMs += detectMs;
  for (const SegmentedObject& o : objects.objects) {
    tracks_.push_back(newTrack(o, points, colour ? *colour : cv::Mat(), rig));
    ++summary_.tracks;
  }
  if (objects.objects.empty())
    out.events.push_back("no object on the table" + (objects.note.empty() ? std::string() : ": " + objects.note));
  else
    out.events.push_back(std::to_string(objects.objects.size()) + " object(s) found, " + std::to_string(objects.objects.size()) + " track(s) started");
  return report(frame, std::move(out));
}

FrameTracks ObjectTracker::start(const io::Frame& frame, const Rig& rig, const FrameObjects& recognised) {
  return begin(frame, rig, recognised, 0);
}

FrameTracks ObjectTracker::start(const io::Frame& frame, const Rig& rig, const JobControl& job) {
  const auto t0 = Clock::now();
  FrameObjects fo = segmentObjects(frame, rig, segmentation_, job);
  if (classifier_)
    for (SegmentedObject& o : fo.objects) {
      job.checkCancelled();
      const ObjectPrediction p = classifier_->classify(o);
      o.classId = static_cast<std::uint16_t>(p.classIndex + 1);
      o.className = p.className;
      o.confidence = p.confidence;
    }
  return begin(frame, rig, fo, msSince(t0));
}

void ObjectTracker::checkPlane(const cv::Mat& points, FrameTracks& out) {
  if (!plane_.found() || settings_.planeRefit <= 0) return;
  // A camera that moves moves the table in its frame: the plane follows by least squares on the
  // sampled points near it (a few hundred microseconds), and is fitted afresh only when that
  // leaves too few of them on it.
  const double tol = segmentation_.planeTolerance;
  std::vector<Eigen::Vector3f> near;
  for (int y = 0; y < points.rows; y += 8) {
    const auto* p = points.ptr<cv::Vec3f>(y);
    for (int x = 0; x < points.cols; x += 8)
      if (std::isfinite(p[x][2])) {
        const Eigen::Vector3f q(p[x][0], p[x][1], p[x][2]);
        if (std::abs(plane_.height(q)) <= 3 * tol) near.push_back(q);
      }
  }
  const Plane refined = refinePlane(near, refinePlane(near, plane_, 3 * tol, 1), tol, 2);
  if (refined.found() && refined.normal.allFinite() && refined.normal.dot(plane_.normal) > std::cos(10 * M_PI / 180)) {
    plane_.normal = refined.normal;
    plane_.d = refined.d;
  }
  const double now = planeFraction(points, plane_, tol);
  if (now >= settings_.planeRefit * planeFraction_) return;
  std::string why;
  const Plane p = fitPlane(points, segmentation_, why);
  if (p.found()) {
    plane_ = p;
    planeFraction_ = planeFraction(points, plane_, tol);
    out.events.push_back(fmt("table plane fitted again (%.0f%% of the sampled points still on the old one, %.0f%% on the new)", 100 * now,
                             100 * planeFraction_));
  } else {
    out.events.push_back("the table plane no longer fits and no new one was found (" + why + "); kept the old one");
    planeFraction_ = now;
  }
}

void ObjectTracker::follow(Track& t, const cv::Mat& points, const cv::Mat& colour, cv::Mat& codes, const Rig& rig, FrameTracks& out) {
  TrackedObject& r = t.last;
  const cv::Size size = points.size();
  const Eigen::Vector3f predicted = r.centroid + t.velocity;
  cv::Rect window = r.box + cv::Point(static_cast<int>(std::lround(t.pixelVelocity.x())), static_cast<int>(std::lround(t.pixelVelocity.y())));
  const cv::Rect roi = searchRegion(window, settings_.searchMargin, size);
  auto lose = [&](const std::string& why) {
    if (r.state != TrackState::Lost) {
      ++summary_.lost;
      t.lostAt = r.centroid;
      out.events.push_back(nameOf(r) + " lost: " + why);
    }
    r.state = TrackState::Lost;
    r.measured = false;
    r.merged = false;
    ++r.framesLost;
  };
  cv::Rect inRoi = (window & roi) - roi.tl();
  if (roi.empty() || inRoi.empty()) return lose("its window left the image");
  const FrameView f{points, colour.empty() ? nullptr : &colour, rig, codes.empty() ? nullptr : &codes};
  const cv::Mat prob = backProjection(t, f, roi, predicted.z(), plane_, settings_, segmentation_);
  const cv::RotatedRect ellipse = camShiftWindow(prob, inRoi, settings_.camShiftIterations);
  if (ellipse.size.area() <= 0 || inRoi.width < settings_.minWindow || inRoi.height < settings_.minWindow)
    return lose("its window collapsed (no back-projection left under it)");
  window = inRoi + roi.tl();
  const double mass = cv::sum(prob(inRoi))[0];
  if (mass < settings_.lostMass * t.referenceMass)
    return lose(fmt("back-projection mass %.0f%% of its reference", 100 * mass / std::max(1e-9, t.referenceMass)));
  // The pose: the window's points near where the object should be, then near their own centroid.
  const float gate = static_cast<float>(settings_.poseGate) * t.radius;
  const float minP = static_cast<float>(settings_.poseMinProbability);
  std::vector<Eigen::Vector3f> pts = posePoints(points, prob, roi, window, predicted, gate + t.velocity.norm(), minP);
  Eigen::Vector3f centroid;
  Eigen::Matrix3f axes;
  if (!pts.empty()) {
    poseOf(pts, centroid, axes);
    pts = posePoints(points, prob, roi, window, centroid, gate, minP);
  }
  const double needed = std::max<double>(settings_.minPoints, settings_.lostPoints * t.referencePoints);
  if (static_cast<double>(pts.size()) < needed)
    return lose(fmt("%.0f points in its window and bands, %.0f needed", static_cast<double>(pts.size()), needed));
  poseOf(pts, centroid, axes);
  const float step = (centroid - predicted).norm();
  if (step > settings_.maxStep) return lose(fmt("its centroid jumped %.3f m from where it was expected", step));
  // Measured.
  const Eigen::Vector2f centreBefore(r.box.x + 0.5f * r.box.width, r.box.y + 0.5f * r.box.height);
  const Eigen::Vector2f centreNow(window.x + 0.5f * window.width, window.y + 0.5f * window.height);
  const bool fresh = r.state == TrackState::Redetected;
  const Eigen::Vector3f motion = centroid - r.centroid;
  t.velocity = fresh ? Eigen::Vector3f(0.5f * motion) : Eigen::Vector3f(0.5f * t.velocity + 0.5f * motion);
  t.pixelVelocity = fresh ? Eigen::Vector2f(0.5f * (centreNow - centreBefore)) : Eigen::Vector2f(0.5f * t.pixelVelocity + 0.5f * (centreNow - centreBefore));
  r.axes = keepSigns(axes, r.axes);
  r.centroid = centroid;
  r.box = window;
  r.ellipse = cv::RotatedRect(ellipse.center + cv::Point2f(static_cast<float>(roi.x), static_cast<float>(roi.y)), ellipse.size, ellipse.angle);
  r.points = static_cast<int>(pts.size());
  t.sample.clear();
  for (size_t i = 0, stride = (pts.size() + 255) / 256; i < pts.size(); i += stride) t.sample.push_back(pts[i]);
  r.quality = static_cast<float>(mass / std::max(1e-9, t.referenceMass));
  r.touchesBorder = touches(window, size);
  r.state = TrackState::Tracked;
  r.measured = true;
  r.framesLost = 0;
  if (!r.touchesBorder) {  // the references follow slow changes of view, not an exit through the border
    t.referenceMass = 0.95 * t.referenceMass + 0.05 * mass;
    t.referencePoints = 0.95 * t.referencePoints + 0.05 * static_cast<double>(pts.size());
  }
}

void ObjectTracker::checkPairs(FrameTracks& out) {
  // Two tracks on one object: the weaker is lost (re-detection sorts it out).
  for (size_t i = 0; i < tracks_.size(); ++i)
    for (size_t j = i + 1; j < tracks_.size(); ++j) {
      TrackedObject &a = tracks_[i].last, &b = tracks_[j].last;
      if (!a.measured || !b.measured || (a.centroid - b.centroid).norm() >= settings_.duplicateDistance) continue;
      TrackedObject& weak = a.quality < b.quality ? a : b;
      const TrackedObject& strong = &weak == &a ? b : a;
      ++summary_.lost;
      tracks_[&weak == &a ? i : j].lostAt = weak.centroid;
      out.events.push_back(nameOf(weak) + " lost: it followed the same object as " + nameOf(strong));
      weak.state = TrackState::Lost, weak.measured = false, weak.framesLost = 1;
    }
  // Windows overlapping: objects touching (merged) until they part.
  std::vector<std::pair<int, int>> now;
  for (auto& t : tracks_) t.last.merged = false;
  for (size_t i = 0; i < tracks_.size(); ++i)
    for (size_t j = i + 1; j < tracks_.size(); ++j) {
      TrackedObject &a = tracks_[i].last, &b = tracks_[j].last;
      if (!a.measured || !b.measured) continue;
      const double o = iou(a.box, b.box);
      const cv::Rect grown(a.box.x - 2, a.box.y - 2, a.box.width + 4, a.box.height + 4);
      double gap = 1e9;  // smallest 3D distance between the two samples, when the windows meet
      if ((grown & b.box).area() > 0)
        for (const auto& p : tracks_[i].sample)
          for (const auto& q : tracks_[j].sample) gap = std::min(gap, static_cast<double>((p - q).squaredNorm()));
      gap = std::sqrt(gap);
      if (o < settings_.mergeOverlap && gap > settings_.touchDistance) continue;
      a.merged = b.merged = true;
      now.emplace_back(a.id, b.id);
      if (std::find(mergedPairs_.begin(), mergedPairs_.end(), now.back()) == mergedPairs_.end())
        out.events.push_back(nameOf(a) + " and " + nameOf(b) + " merged: " +
                             (gap <= settings_.touchDistance ? fmt("their points %.3f m apart, ", gap) : std::string()) +
                             fmt("their windows overlap %.0f%%", 100 * o));
    }
  for (const auto& p : mergedPairs_)
    if (std::find(now.begin(), now.end(), p) == now.end()) {
      const bool both = std::any_of(tracks_.begin(), tracks_.end(), [&](const Track& t) { return t.last.id == p.first && t.last.measured; }) &&
                        std::any_of(tracks_.begin(), tracks_.end(), [&](const Track& t) { return t.last.id == p.second && t.last.measured; });
      out.events.push_back("tracks " + std::to_string(p.first) + " and " + std::to_string(p.second) +
                           (both ? " parted: apart again" : " no longer merged (one is lost)"));
    }
  mergedPairs_ = now;
}

void ObjectTracker::redetect(const io::Frame& frame, const Rig& rig, const cv::Mat& points, FrameTracks& out, const JobControl& job) {
  const auto t0 = Clock::now();
  FrameObjects fo = segmentCloud(points, frame, rig, segmentation_, job);
  std::vector<ObjectPrediction> predictions;
  if (classifier_)
    for (SegmentedObject& o : fo.objects) {
      job.checkCancelled();
      const ObjectPrediction p = classifier_->classify(o);
      o.classId = static_cast<std::uint16_t>(p.classIndex + 1);
      o.className = p.className;
      o.confidence = p.confidence;
    }
  lastDetection_ = frame_;
  ++summary_.detections;
  out.segmented = true;
  if (fo.plane.found()) {
    plane_ = fo.plane;
    planeFraction_ = planeFraction(points, plane_, segmentation_.planeTolerance);
  }
  std::vector<char> taken(fo.objects.size(), 0);
  // Detections a measured track already holds: near its centroid, or mostly inside its window
  // (a fragment of the object it follows).
  for (size_t d = 0; d < fo.objects.size(); ++d)
    for (const Track& t : tracks_) {
      const cv::Rect& b = fo.objects[d].box;
      if (t.last.measured && ((fo.objects[d].centroid - t.last.centroid).norm() < t.radius || (b & t.last.box).area() > 0.5 * b.area()))
        taken[d] = 1;
    }
  // Lost tracks, the most recently lost first: the nearest free detection of their class in reach.
  std::vector<size_t> lost;
  for (size_t i = 0; i < tracks_.size(); ++i)
    if (!tracks_[i].last.measured) lost.push_back(i);
  std::sort(lost.begin(), lost.end(), [&](size_t a, size_t b) { return tracks_[a].last.framesLost < tracks_[b].last.framesLost; });
  const cv::Mat* colour = colourImage(frame, rig, settings_.colourCamera);
  for (size_t i : lost) {
    const TrackedObject& r = tracks_[i].last;
    const double reach = std::min(0.5, settings_.redetectRadius + settings_.redetectGrowth * r.framesLost);
    int best = -1;
    double bestDistance = reach;
    for (size_t d = 0; d < fo.objects.size(); ++d) {
      const SegmentedObject& o = fo.objects[d];
      if (taken[d]) continue;
      if (r.classIndex >= 0 && o.classId > 0 && o.classId - 1 != r.classIndex) continue;
      const double dist = (o.centroid - tracks_[i].lostAt).norm();
      if (dist < bestDistance) bestDistance = dist, best = static_cast<int>(d);
    }
    if (best < 0) continue;
    taken[static_cast<size_t>(best)] = 1;
    const int id = r.id, redetections = r.redetections + 1, framesLost = r.framesLost;
    const std::string name = nameOf(r);
    const int next = nextId_;
    Track fresh = newTrack(fo.objects[static_cast<size_t>(best)], points, colour ? *colour : cv::Mat(), rig);
    nextId_ = next;
    fresh.last.id = id;
    fresh.last.redetections = redetections;
    tracks_[i] = std::move(fresh);
    ++summary_.redetections;
    out.events.push_back(name + " found again " + fmt("%.3f m from where it was lost, after %.0f frame(s)", bestDistance, framesLost));
  }
  if (settings_.startNewTracks)
    for (size_t d = 0; d < fo.objects.size(); ++d) {
      if (taken[d]) continue;
      tracks_.push_back(newTrack(fo.objects[d], points, colour ? *colour : cv::Mat(), rig));
      ++summary_.tracks;
      out.events.push_back("new " + nameOf(tracks_.back().last) + ": an object no track held");
    }
  if (fo.objects.empty())
    out.events.push_back("segmentation found no object" + (fo.note.empty() ? std::string() : ": " + fo.note));
  out.detectMs = msSince(t0);
  summary_.detectMs += out.detectMs;
}

FrameTracks ObjectTracker::update(const io::Frame& frame, const Rig& rig, const JobControl& job) {
  if (!started_) return start(frame, rig, job);
  if (frame.depth.empty() || frame.depth.type() != CV_32FC1 || frame.depth.cols != rig.tof.width() || frame.depth.rows != rig.tof.height())
    throw InvalidArgumentError("tracking: frame " + std::to_string(frame_ + 1) + "'s depth image is not the rig's depth camera's " +
                               std::to_string(rig.tof.width()) + "x" + std::to_string(rig.tof.height()) + " CV_32FC1 metres");
  job.checkCancelled();
  ++frame_;
  const auto t0 = Clock::now();
  FrameTracks out;
  const cv::Mat points = geometry::backProject(frame.depth, rig.tof);
  checkPlane(points, out);
  const cv::Mat* colour = colourImage(frame, rig, settings_.colourCamera);
  cv::Mat codes;  // colour codes looked up once a frame for all tracks
  if (colour) codes = cv::Mat(points.size(), CV_8UC1, cv::Scalar(kUnknownCode));
  bool newlyLost = false;
  for (Track& t : tracks_) {
    const bool wasLost = !t.last.measured;
    if (wasLost) {
      t.last.state = TrackState::Lost;
      ++t.last.framesLost;
      continue;  // lost tracks wait for re-detection
    }
    follow(t, points, colour ? *colour : cv::Mat(), codes, rig, out);
    newlyLost = newlyLost || !t.last.measured;
  }
  checkPairs(out);
  for (const Track& t : tracks_) newlyLost = newlyLost || (!t.last.measured && t.last.framesLost == 1);
  // Tracks lost too long end; their last row was lost.
  for (auto it = tracks_.begin(); it != tracks_.end();)
    if (!it->last.measured && it->last.framesLost > settings_.maxLostFrames) {
      out.events.push_back(nameOf(it->last) + " ended: lost for " + std::to_string(it->last.framesLost - 1) + " frames");
      ++summary_.ended;
      it = tracks_.erase(it);
    } else {
      ++it;
    }
  out.trackMs = msSince(t0);
  summary_.trackMs += out.trackMs;
  const bool anyLost = std::any_of(tracks_.begin(), tracks_.end(), [](const Track& t) { return !t.last.measured; });
  const int since = frame_ - lastDetection_;
  if ((anyLost && (newlyLost || since >= settings_.redetectEvery)) || (tracks_.empty() && since >= settings_.idleRedetectEvery))
    redetect(frame, rig, points, out, job);
  return report(frame, std::move(out));
}

FrameTracks ObjectTracker::report(const io::Frame& frame, FrameTracks out) const {
  out.frame = frame_;
  out.timeS = static_cast<double>(frame.tofTimestampNs) * 1e-9;
  for (const Track& t : tracks_) out.tracks.push_back(t.last);
  return out;
}

TrackingRun trackRecording(const std::function<io::Frame(int)>& frameAt, int count, const Rig& rig, std::shared_ptr<const ObjectClassifier> classifier,
                           const SegmentationSettings& segmentation, const TrackerSettings& settings, const JobControl& job) {
  if (count < 1) throw InvalidArgumentError("tracking needs a recording of one frame at least");
  ObjectTracker tracker(settings, segmentation, std::move(classifier));
  TrackingRun run;
  std::string firstNote;
  for (int i = 0; i < count; ++i) {
    job.checkCancelled();
    const io::Frame frame = frameAt(i);
    run.frames.push_back(i == 0 ? tracker.start(frame, rig, job) : tracker.update(frame, rig, job));
    if (i == 0 && !run.frames.back().events.empty()) firstNote = run.frames.back().events.front();
    job.report(i + 1, count, "tracking frame " + std::to_string(i + 1) + " of " + std::to_string(count));
  }
  run.summary = tracker.summary();
  run.summary.frames = count;
  if (run.summary.tracks == 0) run.note = "no object on the table in any of the " + std::to_string(count) + " frames (frame 0: " + firstNote + ")";
  return run;
}

std::string tracksToCsv(const TrackingRun& run) {
  std::string out =
      "frame,time,id,class,confidence,box_x,box_y,box_w,box_h,centroid_x,centroid_y,centroid_z,axis0_x,axis0_y,axis0_z,axis1_x,axis1_y,"
      "axis1_z,axis2_x,axis2_y,axis2_z,state,points,quality\n";
  char buf[512];
  for (const FrameTracks& f : run.frames)
    for (const TrackedObject& t : f.tracks) {
      std::string name = t.className;
      if (name.find_first_of(",\"\n") != std::string::npos) {
        std::string q = "\"";
        for (char c : name) q += c == '"' ? std::string("\"\"") : std::string(1, c);
        name = q + "\"";
      }
      std::snprintf(buf, sizeof buf, "%d,%.6f,%d,%s,%.4f,", f.frame, f.timeS, t.id, name.c_str(), t.confidence);
      out += buf;
      if (t.measured) {
        const Eigen::Matrix3f& a = t.axes;
        std::snprintf(buf, sizeof buf, "%d,%d,%d,%d,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,", t.box.x, t.box.y, t.box.width,
                      t.box.height, t.centroid.x(), t.centroid.y(), t.centroid.z(), a(0, 0), a(1, 0), a(2, 0), a(0, 1), a(1, 1), a(2, 1), a(0, 2),
                      a(1, 2), a(2, 2));
        out += buf;
      } else {
        out += std::string(16, ',');
      }
      std::snprintf(buf, sizeof buf, "%s,%d,%.4f\n", trackStateName(t.state).c_str(), t.measured ? t.points : 0, t.measured ? t.quality : 0.0f);
      out += buf;
    }
  return out;
}

std::string tracksToJson(const TrackingRun& run) {
  const TrackSummary& s = run.summary;
  nlohmann::json frames = nlohmann::json::array();
  for (const FrameTracks& f : run.frames) {
    nlohmann::json tracks = nlohmann::json::array();
    for (const TrackedObject& t : f.tracks) {
      nlohmann::json j = {{"id", t.id}, {"class", t.className}, {"confidence", t.confidence}, {"state", trackStateName(t.state)},
                          {"redetections", t.redetections}, {"frames_lost", t.framesLost}};
      if (t.measured) {
        const Eigen::Matrix3f& a = t.axes;
        j["box"] = {t.box.x, t.box.y, t.box.width, t.box.height};
        j["centroid"] = {t.centroid.x(), t.centroid.y(), t.centroid.z()};
        j["axes"] = {{a(0, 0), a(1, 0), a(2, 0)}, {a(0, 1), a(1, 1), a(2, 1)}, {a(0, 2), a(1, 2), a(2, 2)}};
        j["points"] = t.points;
        j["quality"] = t.quality;
        j["merged"] = t.merged;
        j["touches_border"] = t.touchesBorder;
      } else {
        j["box"] = nullptr, j["centroid"] = nullptr, j["axes"] = nullptr;
      }
      tracks.push_back(j);
    }
    frames.push_back({{"frame", f.frame}, {"time", f.timeS}, {"segmented", f.segmented}, {"track_ms", f.trackMs}, {"detect_ms", f.detectMs},
                      {"events", f.events}, {"tracks", tracks}});
  }
  nlohmann::json j = {{"format", "tofworkbench.object-tracks"},
                      {"version", 1},
                      {"summary",
                       {{"frames", s.frames}, {"tracks", s.tracks}, {"lost", s.lost}, {"redetections", s.redetections}, {"ended", s.ended},
                        {"detections", s.detections}, {"track_ms", s.trackMs}, {"detect_ms", s.detectMs}}},
                      {"note", run.note},
                      {"frames", frames}};
  return j.dump(1) + "\n";
}

}  // namespace tof::objects
