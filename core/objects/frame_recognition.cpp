#include "core/objects/frame_recognition.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

#include "core/objects/object_classifier.h"
#include "core/registration/registration.h"

namespace tof::objects {
namespace {

double millisecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<std::vector<cv::Point>> outlineOf(const cv::Mat& mask, cv::Point offset) {
  std::vector<std::vector<cv::Point>> contours;
  if (mask.empty()) return contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE, offset);
  return contours;
}

}  // namespace

FrameRecognition recogniseFrame(const io::Frame& frame, const Rig& rig, const SegmentationSettings& settings,
                                const ObjectClassifier* classifier, const JobControl& job) {
  FrameRecognition r;
  auto t0 = std::chrono::steady_clock::now();
  r.found = segmentObjects(frame, rig, settings, job);
  r.segmentMs = millisecondsSince(t0);
  if (!classifier) return r;
  t0 = std::chrono::steady_clock::now();
  r.predictions.reserve(r.found.objects.size());
  for (SegmentedObject& o : r.found.objects) {
    job.checkCancelled();
    ObjectPrediction p = classifier->classify(o);
    o.classId = static_cast<std::uint16_t>(p.classIndex + 1);
    o.className = p.className;
    o.confidence = p.confidence;
    r.predictions.push_back(std::move(p));
  }
  r.classifyMs = millisecondsSince(t0);
  return r;
}

std::vector<std::vector<cv::Point>> objectOutline(const SegmentedObject& object, const Rig& rig, int colourCamera, int gap) {
  if (colourCamera < 0) return outlineOf(object.mask, object.box.tl());
  if (static_cast<size_t>(colourCamera) >= rig.colour.size() || object.cloud.empty()) return {};
  const ColourCamera& cam = rig.colour[static_cast<size_t>(colourCamera)];
  const registration::ColourProjection proj = registration::projectIntoColour(object.cloud, cam);
  std::vector<cv::Point> px;
  px.reserve(static_cast<size_t>(object.cloud.rows));
  for (int i = 0; i < object.cloud.rows; ++i)
    if (proj.inImage.at<std::uint8_t>(i)) {
      const cv::Vec2f uv = proj.uv.at<cv::Vec2f>(i);
      px.emplace_back(cvRound(uv[0]), cvRound(uv[1]));
    }
  if (px.empty()) return {};
  // Neighbouring depth pixels land (colour focal length / depth focal length) pixels apart: a
  // closing of that size, plus the gap asked for, makes the silhouette one region.
  const double spread = cam.camera.intrinsics().fx / std::max(1e-9, rig.tof.intrinsics().fx);
  const int k = 2 * static_cast<int>(std::ceil(std::max(1.0, spread) / 2.0)) + 1 + 2 * std::max(0, gap);
  const cv::Rect box = cv::boundingRect(px);
  const cv::Rect padded(box.x - k, box.y - k, box.width + 2 * k, box.height + 2 * k);
  cv::Mat mask = cv::Mat::zeros(padded.size(), CV_8UC1);
  for (const cv::Point& p : px) mask.at<std::uint8_t>(p - padded.tl()) = 255;
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
  auto contours = outlineOf(mask, padded.tl());
  // Clipped to the image: a contour point outside it would be drawn beyond the picture.
  const cv::Rect image(0, 0, cam.camera.width(), cam.camera.height());
  for (auto& c : contours)
    for (cv::Point& p : c) p = cv::Point(std::clamp(p.x, image.x, image.width - 1), std::clamp(p.y, image.y, image.height - 1));
  return contours;
}

namespace {

std::array<std::pair<Eigen::Vector3f, Eigen::Vector3f>, 12> edgesOf(const Eigen::Vector3f& centre, const Eigen::Matrix3f& axes,
                                                                    const Eigen::Vector3f& half) {
  std::array<Eigen::Vector3f, 8> corner;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3f sign((i & 1) ? 1.f : -1.f, (i & 2) ? 1.f : -1.f, (i & 4) ? 1.f : -1.f);
    corner[static_cast<size_t>(i)] = centre + axes * sign.cwiseProduct(half);
  }
  std::array<std::pair<Eigen::Vector3f, Eigen::Vector3f>, 12> edges;
  size_t e = 0;
  for (int i = 0; i < 8; ++i)
    for (int bit : {1, 2, 4})
      if (!(i & bit)) edges[e++] = {corner[static_cast<size_t>(i)], corner[static_cast<size_t>(i | bit)]};
  return edges;
}

}  // namespace

std::array<std::pair<Eigen::Vector3f, Eigen::Vector3f>, 12> boxEdges(const SegmentedObject& object) {
  return edgesOf(object.boxCentre, object.axes, object.halfExtent);
}

std::array<std::pair<Eigen::Vector3f, Eigen::Vector3f>, 12> boxEdgesOnTable(const SegmentedObject& object, const Plane& table) {
  const int n = object.cloud.rows;
  if (!table.found() || n < 3) return boxEdges(object);
  const Eigen::Vector3f up = table.normal.normalized();
  // Two directions in the table plane, then the principal axes of the points projected onto it.
  Eigen::Vector3f u = up.unitOrthogonal(), v = up.cross(u);
  const auto* pts = object.cloud.ptr<cv::Vec3f>(0);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3f p(pts[i][0], pts[i][1], pts[i][2]);
    mean += Eigen::Vector2d(u.dot(p), v.dot(p));
  }
  mean /= n;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3f p(pts[i][0], pts[i][1], pts[i][2]);
    const Eigen::Vector2d q = Eigen::Vector2d(u.dot(p), v.dot(p)) - mean;
    cov += q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Eigen::Vector2d major = eig.eigenvectors().col(1);
  const Eigen::Vector3f a = (static_cast<float>(major.x()) * u + static_cast<float>(major.y()) * v).normalized();
  Eigen::Matrix3f axes;
  axes.col(0) = a;
  axes.col(1) = up.cross(a);
  axes.col(2) = up;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3f q = axes.transpose() * Eigen::Vector3f(pts[i][0], pts[i][1], pts[i][2]);
    lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  }
  // From the table (height 0 along `up`: the plane's points p have up . p = -d) to the top.
  lo.z() = std::min(lo.z(), -table.d / table.normal.norm());
  return edgesOf(axes * (0.5f * (lo + hi)), axes, 0.5f * (hi - lo));
}

}  // namespace tof::objects
