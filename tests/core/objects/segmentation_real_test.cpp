// Object segmentation on real Kinect frames from ../shared/data (skipped where it is absent):
// UW RGB-D Scenes table_1 (125 frames, 740 labelled boxes in table_1.mat) and PCL's milk-carton
// table-top cloud (milk_cartoon_all_small_clorox.pcd, the carton's pixels in
// derived/milk_in_scene_mask.png).
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <map>
#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/importers/detail/pcd_frames.h"
#include "core/importers/import_plan.h"
#include "core/importers/uw_scene_boxes.h"
#include "core/io/indexed_png.h"
#include "core/objects/detection_match.h"
#include "core/objects/segmentation.h"
#include "core/serial/atomic_file.h"
#include "tests/support/test_support.h"

namespace tof::objects {
namespace {

// A MAT v5 file written here as MATLAB writes one (uncompressed): 'bboxes', a 1x3 cell of a 1x2
// struct array, an empty matrix and a 1x1 struct; no data files needed (CI has none).
class MatWriter {
 public:
  static std::string element(std::uint32_t type, const std::string& data) {
    std::string e = u32(type) + u32(static_cast<std::uint32_t>(data.size())) + data;
    e.resize((e.size() + 7) / 8 * 8, '\0');
    return e;
  }
  static std::string u32(std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }
  static std::string matrix(std::uint32_t cls, std::int32_t rows, std::int32_t cols, const std::string& name, const std::string& body) {
    const std::string head = element(6, u32(cls) + u32(0)) + element(5, u32(static_cast<std::uint32_t>(rows)) + u32(static_cast<std::uint32_t>(cols))) +
                             element(1, name);
    return element(14, head + body);
  }
  static std::string number(double v) { return matrix(6, 1, 1, "", element(9, std::string(reinterpret_cast<const char*>(&v), 8))); }
  static std::string text(const std::string& t) {
    std::string utf16;
    for (char c : t) utf16 += std::string{c, '\0'};
    return matrix(4, 1, static_cast<std::int32_t>(t.size()), "", element(4, utf16));
  }
  static std::string boxes(const std::vector<std::array<double, 4>>& tblr, const std::vector<std::string>& cats) {
    const std::vector<std::string> fields = {"category", "instance", "top", "bottom", "left", "right"};
    std::string names;
    for (const auto& f : fields) names += f + std::string(32 - f.size(), '\0');
    std::string body = element(5, u32(32)) + element(1, names);
    for (size_t i = 0; i < tblr.size(); ++i) {
      body += text(cats[i]) + number(1);
      for (double v : tblr[i]) body += number(v);
    }
    return matrix(2, 1, static_cast<std::int32_t>(tblr.size()), "", body);
  }
  static std::string file(const std::string& variable) {
    std::string h = "MATLAB 5.0 MAT-file, written by the ToF Workbench tests";
    h.resize(116, ' ');
    h += std::string(8, '\0');
    h += std::string("\x00\x01IM", 4);
    return h + variable;
  }
};

TEST(ObjectsUwBoxes, ReadsCellsOfStructsFromAMatFile) {
  test::TempDir dir;
  const std::string cells = MatWriter::boxes({{10, 20, 30, 50}, {1, 480, 1, 640}}, {"cap", "bowl"}) +
                            MatWriter::matrix(6, 0, 0, "", MatWriter::element(9, "")) + MatWriter::boxes({{5, 5, 7, 9}}, {"soda_can"});
  serial::writeFileAtomic(dir.str("scene.mat"), MatWriter::file(MatWriter::matrix(1, 1, 3, "bboxes", cells)));
  const auto frames = importers::readUwSceneBoxes(dir.str("scene.mat"));
  ASSERT_EQ(frames.size(), 3u);
  ASSERT_EQ(frames[0].size(), 2u);
  EXPECT_EQ(frames[0][0].category, "cap");
  EXPECT_EQ(frames[0][0].box, cv::Rect(29, 9, 21, 11));  // left 30..right 50, top 10..bottom 20, 1-based inclusive
  EXPECT_EQ(frames[0][1].box, cv::Rect(0, 0, 640, 480));
  EXPECT_TRUE(frames[1].empty());
  ASSERT_EQ(frames[2].size(), 1u);
  EXPECT_EQ(frames[2][0].category, "soda_can");
  // A file without 'bboxes', and one cut short: errors naming the file.
  serial::writeFileAtomic(dir.str("other.mat"), MatWriter::file(MatWriter::matrix(1, 1, 3, "boxes", cells)));
  try {
    importers::readUwSceneBoxes(dir.str("other.mat"));
    ADD_FAILURE() << "no bboxes not refused";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("other.mat"), std::string::npos) << e.what();
  }
  const std::string whole = MatWriter::file(MatWriter::matrix(1, 1, 3, "bboxes", cells));
  serial::writeFileAtomic(dir.str("cut.mat"), whole.substr(0, whole.size() - 40));
  EXPECT_THROW(importers::readUwSceneBoxes(dir.str("cut.mat")), BadInputError);
}

// table_1.mat: 'bboxes', a cell per frame of structs {category, instance, top, bottom, left, right}.
TEST(ObjectsUwBoxes, ReadsTable1Annotations) {
  std::string mat;
  TOF_REQUIRE_SHARED_DATA("washington_rgbd_samples/rgbd-scenes/table/table_1.mat", mat);
  const auto frames = importers::readUwSceneBoxes(mat);
  ASSERT_EQ(frames.size(), 125u);
  std::map<std::string, int> perClass;
  int boxes = 0, empty = 0;
  for (const auto& f : frames) {
    empty += f.empty();
    for (const auto& b : f) {
      ++perClass[b.category], ++boxes;
      EXPECT_TRUE((b.box & cv::Rect(0, 0, 640, 480)) == b.box) << b.category << " box outside 640x480";
    }
  }
  // The counts the data's README gives.
  EXPECT_EQ(boxes, 740);
  EXPECT_EQ(empty, 1);
  EXPECT_EQ(perClass["cap"], 213);
  EXPECT_EQ(perClass["coffee_mug"], 149);
  EXPECT_EQ(perClass["cereal_box"], 119);
  EXPECT_EQ(perClass["bowl"], 114);
  EXPECT_EQ(perClass["soda_can"], 73);
  EXPECT_EQ(perClass["flashlight"], 72);
}

// Detected boxes (the box around each mask) against table_1.mat's labelled boxes, one-to-one at
// IoU 0.5, over all 125 frames. The scene also holds unlabelled things on the table (a stapler,
// cables, a lanyard, a window sill above it), which count as false detections here.
TEST(ObjectsSegmentationReal, Table1BoxesPrecisionRecall) {
  std::string folder, mat;
  TOF_REQUIRE_SHARED_DATA("washington_rgbd_samples/rgbd-scenes/table/table_1", folder);
  TOF_REQUIRE_SHARED_DATA("washington_rgbd_samples/rgbd-scenes/table/table_1.mat", mat);
  const auto truth = importers::readUwSceneBoxes(mat);
  importers::ImportOptions o;
  o.format = "washington";
  const importers::ImportPlan plan = importers::planImport(folder, o);
  ASSERT_EQ(plan.frames.size(), truth.size());
  for (PlaneMethod pm : {PlaneMethod::Ransac, PlaneMethod::Rhough}) {
    SegmentationSettings s;
    s.plane = pm;
    s.colourCrops = false;
    MatchCount m;
    int planes = 0;
    std::vector<float> largest;  // each detection's size across
    for (size_t i = 0; i < plan.frames.size(); ++i) {
      // Frames come in natural order: frame i is table_1_{i+1}, the mat file's cell i.
      ASSERT_EQ(plan.frames[i].key, "table_1_" + std::to_string(i + 1));
      const FrameObjects fo = segmentObjects(importers::loadImportedFrame(plan, static_cast<int>(i)), plan.info.rig, s);
      planes += fo.plane.found();
      std::vector<cv::Rect> det, gt;
      for (const auto& ob : fo.objects) det.push_back(ob.box), largest.push_back(2 * ob.halfExtent.maxCoeff());
      for (const auto& b : truth[i]) gt.push_back(b.box);
      m += matchBoxes(det, gt, 0.5);
    }
    std::printf("table_1, %s + plane grid: %d labelled boxes, %d detections, %d matched: precision %.3f, recall %.3f\n",
                planeMethodName(pm).c_str(), m.truths, m.detections, m.matched, m.precision(), m.recall());
    SCOPED_TRACE(planeMethodName(pm));
    EXPECT_EQ(planes, 125);
    EXPECT_EQ(m.truths, 740);
    // Measured 0.924 / 0.519 with either plane (1318 detections, 684 matched; 0.482 with 1419 before
    // components over 50 cm across were dropped): a few points of slack for the sampling.
    EXPECT_GE(m.recall(), 0.88);
    EXPECT_GE(m.precision(), 0.49);
    for (const auto& d : largest) EXPECT_LE(d, s.maxObjectSize + 1e-6) << planeMethodName(pm);
  }
}

// PCL's milk-carton scene (an organized 640x480 XYZRGBA PCD): the carton comes out as one object
// whose mask matches the known one.
TEST(ObjectsSegmentationReal, MilkCartonMask) {
  std::string pcd, maskFile;
  TOF_REQUIRE_SHARED_DATA("pcl_testdata/milk_cartoon_all_small_clorox.pcd", pcd);
  TOF_REQUIRE_SHARED_DATA("pcl_testdata/derived/milk_in_scene_mask.png", maskFile);
  const importers::PcdFrame cloud = importers::loadPcdFrame(pcd);
  ASSERT_EQ(cloud.points.size(), cv::Size(640, 480));
  double rms = 0;
  const Intrinsics k = importers::fitPinhole(cloud.points, rms);
  Rig rig;
  rig.tof = CameraModel("kinect", 640, 480, k);
  io::Frame f;
  f.depth = cloud.depth;
  const io::IndexedImage truth = io::readIndexedPng(maskFile);
  const cv::Mat carton = truth.indices > 0;
  ASSERT_EQ(cv::countNonZero(carton), 13704);
  for (ComponentMethod c : {ComponentMethod::PlaneGrid, ComponentMethod::OrganizedComponents}) {
    SegmentationSettings s;
    s.components = c;
    const FrameObjects fo = segmentCloud(cloud.points, f, rig, s);
    ASSERT_TRUE(fo.plane.found()) << fo.note;
    double best = 0;
    int bestId = 0;
    for (const auto& o : fo.objects) {
      const cv::Mat m = fo.labels == o.id;
      const double inter = cv::countNonZero(m & carton), uni = cv::countNonZero(m | carton);
      if (inter / uni > best) best = inter / uni, bestId = o.id;
    }
    std::printf("milk carton, %s: %zu objects, best mask IoU with the carton %.3f (object %d)\n", componentMethodName(c).c_str(),
                fo.objects.size(), best, bestId);
    SCOPED_TRACE(componentMethodName(c));
    EXPECT_GE(best, 0.85);
  }
}

}  // namespace
}  // namespace tof::objects
