// One frame's recognition as the Objects workspace shows it (core/objects/frame_recognition.h):
// segmentation plus classification, the outline drawn in each image of the rig and the 3D box.
// Synthetic object-views and object-mix recordings of the SR4000-like rig (core/synth), made here.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "core/io/recording.h"
#include "core/objects/frame_recognition.h"
#include "core/objects/labelled_views.h"
#include "core/objects/object_classifier.h"
#include "core/synth/generator.h"
#include "core/synth/synthetic_rig.h"
#include "tests/support/test_support.h"

namespace tof::objects {
namespace {

/// Fills the outline's regions (even-odd like cv::drawContours with FILLED on external contours).
cv::Mat fill(const std::vector<std::vector<cv::Point>>& outline, cv::Size size) {
  cv::Mat m = cv::Mat::zeros(size, CV_8UC1);
  cv::drawContours(m, outline, -1, cv::Scalar(255), cv::FILLED);
  return m;
}

double iou(const cv::Mat& a, const cv::Mat& b) {
  const double inter = cv::countNonZero(a & b), uni = cv::countNonZero(a | b);
  return uni > 0 ? inter / uni : 0.0;
}

struct MixFrame {
  Rig rig = synth::syntheticRig();
  synth::SynthSettings settings;
  io::Frame frame;
  MixFrame(int index = 3) {
    settings.kind = synth::SceneKind::ObjectMix;
    settings.seed = 5;
    settings.frames = 8;
    synth::Renderer renderer(rig);
    frame = synth::renderFrame(renderer, settings, index);
  }
};

TEST(FrameRecognition, SegmentsWithoutAClassifierAsSegmentationDoes) {
  const MixFrame f;
  const SegmentationSettings st;
  const FrameRecognition r = recogniseFrame(f.frame, f.rig, st);
  const FrameObjects direct = segmentObjects(f.frame, f.rig, st);
  ASSERT_GE(r.found.objects.size(), 2u) << "object-mix frames hold two or three objects";
  ASSERT_EQ(r.found.objects.size(), direct.objects.size());
  for (size_t i = 0; i < direct.objects.size(); ++i) EXPECT_EQ(r.found.objects[i].pixelCount, direct.objects[i].pixelCount);
  EXPECT_TRUE(r.predictions.empty());
  EXPECT_GT(r.segmentMs, 0.0);
  for (const auto& o : r.found.objects) EXPECT_EQ(o.classId, 0) << "nothing classified without a model";
}

TEST(FrameRecognition, DepthOutlineEnclosesTheMask) {
  const MixFrame f;
  const FrameRecognition r = recogniseFrame(f.frame, f.rig, {});
  ASSERT_FALSE(r.found.objects.empty());
  for (const auto& o : r.found.objects) {
    cv::Mat mask = cv::Mat::zeros(f.frame.depth.size(), CV_8UC1);
    o.mask.copyTo(mask(o.box));
    const auto outline = objectOutline(o, f.rig, -1);
    ASSERT_FALSE(outline.empty());
    // The filled outline is the mask up to its holes (external contours only): at least 0.9 IoU.
    EXPECT_GT(iou(fill(outline, mask.size()), mask), 0.9) << "object " << o.id;
  }
}

TEST(FrameRecognition, ColourOutlineMatchesTheColourMaskOfItsCamera) {
  const MixFrame f;
  SegmentationSettings st;
  st.colourCamera = 0;
  const FrameRecognition r = recogniseFrame(f.frame, f.rig, st);
  ASSERT_FALSE(r.found.objects.empty());
  const cv::Size image(f.rig.colour[0].camera.width(), f.rig.colour[0].camera.height());
  for (const auto& o : r.found.objects) {
    ASSERT_FALSE(o.colourMask.empty());
    cv::Mat mask = cv::Mat::zeros(image, CV_8UC1);
    o.colourMask.copyTo(mask(o.colourBox));
    // The outline closes the gaps between projected points a little more (3 pixels) than the
    // colour mask does: IoU 0.8 at this object size (tens of pixels across).
    EXPECT_GT(iou(fill(objectOutline(o, f.rig, 0), image), mask), 0.8) << "object " << o.id;
    // The second camera sees it too, inside its image.
    const auto right = objectOutline(o, f.rig, 1);
    ASSERT_FALSE(right.empty());
    for (const auto& c : right)
      for (const cv::Point& p : c) {
        EXPECT_GE(p.x, 0);
        EXPECT_LT(p.x, f.rig.colour[1].camera.width());
        EXPECT_GE(p.y, 0);
        EXPECT_LT(p.y, f.rig.colour[1].camera.height());
      }
  }
  EXPECT_TRUE(objectOutline(r.found.objects.front(), f.rig, 2).empty()) << "the rig has two colour cameras";
}

TEST(FrameRecognition, BoxEdgesEncloseEveryPoint) {
  const MixFrame f;
  const FrameRecognition r = recogniseFrame(f.frame, f.rig, {});
  ASSERT_FALSE(r.found.objects.empty());
  for (const auto& o : r.found.objects) {
    const auto edges = boxEdges(o);
    // Every edge is as long as one of the box's sides.
    for (const auto& e : edges) {
      const float len = (e.second - e.first).norm();
      const Eigen::Vector3f sides = 2 * o.halfExtent;
      EXPECT_LT((sides.array() - len).abs().minCoeff(), 1e-5f);
    }
    // Every point lies inside the box (1 mm for rounding).
    for (int i = 0; i < o.cloud.rows; ++i) {
      const cv::Vec3f p = o.cloud.at<cv::Vec3f>(i);
      const Eigen::Vector3f q = o.axes.transpose() * (Eigen::Vector3f(p[0], p[1], p[2]) - o.boxCentre);
      EXPECT_TRUE((q.cwiseAbs() - o.halfExtent).maxCoeff() < 1e-3f) << "object " << o.id << " point " << i;
    }
  }
}

TEST(FrameRecognition, BoxOnTheTableStandsOnItAndEnclosesEveryPoint) {
  const MixFrame f;
  const FrameRecognition r = recogniseFrame(f.frame, f.rig, {});
  ASSERT_TRUE(r.found.plane.found());
  const Plane& table = r.found.plane;
  for (const auto& o : r.found.objects) {
    const auto edges = boxEdgesOnTable(o, table);
    // Its lowest corners lie on the table (within its fit tolerance), and four of its edges
    // stand along the table's normal.
    float lowest = 1e9f, highest = -1e9f;
    int upright = 0;
    for (const auto& e : edges) {
      lowest = std::min({lowest, table.height(e.first), table.height(e.second)});
      highest = std::max({highest, table.height(e.first), table.height(e.second)});
      upright += std::abs((e.second - e.first).normalized().dot(table.normal)) > 0.999f;
    }
    EXPECT_NEAR(lowest, 0.f, 0.012f) << "object " << o.id;
    EXPECT_EQ(upright, 4) << "object " << o.id;
    // No point of the object above the box's top (1 mm).
    for (int i = 0; i < o.cloud.rows; ++i) {
      const cv::Vec3f p = o.cloud.at<cv::Vec3f>(i);
      EXPECT_LE(table.height(Eigen::Vector3f(p[0], p[1], p[2])), highest + 1e-3f);
    }
  }
}

TEST(FrameRecognition, ClassifiesEveryObjectWithAModel) {
  // A k-NN learnt from an object-views recording's truth masks, then its own frames segmented
  // and recognised: the segmented object is nearly the truth mask's, so the nearest entry is
  // (nearly) itself and most frames come out right.
  const test::TempDir tmp;
  const std::string folder = tmp.str("views");
  synth::SynthSettings s;
  s.kind = synth::SceneKind::ObjectViews;
  s.frames = 14;
  s.seed = 3;
  synth::writeSyntheticRecording(s, folder);
  const auto views = loadLabelledViews(folder, {});
  ASSERT_EQ(views.size(), 14u);
  const std::vector<DescriptorKind> kinds = {DescriptorKind::HistogramOfDepth, DescriptorKind::HuMoments,
                                             DescriptorKind::ShapeMeasures};
  const ObjectClassifier knn = ObjectClassifier::trainKnn(describeObjects(views, kinds, {}, nullptr, 1), {});
  io::RecordingReader reader(folder);
  int correct = 0, objects = 0;
  for (int i = 0; i < reader.frameCount(); ++i) {
    const FrameRecognition r = recogniseFrame(reader.readFrame(i), reader.rig(), {}, &knn);
    ASSERT_EQ(r.predictions.size(), r.found.objects.size());
    for (size_t k = 0; k < r.found.objects.size(); ++k) {
      const SegmentedObject& o = r.found.objects[k];
      ASSERT_GE(r.predictions[k].classIndex, 0);
      EXPECT_EQ(o.classId, r.predictions[k].classIndex + 1);
      EXPECT_EQ(o.className, knn.classes()[static_cast<size_t>(r.predictions[k].classIndex)]);
      EXPECT_GT(o.confidence, 0.f);
      EXPECT_LE(o.confidence, 1.f);
      ++objects;
      const auto view = std::find_if(views.begin(), views.end(), [i](const LabelledObject& v) { return v.frame == i; });
      ASSERT_NE(view, views.end());
      correct += o.className == view->className;
    }
  }
  ASSERT_GE(objects, 14);
  EXPECT_GE(correct, 12) << correct << " of " << objects << " objects";
}

}  // namespace
}  // namespace tof::objects
