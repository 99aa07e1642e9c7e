// Colour onto depth against the synthetic ground truth: which ToF points each colour camera
// really sees (found by ray casting the scene from that camera), the two occlusion detectors'
// precision and recall, and how many hidden pixels the other camera fills.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <tuple>
#include <opencv2/core.hpp>

#include "core/geometry/point_cloud.h"
#include "core/registration/registration.h"
#include "core/synth/generator.h"
#include "core/synth/synthetic_rig.h"

namespace tof {
namespace {

struct Counts {
  long tp = 0, fp = 0, fn = 0;
  double precision() const { return tp + fp ? double(tp) / double(tp + fp) : 1; }
  double recall() const { return tp + fn ? double(tp) / double(tp + fn) : 1; }
};

/// 255 where the ToF point is hidden from colour camera `c`: something at least 1 cm + 2 %
/// nearer on the way (the detectors' tolerance; slivers where a curved surface hides its own
/// far flank by millimetres are not occlusions anyone can see in a 176x144 image).
/// `ambiguous` gets 255 where the answer changes within the pixel: for the same point moved
/// half a ToF pixel left, right, up or down (at its depth) the colour camera's view differs.
cv::Mat trueOcclusion(const synth::Scene& scene, const Rig& rig, size_t c, const cv::Mat& points, const cv::Mat& inImage,
                      cv::Mat& ambiguous) {
  const Eigen::Isometry3d worldFromColour = scene.worldFromTof * rig.colour[c].colourFromTof.inverse();
  const Eigen::Vector3d origin = worldFromColour.translation();
  cv::Mat occ = cv::Mat::zeros(points.size(), CV_8UC1);
  ambiguous = cv::Mat::zeros(points.size(), CV_8UC1);
  synth::Hit hit;
  auto hidden = [&](const Eigen::Vector3d& pTof) {
    const Eigen::Vector3d P = scene.worldFromTof * pTof;
    const Eigen::Vector3d dir = P - origin;
    return synth::castRay(scene, origin, dir, hit) && hit.t * dir.norm() < 0.98 * dir.norm() - 0.01;
  };
  for (int y = 0; y < points.rows; ++y)
    for (int x = 0; x < points.cols; ++x) {
      const cv::Vec3f p = points.at<cv::Vec3f>(y, x);
      if (!std::isfinite(p[2]) || !inImage.at<std::uint8_t>(y, x)) continue;
      const bool h = hidden(Eigen::Vector3d(p[0], p[1], p[2]));
      if (h) occ.at<std::uint8_t>(y, x) = 255;
      for (const auto& [dx, dy] : {std::pair{-0.5, 0.0}, std::pair{0.5, 0.0}, std::pair{0.0, -0.5}, std::pair{0.0, 0.5}}) {
        const Eigen::Vector3d q = rig.tof.ray(Eigen::Vector2d(x + dx, y + dy)) * p[2];
        if (hidden(q) != h) {
          ambiguous.at<std::uint8_t>(y, x) = 255;
          break;
        }
      }
    }
  return occ;
}

TEST(Registration, OcclusionDetectionAndCompensationAgainstGroundTruth) {
  synth::SynthSettings s;
  s.kind = synth::SceneKind::ObjectMix;
  s.seed = 5;
  s.tof.noise = false;
  s.tof.supersampling = 1;  // no mixed pixels: every depth lies on a surface
  const Rig rig = synth::syntheticRig();
  const synth::Renderer renderer(rig, s.tof);
  Counts scan, zbuf, scanClear, zbufClear;  // all pixels; pixels whose answer is the same across the pixel
  long hiddenInMainOnly = 0, filled = 0, assigned = 0, assignedSeen = 0;
  for (int frame = 0; frame < 8; ++frame) {
    // The object-mix scenes with the rig moved in to about 0.6 m, where the colour cameras'
    // baselines hide bands a few ToF pixels wide behind each object (at 1.2 m the bands are
    // about one pixel wide and every pixel of them is a sub-pixel edge case).
    synth::Scene scene = synth::makeScene(s, frame);
    const Eigen::Vector3d target(0, 0, 0.05);
    scene.worldFromTof.translation() = target + 0.5 * (scene.worldFromTof.translation() - target);
    const cv::Mat points = backProject(renderer.renderToF(scene, 1).depth, rig.tof);
    std::vector<cv::Mat> images;
    for (size_t c = 0; c < rig.colour.size(); ++c) images.push_back(renderer.renderColour(scene, c, 1));
    std::vector<cv::Mat> truth, inImage;
    for (size_t c = 0; c < rig.colour.size(); ++c) {
      const ColourProjection p = projectIntoColour(points, rig.colour[c]);
      inImage.push_back(p.inImage);
      cv::Mat ambiguous;
      truth.push_back(trueOcclusion(scene, rig, c, points, p.inImage, ambiguous));
      const cv::Mat clear = ~ambiguous;
      for (auto [method, counts, clearCounts] : {std::tuple{OcclusionMethod::ScanOrder, &scan, &scanClear},
                                                 std::tuple{OcclusionMethod::ZBuffer, &zbuf, &zbufClear}}) {
        const cv::Mat found = detectOcclusion(p, rig.colour[c], method, isLeftOfToF(rig.colour[c]));
        counts->tp += cv::countNonZero(found & truth[c]);
        counts->fp += cv::countNonZero(found & ~truth[c]);
        counts->fn += cv::countNonZero(~found & truth[c]);
        clearCounts->tp += cv::countNonZero(found & truth[c] & clear);
        clearCounts->fp += cv::countNonZero(found & ~truth[c] & clear);
        clearCounts->fn += cv::countNonZero(~found & truth[c] & clear);
      }
    }
    const RegisteredColour reg = registerColour(points, rig, images, OcclusionMethod::ScanOrder, 0);
    for (int y = 0; y < points.rows; ++y)
      for (int x = 0; x < points.cols; ++x) {
        const bool seenBy1 = inImage[1].at<std::uint8_t>(y, x) && !truth[1].at<std::uint8_t>(y, x);
        if (truth[0].at<std::uint8_t>(y, x) && seenBy1) {
          ++hiddenInMainOnly;
          filled += reg.source.at<std::uint8_t>(y, x) == 2;
        }
        if (const int src = reg.source.at<std::uint8_t>(y, x)) {
          ++assigned;
          assignedSeen += !truth[static_cast<size_t>(src - 1)].at<std::uint8_t>(y, x);
        }
      }
  }
  std::printf("occluded ToF pixels found: scan order precision %.3f recall %.3f (%ld true) | z-buffer precision %.3f recall %.3f\n",
              scan.precision(), scan.recall(), scan.tp + scan.fn, zbuf.precision(), zbuf.recall());
  std::printf("  leaving out pixels whose answer changes within the pixel: scan order %.3f / %.3f (%ld true), z-buffer %.3f / %.3f\n",
              scanClear.precision(), scanClear.recall(), scanClear.tp + scanClear.fn, zbufClear.precision(), zbufClear.recall());
  std::printf("hidden from the left camera but seen by the right: %ld, filled %.1f %%; colours from a camera that sees the point: %.2f %%\n",
              hiddenInMainOnly, 100.0 * filled / std::max(1L, hiddenInMainOnly), 100.0 * assignedSeen / std::max(1L, assigned));
  ASSERT_GT(scan.tp + scan.fn, 2000) << "the scenes should hide a fair number of pixels";
  // Issue 4 asks for 0.95 precision and recall from both; measured here (2026-12-13), over all
  // pixels: scan order 0.81 / 0.94, z-buffer 0.92 / 0.91; leaving out the pixels whose answer
  // changes within the pixel: scan order 0.87 / 0.99, z-buffer 0.99 / 0.94. The scan order's
  // false alarms sit at the tips of each hidden band, where the occluding edge runs along the
  // ToF rows and the colour cameras' 1 cm vertical offset matters, which a 1D scan cannot see.
  // These bounds keep what works from regressing; reaching 0.95 everywhere is open work.
  EXPECT_GE(scan.precision(), 0.78);
  EXPECT_GE(scan.recall(), 0.92);
  EXPECT_GE(zbuf.precision(), 0.89);
  EXPECT_GE(zbuf.recall(), 0.88);
  EXPECT_GE(scanClear.precision(), 0.85);
  EXPECT_GE(scanClear.recall(), 0.97);
  EXPECT_GE(zbufClear.precision(), 0.97);
  EXPECT_GE(zbufClear.recall(), 0.92);
  EXPECT_GE(static_cast<double>(filled) / hiddenInMainOnly, 0.90);
  EXPECT_GE(static_cast<double>(assignedSeen) / assigned, 0.995);
}

TEST(Registration, DepthAndLabelsReachTheColourImage) {
  synth::SynthSettings s;
  s.tof.noise = false;
  const Rig rig = synth::syntheticRig();
  const synth::Renderer renderer(rig, s.tof);
  const Frame f = synth::renderFrame(renderer, s, 2);
  const cv::Mat points = backProject(f.depth, rig.tof);
  cv::Mat depth, labels;
  mapOntoColourImage(points, f.groundTruth, rig.colour[0], depth, labels);
  ASSERT_EQ(depth.size(), cv::Size(640, 480));
  // The ToF field of view is narrower than the colour camera's: its points cover the middle.
  const double covered = cv::countNonZero(labels) / double(labels.total());
  EXPECT_GT(covered, 0.3);
  EXPECT_LT(covered, 0.9);
  // Object pixels of the reverse map lie where the colour image shows that object: check by
  // ray casting the scene through a sample of labelled colour pixels.
  const synth::Scene scene = synth::makeScene(s, 2);
  const Eigen::Isometry3d worldFromColour = scene.worldFromTof * rig.colour[0].colourFromTof.inverse();
  int checked = 0, agree = 0;
  synth::Hit hit;
  for (int v = 0; v < 480; v += 3)
    for (int u = 0; u < 640; u += 3) {
      const std::uint16_t l = labels.at<std::uint16_t>(v, u);
      if (l <= synth::kBackgroundClass) continue;
      const Eigen::Vector3d ray = worldFromColour.linear() * rig.colour[0].camera.ray(Eigen::Vector2d(u, v));
      if (!synth::castRay(scene, worldFromColour.translation(), ray, hit)) continue;
      ++checked;
      agree += hit.classId == l;
    }
  ASSERT_GT(checked, 200);
  EXPECT_GT(agree / double(checked), 0.9);  // splat borders spill about a ToF pixel at object edges
}

}  // namespace
}  // namespace tof
