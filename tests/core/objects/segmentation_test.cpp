// Object segmentation (core/objects/segmentation.h) on the synthetic rig's table-top scenes
// (core/synth, object-mix frames, 176x144 SR4000-like ToF camera) against the scenes' own instance
// masks (core/synth/instance_truth.h) and the known table plane (world z = 0), and each bad input.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <memory>
#include <opencv2/core.hpp>
#include <random>

#include "core/error/errors.h"
#include "core/geometry/point_cloud.h"
#include "core/objects/detection_match.h"
#include "core/objects/object_builder.h"
#include "core/objects/pcl_segmentation.h"
#include "core/objects/plane_fit.h"
#include "core/objects/segmentation.h"
#include "core/synth/generator.h"
#include "core/synth/instance_truth.h"
#include "core/synth/objects.h"
#include "core/synth/synthetic_rig.h"

namespace tof::objects {
namespace {

constexpr double kDeg = M_PI / 180.0;

/// Object-mix frames of seed 11, rendered on first use (each test runs in a process of its own).
class Scenes {
 public:
  static constexpr int kFrames = 12;
  Rig rig = synth::syntheticRig();
  synth::SynthSettings settings;
  Scenes() {
    settings.kind = synth::SceneKind::ObjectMix;
    settings.seed = 11;
    settings.frames = kFrames;
    frames_.resize(kFrames), truth_.resize(kFrames);
    for (int i = 0; i < kFrames; ++i) scenes_.push_back(synth::makeScene(settings, i));
  }
  const synth::Scene& scene(size_t i) const { return scenes_[i]; }
  const io::Frame& frame(size_t i) const {
    if (frames_[i].depth.empty()) {
      if (!renderer_) renderer_ = std::make_unique<synth::Renderer>(rig);
      frames_[i] = synth::renderFrame(*renderer_, settings, static_cast<int>(i));
    }
    return frames_[i];
  }
  const cv::Mat& truth(size_t i) const {
    if (truth_[i].empty()) truth_[i] = synth::renderInstances(scenes_[i], rig.tof);
    return truth_[i];
  }

 private:
  std::vector<synth::Scene> scenes_;
  mutable std::unique_ptr<synth::Renderer> renderer_;
  mutable std::vector<io::Frame> frames_;
  mutable std::vector<cv::Mat> truth_;
};

const Scenes& objectMix() {
  static const Scenes s;
  return s;
}

/// The table (world z = 0, up +z) in the ToF camera's frame.
Plane trueTable(const synth::Scene& scene) {
  const Eigen::Isometry3d tofFromWorld = scene.worldFromTof.inverse();
  Plane p;
  p.normal = (tofFromWorld.linear() * Eigen::Vector3d::UnitZ()).cast<float>();
  p.d = static_cast<float>(-p.normal.cast<double>().dot(tofFromWorld.translation()));
  return p;
}

double angleDeg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::acos(std::clamp(static_cast<double>(a.normalized().dot(b.normalized())), -1.0, 1.0)) / kDeg;
}

/// A frame of the scene rendered with the synthetic rig's physics.
io::Frame render(const Rig& rig, const synth::Scene& scene, std::uint64_t seed = 5) {
  const synth::Renderer renderer(rig);
  const synth::ToFImages t = renderer.renderToF(scene, seed);
  io::Frame f;
  f.depth = t.depth;
  f.amplitude = t.amplitude;
  for (size_t c = 0; c < rig.colour.size(); ++c) f.colour.push_back(renderer.renderColour(scene, c, seed));
  return f;
}

MatchCount evaluate(const SegmentationSettings& s) {
  const Scenes& sc = objectMix();
  MatchCount m;
  for (size_t i = 0; i < Scenes::kFrames; ++i) {
    const FrameObjects fo = segmentObjects(sc.frame(i), sc.rig, s);
    // True instances of fewer than 20 visible pixels (an object hidden behind another) are not counted.
    m += matchMasks(fo.labels, sc.truth(i), 0.5, 20);
  }
  return m;
}

// Seed 001's pipeline on 12 object-mix frames (2-3 objects each): every object is found as one
// region (mask IoU >= 0.5 with the scene's instance mask) and nothing else is.
TEST(ObjectsSegmentation, PlaneGridFindsTheSyntheticObjects) {
  for (PlaneMethod plane : {PlaneMethod::Ransac, PlaneMethod::Rhough}) {
    SegmentationSettings s;
    s.plane = plane;
    const MatchCount m = evaluate(s);
    SCOPED_TRACE(planeMethodName(plane));
    std::printf("plane-grid, %s: %d true objects, %d detections, %d matched: precision %.3f, recall %.3f\n", planeMethodName(plane).c_str(),
                m.truths, m.detections, m.matched, m.precision(), m.recall());
    EXPECT_GE(m.truths, 24);
    // Measured 1.00 / 1.00 (RANSAC) on these frames; one miss or one stray region in 12 frames is allowed.
    EXPECT_GE(m.recall(), 0.9);
    EXPECT_GE(m.precision(), 0.9);
  }
}

TEST(ObjectsSegmentation, OrganizedComponentsFindTheSyntheticObjects) {
  SegmentationSettings s;
  s.components = ComponentMethod::OrganizedComponents;
  const MatchCount m = evaluate(s);
  std::printf("organized: %d true objects, %d detections, %d matched: precision %.3f, recall %.3f\n", m.truths, m.detections, m.matched,
              m.precision(), m.recall());
  // Depth-grid components split an object where its own surface steps by more than 2 cm
  // between neighbouring pixels (an open bin's rim and inside), so they are allowed more strays.
  EXPECT_GE(m.recall(), 0.8);
  EXPECT_GE(m.precision(), 0.7);
}

// The table comes out within a degree and a few millimetres of the scene's (world z = 0), by
// RANSAC and by 3DRHT, and the two agree; the ToF depth noise is 4 mm at 1.3 m.
TEST(ObjectsSegmentation, PlaneRecoveredByRansacAndRht) {
  const Scenes& sc = objectMix();
  for (size_t i = 0; i < Scenes::kFrames; ++i) {
    const Plane truth = trueTable(sc.scene(i));
    Plane fitted[2];
    int k = 0;
    for (PlaneMethod m : {PlaneMethod::Ransac, PlaneMethod::Rhough}) {
      SegmentationSettings s;
      s.plane = m;
      const FrameObjects fo = segmentObjects(sc.frame(i), sc.rig, s);
      SCOPED_TRACE("frame " + std::to_string(i) + " " + planeMethodName(m));
      ASSERT_TRUE(fo.plane.found()) << fo.note;
      EXPECT_LT(angleDeg(fo.plane.normal, truth.normal), 1.0);
      EXPECT_NEAR(fo.plane.d, truth.d, 0.005);
      EXPECT_LT(fo.plane.rmsResidual, 0.006);
      fitted[k++] = fo.plane;
    }
    EXPECT_LT(angleDeg(fitted[0].normal, fitted[1].normal), 1.0);
    EXPECT_NEAR(fitted[0].d, fitted[1].d, 0.005);
  }
}

// PCL's SACSegmentation and its organized multi-plane segmentation find the same table.
TEST(ObjectsSegmentation, PclPeersFindTheSameTable) {
  const Scenes& sc = objectMix();
  const cv::Mat points = geometry::backProject(sc.frame(0).depth, sc.rig.tof);
  const Plane truth = trueTable(sc.scene(0));
  std::string why;
  const Plane sac = pclRansacPlane(points, SegmentationSettings{}, why);
  ASSERT_TRUE(sac.found()) << why;
  EXPECT_LT(angleDeg(sac.normal, truth.normal), 1.5);
  EXPECT_NEAR(sac.d, truth.d, 0.01);
  PclOrganizedSettings ps;  // the demo's sizes scaled to 176x144 (a twelfth of 640x480's pixels)
  ps.minPlaneInliers = 800, ps.minClusterPoints = 80;
  const PclOrganizedResult r = pclOrganizedSegmentation(points, ps);
  ASSERT_TRUE(r.plane.found());
  EXPECT_GE(r.planes, 1);
  EXPECT_EQ(r.labels.size(), points.size());
}

// Same seed, same objects.
TEST(ObjectsSegmentation, SameSeedSameResult) {
  const Scenes& sc = objectMix();
  for (PlaneMethod m : {PlaneMethod::Ransac, PlaneMethod::Rhough}) {
    SegmentationSettings s;
    s.plane = m;
    const FrameObjects a = segmentObjects(sc.frame(1), sc.rig, s), b = segmentObjects(sc.frame(1), sc.rig, s);
    EXPECT_EQ(cv::countNonZero(a.labels != b.labels), 0);
    EXPECT_EQ(a.plane.d, b.plane.d);
  }
}

// Each object: mask, cloud, centroid, principal axes and half extents consistent with each other,
// its colour crop in the 640x480 colour image holding its projected centroid.
TEST(ObjectsSegmentation, ObjectGeometryAndColourCrop) {
  const Scenes& sc = objectMix();
  const FrameObjects fo = segmentObjects(sc.frame(0), sc.rig, SegmentationSettings{});
  ASSERT_FALSE(fo.objects.empty()) << fo.note;
  for (const SegmentedObject& o : fo.objects) {
    SCOPED_TRACE("object " + std::to_string(o.id));
    EXPECT_EQ(cv::countNonZero(o.mask), o.pixelCount);
    EXPECT_EQ(o.cloud.rows, o.pixelCount);
    EXPECT_EQ(cv::countNonZero(fo.labels == o.id), o.pixelCount);
    EXPECT_TRUE(o.centroid.allFinite() && o.axes.allFinite() && o.halfExtent.allFinite());
    EXPECT_NEAR((o.axes.transpose() * o.axes - Eigen::Matrix3f::Identity()).norm(), 0.0f, 1e-4f);
    EXPECT_GE(o.halfExtent[0] + 1e-6f, o.halfExtent[2]);  // the largest variance first
    // Table-top objects of the synthetic set are 3 to 30 cm across and stand above the table.
    EXPECT_GT(o.halfExtent[0], 0.015f);
    EXPECT_LT(o.halfExtent[0], 0.25f);
    EXPECT_GT(fo.plane.height(o.centroid), 0.005f);
    ASSERT_FALSE(o.colourBox.empty());
    EXPECT_EQ(o.colourCrop.size(), o.colourBox.size());
    EXPECT_EQ(o.colourMask.size(), o.colourBox.size());
    Eigen::Vector2d c;
    ASSERT_TRUE(sc.rig.colour[0].camera.project(sc.rig.colour[0].colourFromTof * o.centroid.cast<double>(), c));
    EXPECT_TRUE(o.colourBox.contains(cv::Point(static_cast<int>(c.x()), static_cast<int>(c.y()))));
    // The colour camera sees the object 3-4x finer than the ToF camera: its mask has many more pixels.
    EXPECT_GT(cv::countNonZero(o.colourMask), 4 * o.pixelCount);
    EXPECT_FALSE(o.merged);
  }
}

// --- bad input ---------------------------------------------------------------------------

synth::Scene withoutObjects(synth::Scene scene) {
  std::vector<synth::Object> room;
  for (const auto& o : scene.objects)
    if (o.classId == synth::kBackgroundClass) room.push_back(o);
  scene.objects = room;
  return scene;
}

TEST(ObjectsSegmentation, EmptyTableGivesNoObjectAndSaysSo) {
  const Scenes& sc = objectMix();
  const io::Frame f = render(sc.rig, withoutObjects(sc.scene(0)));
  for (ComponentMethod c : {ComponentMethod::PlaneGrid, ComponentMethod::OrganizedComponents}) {
    SegmentationSettings s;
    s.components = c;
    const FrameObjects fo = segmentObjects(f, sc.rig, s);
    EXPECT_TRUE(fo.plane.found());
    EXPECT_TRUE(fo.objects.empty()) << fo.objects.size() << " objects on an empty table";
    EXPECT_FALSE(fo.note.empty());
    EXPECT_EQ(cv::countNonZero(fo.labels), 0);
  }
}

TEST(ObjectsSegmentation, NoPlaneFoundIsANoteNotACrash) {
  const Rig rig = synth::syntheticRig();
  io::Frame f;
  f.depth = cv::Mat(rig.tof.height(), rig.tof.width(), CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  for (PlaneMethod m : {PlaneMethod::Ransac, PlaneMethod::Rhough}) {
    SegmentationSettings s;
    s.plane = m;
    const FrameObjects fo = segmentObjects(f, rig, s);
    EXPECT_FALSE(fo.plane.found());
    EXPECT_TRUE(fo.objects.empty());
    EXPECT_NE(fo.note.find("no plane found"), std::string::npos) << fo.note;
  }
  // Random depths (no surface at all): no plane holds 10% of the points.
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> z(0.5f, 4.0f);
  for (int y = 0; y < f.depth.rows; ++y)
    for (int x = 0; x < f.depth.cols; ++x) f.depth.at<float>(y, x) = z(rng);
  for (PlaneMethod m : {PlaneMethod::Ransac, PlaneMethod::Rhough}) {
    SegmentationSettings s;
    s.plane = m;
    const FrameObjects fo = segmentObjects(f, rig, s);
    EXPECT_FALSE(fo.plane.found()) << planeMethodName(m);
    EXPECT_NE(fo.note.find("no plane found"), std::string::npos) << fo.note;
  }
  // Closest point on an empty frame.
  SegmentationSettings s;
  s.components = ComponentMethod::ClosestPoint;
  f.depth.setTo(std::numeric_limits<float>::quiet_NaN());
  const FrameObjects fo = segmentObjects(f, rig, s);
  EXPECT_TRUE(fo.objects.empty());
  EXPECT_FALSE(fo.note.empty());
}

// Ten pixels lifted 4 cm off an empty table: dropped under the default minimum (50 points) with a
// note saying so; kept as a ten-point object with finite geometry when the minimum allows it.
TEST(ObjectsSegmentation, TenPointObject) {
  const Scenes& sc = objectMix();
  io::Frame f = render(sc.rig, withoutObjects(sc.scene(0)));
  f.colour.clear();
  const Plane table = trueTable(sc.scene(0));
  const cv::Mat rays = geometry::rayMap(sc.rig.tof);
  for (int y = 70; y < 72; ++y)
    for (int x = 80; x < 85; ++x) {
      // z of the point 4 cm above the table along this pixel's ray: n.(z r) + d = 0.04.
      const cv::Vec3f r = rays.at<cv::Vec3f>(y, x);
      const float nr = table.normal.dot(Eigen::Vector3f(r[0], r[1], r[2]));
      f.depth.at<float>(y, x) = (0.04f - table.d) / nr;
    }
  const FrameObjects dropped = segmentObjects(f, sc.rig, SegmentationSettings{});
  EXPECT_TRUE(dropped.objects.empty());
  EXPECT_NE(dropped.note.find("smaller component"), std::string::npos) << dropped.note;
  SegmentationSettings s;
  s.minPoints = 5;
  const FrameObjects kept = segmentObjects(f, sc.rig, s);
  ASSERT_EQ(kept.objects.size(), 1u) << kept.note;
  const SegmentedObject& o = kept.objects[0];
  EXPECT_EQ(o.pixelCount, 10);
  EXPECT_EQ(o.box, cv::Rect(80, 70, 5, 2));
  EXPECT_TRUE(o.centroid.allFinite() && o.axes.allFinite() && o.halfExtent.allFinite());
  EXPECT_NEAR(kept.plane.height(o.centroid), 0.04f, 0.01f);
  EXPECT_TRUE(o.colourBox.empty());  // the frame has no colour images
  EXPECT_NE(kept.note.find("no colour image"), std::string::npos) << kept.note;
}

// A colour camera looking elsewhere (moved 10 m sideways): no crop, and the note says so.
TEST(ObjectsSegmentation, ColourCropOutsideTheImage) {
  const Scenes& sc = objectMix();
  Rig rig = sc.rig;
  rig.colour[0].colourFromTof.translation() += Eigen::Vector3d(10, 0, 0);
  const FrameObjects fo = segmentObjects(sc.frame(0), rig, SegmentationSettings{});
  ASSERT_FALSE(fo.objects.empty()) << fo.note;
  for (const auto& o : fo.objects) {
    EXPECT_TRUE(o.colourBox.empty());
    EXPECT_TRUE(o.colourCrop.empty());
  }
  EXPECT_NE(fo.note.find("project outside colour camera 0"), std::string::npos) << fo.note;
}

// Two objects closer than a plane-grid cell (1 cm) become one component there; its points fall
// apart in 3D (the table shows between them on the depth grid), so it is flagged merged. A
// finger's width apart, each is its own, unflagged object. (Objects pressed flat against each
// other stay connected in 3D too: the rule flags those only when their union fills less than
// 70% of its convex hull; docs/experiments/objects.md.)
TEST(ObjectsSegmentation, NearlyTouchingObjectsAreFlaggedMerged) {
  const Scenes& sc = objectMix();
  for (double gap : {0.006, 0.12}) {
    synth::Scene scene = withoutObjects(sc.scene(0));
    // Book 0: 15 x 22 cm, 3 cm thick, its right edge at x = 0; cup 1: radius 3.4 cm, 8 cm tall, its
    // handle pointing away from the book.
    scene.objects.push_back(synth::makeObject(synth::Category::Book, 0, -0.075, 0, 0));
    scene.objects.push_back(synth::makeObject(synth::Category::Cup, 1, 0.034 + gap, 0.0, 0));
    const io::Frame f = render(sc.rig, scene);
    const FrameObjects fo = segmentObjects(f, sc.rig, SegmentationSettings{});
    SCOPED_TRACE("gap " + std::to_string(gap));
    if (gap < 0.01) {
      ASSERT_EQ(fo.objects.size(), 1u) << fo.note;
      EXPECT_TRUE(fo.objects[0].merged);
      // The organized components keep them apart.
      SegmentationSettings s;
      s.components = ComponentMethod::OrganizedComponents;
      EXPECT_EQ(segmentObjects(f, sc.rig, s).objects.size(), 2u);
    } else {
      ASSERT_EQ(fo.objects.size(), 2u) << fo.note;
      for (const auto& o : fo.objects) EXPECT_FALSE(o.merged);
    }
  }
}

// Hollow objects (the cup's, the bin's and the bowl's tubes, open at the top) alone on the table:
// their outside in front and their inside seen over the rim fall apart in 3D at the rim's
// occluding edge, but they stand in one place on the table (their footprints overlap, or the
// inside is a far wall curving away from the camera around the near one), so none is flagged
// merged; the rule without the table (any two parts apart in 3D) flags some of the same objects.
// A bowl a few millimetres from a book is still one component flagged merged.
TEST(ObjectsSegmentation, HollowObjectsAreNotFlaggedMerged) {
  const Scenes& sc = objectMix();
  for (const int width : {176, 640}) {
    Rig rig = sc.rig;
    rig.tof = synth::tofCameraOfSize(rig, width, width == 640 ? 480 : 144);
    const synth::Renderer renderer(rig);
    int objects = 0, flagged = 0, flaggedWithoutTable = 0;
    for (const synth::Category c : {synth::Category::Cup, synth::Category::Bin, synth::Category::Bowl})
      for (int instance = 0; instance < 4; ++instance) {
        synth::Scene scene = withoutObjects(sc.scene(static_cast<size_t>(instance)));
        scene.objects.push_back(synth::makeObject(c, instance, 0.02, 0.01, 0.5 * instance));
        io::Frame f;
        f.depth = renderer.renderToF(scene, 5).depth;  // no colour: the rule looks at depth only
        const FrameObjects fo = segmentObjects(f, rig, SegmentationSettings{});
        SCOPED_TRACE(synth::categoryName(c) + " " + std::to_string(instance) + " at " + std::to_string(width));
        ASSERT_EQ(fo.objects.size(), 1u) << fo.note;
        ++objects;
        flagged += fo.objects[0].merged;
        flaggedWithoutTable += looksMerged(geometry::backProject(f.depth, rig.tof), fo.objects[0], SegmentationSettings{}, nullptr);
      }
    std::printf("%dx%d: %d hollow objects, %d flagged merged (%d by the rule without the table)\n", rig.tof.width(), rig.tof.height(),
                objects, flagged, flaggedWithoutTable);
    EXPECT_EQ(flagged, 0) << width;
    EXPECT_GT(flaggedWithoutTable, 0) << "the scene has no hollow object seen in two pieces: the test shows nothing";
  }
  // A bowl 6 mm from a book: one plane-grid component, still flagged.
  synth::Scene scene = withoutObjects(sc.scene(0));
  scene.objects.push_back(synth::makeObject(synth::Category::Book, 0, -0.075, 0, 0));
  scene.objects.push_back(synth::makeObject(synth::Category::Bowl, 0, synth::footprintRadius(synth::Category::Bowl, 0) + 0.006, 0, 0));
  const FrameObjects fo = segmentObjects(render(sc.rig, scene), sc.rig, SegmentationSettings{});
  ASSERT_EQ(fo.objects.size(), 1u) << fo.note;
  EXPECT_TRUE(fo.objects[0].merged);
}

TEST(ObjectsSegmentation, ObjectsAtTheBorderAreFlagged) {
  const Scenes& sc = objectMix();
  synth::Scene scene = withoutObjects(sc.scene(0));
  // Far to the side: the object is cut by the image's edge.
  scene.objects.push_back(synth::makeObject(synth::Category::Book, 0, 0.45, 0.0, 0.3));
  const io::Frame f = render(sc.rig, scene);
  const FrameObjects fo = segmentObjects(f, sc.rig, SegmentationSettings{});
  bool any = false;
  for (const auto& o : fo.objects) any = any || o.touchesBorder;
  for (const auto& o : fo.objects)
    if (!o.touchesBorder) {
      EXPECT_GT(o.box.x, 0);
      EXPECT_LT(o.box.x + o.box.width, f.depth.cols);
    }
  EXPECT_TRUE(any || fo.objects.empty()) << "an object cut by the border is not flagged";
}

TEST(ObjectsSegmentation, SettingsAreValidatedByName) {
  const Scenes& sc = objectMix();
  auto expectNamed = [&](SegmentationSettings s, const std::string& name) {
    try {
      segmentObjects(sc.frame(0), sc.rig, s);
      ADD_FAILURE() << name << " not refused";
    } catch (const InvalidArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  SegmentationSettings s;
  s.bandMin = 0.3, s.bandMax = 0.1;
  expectNamed(s, "bandMax");
  s = {};
  s.planeTolerance = -1;
  expectNamed(s, "planeTolerance");
  s = {};
  s.minPoints = 0;
  expectNamed(s, "minPoints");
  s = {};
  s.cellSize = 0;
  expectNamed(s, "cellSize");
  s = {};
  s.trayDistance = 0.01, s.foregroundBand = 0.03;
  expectNamed(s, "trayDistance");
  s = {};
  s.upHint = Eigen::Vector3f(NAN, 0, 0);
  expectNamed(s, "upHint");
  EXPECT_THROW(parsePlaneMethod("hough"), InvalidArgumentError);
  EXPECT_THROW(parseComponentMethod("grid"), InvalidArgumentError);
  // A depth image that is not the rig's size.
  io::Frame small;
  small.depth = cv::Mat(10, 10, CV_32FC1, cv::Scalar(1.0f));
  try {
    segmentObjects(small, sc.rig, {});
    ADD_FAILURE() << "wrong depth size not refused";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("10x10"), std::string::npos) << e.what();
  }
}

// Objects outside [minObjectSize, maxObjectSize] across (the oriented box's longest side) are
// dropped, the label image renumbered to the objects kept, and the note says how many went.
TEST(ObjectsSegmentation, ObjectsOutsideTheSizeRangeAreDroppedAndCounted) {
  const Scenes& sc = objectMix();
  SegmentationSettings s;
  s.colourCrops = false;
  const FrameObjects all = segmentObjects(sc.frame(0), sc.rig, s);
  ASSERT_GE(all.objects.size(), 2u);
  std::vector<float> across;
  for (const auto& o : all.objects) {
    across.push_back(2 * o.halfExtent.maxCoeff());
    EXPECT_LE(across.back(), s.maxObjectSize) << "the default limit (50 cm) keeps every table-top object";
  }
  const float largest = *std::max_element(across.begin(), across.end());
  const float smallest = *std::min_element(across.begin(), across.end());
  ASSERT_LT(smallest + 1e-3f, largest);
  for (bool dropLarge : {true, false}) {
    SCOPED_TRACE(dropLarge ? "maxObjectSize below the largest" : "minObjectSize above the smallest");
    SegmentationSettings t = s;
    if (dropLarge)
      t.maxObjectSize = largest - 1e-4f;
    else
      t.minObjectSize = smallest + 1e-4f;
    const FrameObjects fo = segmentObjects(sc.frame(0), sc.rig, t);
    EXPECT_EQ(fo.objects.size() + 1, all.objects.size());
    EXPECT_NE(fo.note.find(dropLarge ? "larger than" : "smaller than"), std::string::npos) << fo.note;
    EXPECT_NE(fo.note.find("1 component(s)"), std::string::npos) << fo.note;
    double minLabel = 0, maxLabel = 0;
    cv::minMaxLoc(fo.labels, &minLabel, &maxLabel);
    EXPECT_EQ(static_cast<size_t>(maxLabel), fo.objects.size());
    for (size_t k = 0; k < fo.objects.size(); ++k) {
      const auto& o = fo.objects[k];
      EXPECT_EQ(o.id, static_cast<int>(k + 1));
      EXPECT_EQ(cv::countNonZero(fo.labels == o.id), o.pixelCount) << "object " << o.id;
      const float a = 2 * o.halfExtent.maxCoeff();
      EXPECT_TRUE(dropLarge ? a < largest : a > smallest);
    }
  }
  SegmentationSettings bad = s;
  bad.minObjectSize = 0.6;
  EXPECT_THROW(segmentObjects(sc.frame(0), sc.rig, bad), InvalidArgumentError);
  bad.maxObjectSize = 0;  // no upper limit: any minimum goes
  EXPECT_NO_THROW(segmentObjects(sc.frame(0), sc.rig, bad));
}

// Seed 002's closest-point method on a top-down view (the seed's Kinect looks down at a tray):
// the nearest object is found and nothing beyond the tray distance.
TEST(ObjectsSegmentation, ClosestPointFindsTheNearestObject) {
  const Scenes& sc = objectMix();
  synth::Scene scene = withoutObjects(sc.scene(0));
  scene.objects.push_back(synth::makeObject(synth::Category::Apple, 0, 0.0, 0.0, 0));
  // The ToF camera 0.6 m above the table centre, looking straight down (x right, y down, z forward).
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  scene.worldFromTof = Eigen::Isometry3d::Identity();
  scene.worldFromTof.linear() = R;
  scene.worldFromTof.translation() = Eigen::Vector3d(0, 0, 0.6);
  const io::Frame f = render(sc.rig, scene);
  const cv::Mat truth = synth::renderInstances(scene, sc.rig.tof);
  SegmentationSettings s;
  s.components = ComponentMethod::ClosestPoint;
  s.trayDistance = 0.06;  // the apple is about 7 cm tall: the tray (table) lies beyond
  const FrameObjects fo = segmentObjects(f, sc.rig, s);
  ASSERT_GE(fo.objects.size(), 1u) << fo.note;
  const MatchCount m = matchMasks(fo.labels, truth, 0.5, 20);
  std::printf("closest point, top-down apple: %d detections, %d matched of %d; truth %d px, found %d px, overlap %d px\n", m.detections, m.matched, m.truths,
              cv::countNonZero(truth), cv::countNonZero(fo.labels), cv::countNonZero(truth & fo.labels));
  EXPECT_EQ(m.matched, 1);
}

TEST(ObjectsMatch, BoxAndMaskMatching) {
  EXPECT_DOUBLE_EQ(boxIoU(cv::Rect(0, 0, 10, 10), cv::Rect(5, 0, 10, 10)), 50.0 / 150.0);
  const MatchCount m = matchBoxes({cv::Rect(0, 0, 10, 10), cv::Rect(100, 100, 5, 5), cv::Rect(1, 1, 10, 10)}, {cv::Rect(0, 0, 10, 10)});
  EXPECT_EQ(m.matched, 1);  // one-to-one: the second overlapping box is a false positive
  EXPECT_EQ(m.detections, 3);
  EXPECT_DOUBLE_EQ(m.precision(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.recall(), 1.0);
  const MatchCount none = matchBoxes({}, {});
  EXPECT_DOUBLE_EQ(none.precision(), 1.0);
  EXPECT_DOUBLE_EQ(none.recall(), 1.0);
}

}  // namespace
}  // namespace tof::objects
