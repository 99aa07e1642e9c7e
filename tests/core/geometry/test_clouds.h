#pragma once
// Organized clouds the geometry tests share: a plane in closed form, a synthetic tabletop frame
// (core/synth) and the analytic tabletop (analytic_scene.h), each on its camera's pixel grid.
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/camera/rig.h"
#include "core/geometry/point_cloud.h"
#include "core/synth/generator.h"
#include "core/synth/renderer.h"
#include "core/synth/synthetic_rig.h"
#include "tests/core/geometry/analytic_scene.h"

namespace tof::test {

/// Depth of the plane n . X = d seen by the camera (z along each ray).
inline cv::Mat planeDepth(const CameraModel& cam, const Eigen::Vector3d& n, double d) {
  const cv::Mat rays = geometry::rayMap(cam);
  cv::Mat depth(cam.height(), cam.width(), CV_32FC1);
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      const cv::Vec3f r = rays.at<cv::Vec3f>(y, x);
      depth.at<float>(y, x) = static_cast<float>(d / (n.x() * r[0] + n.y() * r[1] + n.z() * r[2]));
    }
  return depth;
}

/// The ToF cloud of a synthetic tabletop frame (core/synth object-mix, seed 2, frame 0).
inline cv::Mat tabletopCloud(CameraModel& cam) {
  const Rig rig = synth::syntheticRig();
  cam = rig.tof;
  synth::Renderer renderer(rig);
  synth::SynthSettings s;
  s.seed = 2;
  return geometry::backProject(synth::renderFrame(renderer, s, 0).depth, rig.tof);
}

/// The analytic tabletop seen by `cam`, back-projected.
inline cv::Mat analyticCloud(const CameraModel& cam) { return geometry::backProject(analyticFrame(cam).depth, cam); }

}  // namespace tof::test
