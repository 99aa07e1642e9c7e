#include "core/objects/object_builder.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdio>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "core/objects/components.h"
#include "core/registration/registration.h"

namespace tof::objects {
namespace {

struct Stats {
  int count = 0, first = -1;
  int x0 = std::numeric_limits<int>::max(), y0 = std::numeric_limits<int>::max(), x1 = -1, y1 = -1;
};

void shapeOf(SegmentedObject& o) {
  const int n = o.cloud.rows;
  const auto* pts = o.cloud.ptr<cv::Vec3f>(0);
  // One pass for the mean and second moments (about the first point, against cancellation).
  const Eigen::Vector3d ref = n > 0 ? Eigen::Vector3d(pts[0][0], pts[0][1], pts[0][2]) : Eigen::Vector3d::Zero();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d e = Eigen::Vector3d(pts[i][0], pts[i][1], pts[i][2]) - ref;
    sum += e;
    second.noalias() += e * e.transpose();
  }
  const double count = std::max(1, n);
  const Eigen::Vector3d meanOffset = sum / count;
  const Eigen::Vector3d mean = ref + meanOffset;
  const Eigen::Matrix3d cov = second / count - meanOffset * meanOffset.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Matrix3d axes;  // largest variance first, right-handed
  axes.col(0) = eig.eigenvectors().col(2);
  axes.col(1) = eig.eigenvectors().col(1);
  axes.col(2) = axes.col(0).cross(axes.col(1));
  if (!axes.allFinite()) axes = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3f axesT = axes.transpose().cast<float>();
  const Eigen::Vector3f meanF = mean.cast<float>();
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3f q = axesT * (Eigen::Vector3f(pts[i][0], pts[i][1], pts[i][2]) - meanF);
    lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  }
  o.centroid = meanF;
  o.axes = axes.cast<float>();
  o.halfExtent = n > 0 ? Eigen::Vector3f(0.5f * (hi - lo)) : Eigen::Vector3f::Zero();
  o.boxCentre = n > 0 ? Eigen::Vector3f(meanF + o.axes * (0.5f * (hi + lo))) : meanF;
}

/// The object's projected points in the colour image: their box dilated by the margin, the
/// image under it, and the points' footprints closed into a mask. False when none lands in the image.
bool colourCropOf(SegmentedObject& o, const cv::Mat& image, const ColourCamera& cam, const CameraModel& tof, int margin) {
  const registration::ColourProjection proj = registration::projectIntoColour(o.cloud, cam);
  int x0 = std::numeric_limits<int>::max(), y0 = x0, x1 = -1, y1 = -1;
  std::vector<cv::Point> px;
  px.reserve(static_cast<size_t>(o.cloud.rows));
  for (int i = 0; i < o.cloud.rows; ++i) {
    if (!proj.inImage.at<std::uint8_t>(i)) continue;
    const cv::Vec2f uv = proj.uv.at<cv::Vec2f>(i);
    const cv::Point p(static_cast<int>(std::lround(uv[0])), static_cast<int>(std::lround(uv[1])));
    px.push_back(p);
    x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  }
  if (px.empty()) return false;
  const cv::Rect box = cv::Rect(x0 - margin, y0 - margin, x1 - x0 + 1 + 2 * margin, y1 - y0 + 1 + 2 * margin) &
                       cv::Rect(0, 0, image.cols, image.rows);
  if (box.empty()) return false;
  o.colourBox = box;
  o.colourCrop = image(box).clone();
  o.colourMask = cv::Mat::zeros(box.size(), CV_8UC1);
  for (const cv::Point& p : px)
    if (box.contains(p)) o.colourMask.at<std::uint8_t>(p - box.tl()) = 255;
  // Neighbouring ToF pixels land about (colour focal length / ToF focal length) colour pixels
  // apart: a closing of that size joins them into the object's silhouette.
  const double spread = cam.camera.intrinsics().fx / std::max(1e-9, tof.intrinsics().fx);
  const int k = 2 * static_cast<int>(std::ceil(std::max(1.0, spread) / 2.0)) + 1;
  cv::morphologyEx(o.colourMask, o.colourMask, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
  return true;
}

}  // namespace

namespace {

/// Area (m^2) of the convex polygon `p` (a convex hull).
double hullArea(const std::vector<cv::Point2f>& p) { return p.size() < 3 ? 0.0 : cv::contourArea(p) * 1e-6; }

/// A part's footprint seen from the camera: lateral position x and distance y along the mean
/// viewing direction (millimetres, on the table plane), fitted by y = a x^2 + b x + c.
struct ArcFit {
  bool concave = false;    ///< bulging away from the camera with a radius under kMaxHollowRadius
  double radius = 0;       ///< of curvature at its far-most point, millimetres, when concave
  cv::Point2d centroid;    ///< of the footprint (plane millimetres)
  cv::Point2d dir;         ///< the mean viewing direction to it on the plane
};

/// A hollow object's inside seen over its rim is the far wall from within: its footprint curves
/// away from the camera (a concave arc), which no outside of a solid object does.
constexpr double kMaxHollowRadius = 250;  // mm: a flatter far wall is taken for a flat face
constexpr double kMinArcSpan = 20;        // mm across: narrower parts give no curvature

ArcFit fitArc(const std::vector<cv::Point2f>& q) {
  ArcFit out;
  if (q.size() < 10) return out;
  cv::Point2d m(0, 0);
  for (const auto& p : q) m += cv::Point2d(p.x, p.y);
  const double len = std::hypot(m.x, m.y);
  if (len <= 0) return out;
  const cv::Point2d dir = m * (1.0 / len), side(-dir.y, dir.x);  // the camera's footprint is the plane origin
  out.centroid = m * (1.0 / static_cast<double>(q.size()));
  out.dir = dir;
  // Least squares for y = a x^2 + b x + c (x centred for conditioning).
  double xMean = 0, xMin = 1e30, xMax = -1e30;
  std::vector<cv::Point2d> xy(q.size());
  for (size_t i = 0; i < q.size(); ++i) {
    const cv::Point2d p(q[i].x, q[i].y);
    xy[i] = {p.dot(side), p.dot(dir)};
    xMean += xy[i].x, xMin = std::min(xMin, xy[i].x), xMax = std::max(xMax, xy[i].x);
  }
  if (xMax - xMin < kMinArcSpan) return out;
  xMean /= static_cast<double>(q.size());
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d aty = Eigen::Vector3d::Zero();
  for (const auto& p : xy) {
    const double x = p.x - xMean;
    const Eigen::Vector3d row(x * x, x, 1);
    ata.noalias() += row * row.transpose();
    aty += row * p.y;
  }
  const Eigen::Vector3d abc = ata.ldlt().solve(aty);
  const double a = abc[0];
  if (!std::isfinite(a) || a > -1.0 / (2 * kMaxHollowRadius)) return out;
  out.concave = true;
  out.radius = 1.0 / (2 * -a);
  return out;
}

/// Rule (a)'s parts grouped into objects by where they stand on the table, and the count of
/// groups. Two parts are one object when their footprints (the convex hulls of their points
/// projected onto the table plane) overlap by at least kFootprintOverlap of the smaller one (two
/// objects cannot stand in the same place: a bowl's inside over its outside, a can's top over its
/// side), or when one is a concave arc (fitArc: a mug's or a bin's far wall seen from within) and
/// the other stands in front of it, within kRingSpan radii of curvature (the near wall of the
/// same ring: on synthetic cups, bins and bowls their footprints' centroids are 1.7 to 2.7
/// radii apart).
constexpr double kRingSpan = 3.0;
constexpr double kFootprintOverlap = 0.2;
int footprintGroups(const cv::Mat& points, const cv::Mat& parts, const std::vector<int>& substantial, const Plane& table) {
  // A basis of the table plane.
  const Eigen::Vector3f n = table.normal.normalized();
  const Eigen::Vector3f u = (std::abs(n.x()) < 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY()).cross(n).normalized();
  const Eigen::Vector3f v = n.cross(u);
  std::vector<std::vector<cv::Point2f>> footprint(substantial.size());
  for (int y = 0; y < parts.rows; ++y)
    for (int x = 0; x < parts.cols; ++x) {
      const int label = parts.at<int>(y, x);
      const auto k = std::find(substantial.begin(), substantial.end(), label);
      if (label <= 0 || k == substantial.end()) continue;
      const cv::Vec3f p = points.at<cv::Vec3f>(y, x);
      const Eigen::Vector3f e(p[0], p[1], p[2]);
      footprint[static_cast<size_t>(k - substantial.begin())].emplace_back(1000.0f * u.dot(e), 1000.0f * v.dot(e));  // millimetres
    }
  const size_t m = footprint.size();
  std::vector<std::vector<cv::Point2f>> hulls(m);
  std::vector<ArcFit> arcs(m);
  for (size_t i = 0; i < m; ++i) {
    cv::convexHull(footprint[i], hulls[i]);
    arcs[i] = fitArc(footprint[i]);
  }
  auto ringOf = [&](size_t arc, size_t other) {
    const ArcFit& a = arcs[arc];
    if (!a.concave || arcs[other].centroid == cv::Point2d()) return false;
    const cv::Point2d d = arcs[other].centroid - a.centroid;
    return d.dot(a.dir) < 0 && std::hypot(d.x, d.y) <= kRingSpan * a.radius;
  };
  std::vector<int> group(m);
  for (size_t i = 0; i < m; ++i) group[i] = static_cast<int>(i);
  for (size_t i = 0; i < m; ++i)
    for (size_t j = i + 1; j < m; ++j) {
      bool one = ringOf(i, j) || ringOf(j, i);
      const double smaller = std::min(hullArea(hulls[i]), hullArea(hulls[j]));
      if (!one && smaller > 0 && hulls[i].size() >= 3 && hulls[j].size() >= 3) {
        std::vector<cv::Point2f> common;
        one = cv::intersectConvexConvex(hulls[i], hulls[j], common, true) * 1e-6 >= kFootprintOverlap * smaller;
      }
      if (!one) continue;
      const int from = group[j], to = group[i];
      for (int& g : group)
        if (g == from) g = to;
    }
  std::sort(group.begin(), group.end());
  return static_cast<int>(std::unique(group.begin(), group.end()) - group.begin());
}

}  // namespace

bool looksMerged(const cv::Mat& points, const SegmentedObject& o, const SegmentationSettings& st, const Plane* table) {
  if (o.pixelCount < 2 * st.minPoints) return false;
  // (a) Its points fall apart in 3D into two or more substantial parts (organized components
  // are split that way already) that stand in different places on the table.
  cv::Mat parts;
  const int n = st.components == ComponentMethod::OrganizedComponents ? 1
                                                                       : organizedComponents(points(o.box), o.mask, st.neighbourDistance, parts);
  if (n >= 2) {
    std::vector<int> sizes(static_cast<size_t>(n) + 1, 0);
    for (int y = 0; y < parts.rows; ++y)
      for (int x = 0; x < parts.cols; ++x) ++sizes[static_cast<size_t>(parts.at<int>(y, x))];
    const int big = std::max(st.minPoints, o.pixelCount / 10);
    std::vector<int> substantial;
    for (int i = 1; i <= n; ++i)
      if (sizes[static_cast<size_t>(i)] >= big) substantial.push_back(i);
    if (substantial.size() >= 2 && (!table || !table->found() || footprintGroups(points(o.box), parts, substantial, *table) >= 2)) return true;
  }
  // (b) The mask, its holes filled (depth missing inside it, or a bowl's inside below the height
  // band, is no gap between two objects), fills too little of its convex hull (two blobs side by
  // side, an L of two boxes).
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(o.mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  std::vector<cv::Point> all, hull;
  for (const auto& c : contours) all.insert(all.end(), c.begin(), c.end());
  if (all.size() < 3) return false;
  cv::convexHull(all, hull);
  cv::Mat filled = cv::Mat::zeros(o.mask.size(), CV_8UC1);
  cv::drawContours(filled, contours, -1, cv::Scalar(255), cv::FILLED);
  // Pixel-centre polygons miss half a pixel all round: add half the perimeter and one pixel.
  const double hullPixels = cv::contourArea(hull) + 0.5 * cv::arcLength(hull, true) + 1;
  return cv::countNonZero(filled) < st.mergedSolidity * hullPixels;
}

void buildObjects(const cv::Mat& points, const cv::Mat& labels, const io::Frame& frame, const Rig& rig,
                  const SegmentationSettings& st, FrameObjects& out) {
  const int W = labels.cols, H = labels.rows;
  double maxLabel = 0;
  cv::minMaxLoc(labels, nullptr, &maxLabel);
  std::vector<Stats> stats(static_cast<size_t>(maxLabel) + 1);
  for (int y = 0; y < H; ++y) {
    const int* l = labels.ptr<int>(y);
    for (int x = 0; x < W; ++x) {
      if (l[x] <= 0) continue;
      Stats& s = stats[static_cast<size_t>(l[x])];
      if (s.count++ == 0) s.first = y * W + x;
      s.x0 = std::min(s.x0, x), s.y0 = std::min(s.y0, y), s.x1 = std::max(s.x1, x), s.y1 = std::max(s.y1, y);
    }
  }
  std::vector<int> kept;
  int dropped = 0, largestDropped = 0;
  for (size_t i = 1; i < stats.size(); ++i) {
    if (stats[i].count == 0) continue;
    if (stats[i].count >= st.minPoints)
      kept.push_back(static_cast<int>(i));
    else
      ++dropped, largestDropped = std::max(largestDropped, stats[i].count);
  }
  std::sort(kept.begin(), kept.end(), [&](int a, int b) { return stats[static_cast<size_t>(a)].first < stats[static_cast<size_t>(b)].first; });
  if (kept.size() > 65535) kept.resize(65535);
  std::vector<std::uint16_t> newId(stats.size(), 0);
  for (size_t k = 0; k < kept.size(); ++k) newId[static_cast<size_t>(kept[k])] = static_cast<std::uint16_t>(k + 1);
  out.labels = cv::Mat::zeros(H, W, CV_16UC1);
  for (int y = 0; y < H; ++y) {
    const int* l = labels.ptr<int>(y);
    auto* o = out.labels.ptr<std::uint16_t>(y);
    for (int x = 0; x < W; ++x)
      if (l[x] > 0) o[x] = newId[static_cast<size_t>(l[x])];
  }

  const bool haveColour = st.colourCrops && st.colourCamera < static_cast<int>(rig.colour.size()) &&
                          st.colourCamera < static_cast<int>(frame.colour.size()) &&
                          !frame.colour[static_cast<size_t>(st.colourCamera)].empty();
  int outside = 0, tooSmall = 0, tooLarge = 0;
  std::vector<std::uint16_t> finalId(kept.size() + 1, 0);  // label k + 1 -> id after the size test
  for (size_t k = 0; k < kept.size(); ++k) {
    const Stats& s = stats[static_cast<size_t>(kept[k])];
    SegmentedObject o;
    o.id = static_cast<int>(k + 1);
    o.box = cv::Rect(s.x0, s.y0, s.x1 - s.x0 + 1, s.y1 - s.y0 + 1);
    o.mask = (out.labels(o.box) == o.id);
    o.pixelCount = s.count;
    o.cloud.create(s.count, 1, CV_32FC3);
    int i = 0;
    for (int y = o.box.y; y < o.box.y + o.box.height; ++y) {
      const auto* m = o.mask.ptr<std::uint8_t>(y - o.box.y);
      const auto* p = points.ptr<cv::Vec3f>(y);
      for (int x = o.box.x; x < o.box.x + o.box.width; ++x)
        if (m[x - o.box.x]) o.cloud.at<cv::Vec3f>(i++) = p[x];
    }
    shapeOf(o);
    const float across = 2 * o.halfExtent.maxCoeff();
    if (across < st.minObjectSize || (st.maxObjectSize > 0 && across > st.maxObjectSize)) {
      ++(across < st.minObjectSize ? tooSmall : tooLarge);
      continue;
    }
    o.id = static_cast<int>(out.objects.size() + 1);
    finalId[k + 1] = static_cast<std::uint16_t>(o.id);
    o.touchesBorder = o.box.x == 0 || o.box.y == 0 || o.box.x + o.box.width == W || o.box.y + o.box.height == H;
    o.merged = looksMerged(points, o, st, out.plane.found() ? &out.plane : nullptr);
    if (haveColour) {
      o.colourCamera = st.colourCamera;
      const auto cam = static_cast<size_t>(st.colourCamera);
      if (!colourCropOf(o, frame.colour[cam], rig.colour[cam], rig.tof, st.colourMargin)) ++outside;
    }
    out.objects.push_back(std::move(o));
  }
  if (tooSmall + tooLarge > 0)  // renumber the label image to the objects kept
    for (int y = 0; y < H; ++y) {
      auto* o = out.labels.ptr<std::uint16_t>(y);
      for (int x = 0; x < W; ++x) o[x] = finalId[o[x]];
    }
  auto add = [&](const std::string& s) { out.note += (out.note.empty() ? "" : "; ") + s; };
  char buf[160];
  if (tooLarge > 0) {
    std::snprintf(buf, sizeof buf, "%d component(s) larger than %.2f m across dropped", tooLarge, st.maxObjectSize);
    add(buf);
  }
  if (tooSmall > 0) {
    std::snprintf(buf, sizeof buf, "%d component(s) smaller than %.2f m across dropped", tooSmall, st.minObjectSize);
    add(buf);
  }
  if (out.objects.empty() && dropped > 0)
    add("no object of at least " + std::to_string(st.minPoints) + " points (" + std::to_string(dropped) +
        " smaller component(s) dropped, the largest " + std::to_string(largestDropped) + " points)");
  if (outside > 0) add(std::to_string(outside) + " object(s) project outside colour camera " + std::to_string(st.colourCamera) + ": no colour crop");
  if (st.colourCrops && !haveColour && !out.objects.empty()) add("no colour image from colour camera " + std::to_string(st.colourCamera) + ": no colour crops");
}

}  // namespace tof::objects
