// Project manifest and label images: round trips and atomic writes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/io/indexed_png.h"
#include "core/project/label_export.h"
#include "core/project/project.h"
#include "core/synth/demo_project.h"
#include "core/synth/objects.h"
#include "tests/support/test_support.h"

namespace tof {
namespace {

TEST(Project, ManifestRoundTrip) {
  test::TempDir dir;
  project::Project p;
  p.folder = dir.str("proj");
  p.name = "bench";
  p.recordings = {{"tabletop", "recordings/tabletop"}, {"boards", "/abs/boards"}};
  p.classes = synth::tabletopClasses();
  project::saveProject(p);
  const project::Project q = project::loadProject(p.folder);
  EXPECT_EQ(q.name, "bench");
  ASSERT_EQ(q.recordings.size(), 2u);
  EXPECT_EQ(q.recordings[0].id, "tabletop");
  EXPECT_EQ(q.recordingPath(q.recordings[0]), (std::filesystem::path(p.folder) / "recordings/tabletop").string());
  EXPECT_EQ(q.recordingPath(q.recordings[1]), "/abs/boards");
  EXPECT_EQ(q.classes, p.classes);
  EXPECT_EQ(test::listFiles(p.folder), std::vector<std::string>{"project.json"});
}

TEST(Project, LabelsRoundTripAndUnpaintedFramesAreZero) {
  test::TempDir dir;
  project::Project p;
  p.folder = dir.str();
  p.recordings = {{"r1", "r1"}};
  project::saveProject(p);
  cv::Mat labels(144, 176, CV_16UC1, cv::Scalar(0));
  labels(cv::Rect(10, 20, 30, 40)).setTo(3);
  labels.at<std::uint16_t>(0, 0) = 65535;
  project::saveLabels(p, "r1", 7, labels);
  const cv::Mat back = project::loadLabels(p, "r1", 7, 176, 144);
  EXPECT_EQ(cv::countNonZero(back != labels), 0);
  EXPECT_EQ(cv::countNonZero(project::loadLabels(p, "r1", 8, 176, 144)), 0);
  EXPECT_THROW(project::saveLabels(p, "unknown", 0, labels), InvalidArgumentError);
  EXPECT_THROW(project::loadLabels(p, "r1", 7, 100, 100), BadInputError);  // wrong size on disk
}

// Painted labels leave the project as palette PNGs (value = class id) with a class file; frames
// nobody painted are left out; an existing folder is not replaced unless asked.
TEST(Project, LabelImagesExportAsPalettePngsWithTheirClasses) {
  test::TempDir dir;
  project::Project p;
  p.folder = dir.str("proj");
  p.recordings = {{"r1", "r1"}};
  p.classes = synth::tabletopClasses();
  project::saveProject(p);
  cv::Mat a(144, 176, CV_16UC1, cv::Scalar(0)), b = a.clone();
  a(cv::Rect(10, 20, 30, 40)).setTo(2);
  b(cv::Rect(50, 60, 5, 5)).setTo(1);
  project::saveLabels(p, "r1", 0, a);
  project::saveLabels(p, "r1", 3, b);
  project::saveLabels(p, "r1", 4, cv::Mat(144, 176, CV_16UC1, cv::Scalar(0)));  // painted, then erased
  EXPECT_EQ(project::exportLabelImages(p, "r1", 6, 176, 144, dir.str("out")), 2);
  EXPECT_EQ(test::listFiles(dir.str("out")), (std::vector<std::string>{"classes.json", "labels/000000.png", "labels/000003.png"}));
  const io::IndexedImage back = io::readIndexedPng(dir.str("out/labels/000003.png"));
  cv::Mat back16;
  back.indices.convertTo(back16, CV_16U);
  EXPECT_EQ(cv::countNonZero(back16 != b), 0);
  EXPECT_EQ(back.palette.at(2), p.classes.find(2)->colour);
  EXPECT_NE(test::fileBytes(dir.str("out/classes.json")).find(p.classes.find(2)->name), std::string::npos);
  EXPECT_THROW(project::exportLabelImages(p, "r1", 6, 176, 144, dir.str("out")), WriteError);
  EXPECT_EQ(project::exportLabelImages(p, "r1", 1, 176, 144, dir.str("out"), true), 1);
  EXPECT_EQ(test::listFiles(dir.str("out")).size(), 2u);
}

TEST(Project, DuplicateRecordingIdsAreRejected) {
  test::TempDir dir;
  std::ofstream(dir.str("project.json")) << R"({"format": "tofworkbench.project", "version": 1,
    "recordings": [{"id": "a", "path": "x"}, {"id": "a", "path": "y"}]})";
  EXPECT_THROW(project::loadProject(dir.str()), BadInputError);
}

TEST(Project, DemoProjectIsCreatedOnceAndReused) {
  test::TempDir dir;
  const std::string folder = dir.str("demo");
  synth::ensureDemoProject(folder);
  const project::Project p = project::loadProject(folder);
  EXPECT_EQ(p.recordings.size(), 2u);
  const auto stamp = std::filesystem::last_write_time(project::projectManifestPath(folder));
  synth::ensureDemoProject(folder);  // complete: left alone
  EXPECT_EQ(stamp, std::filesystem::last_write_time(project::projectManifestPath(folder)));
}

}  // namespace
}  // namespace tof
