#include "core/calib/calibration_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/serial/json_file.h"

namespace tof::calib {
namespace {

nlohmann::json intrinsicsJson(const IntrinsicsResult& r, const CameraModel& final) {
  const auto& k = final.intrinsics();
  nlohmann::json views = nlohmann::json::array();
  for (const auto& v : r.views)
    views.push_back({{"name", v.name}, {"used", v.used}, {"rms_px", v.rmsError}, {"outlier", v.outlier},
                     {"corner_errors_px", v.cornerErrors}});
  return {{"camera", final.name()},
          {"width", final.width()},
          {"height", final.height()},
          {"fx", k.fx},
          {"fy", k.fy},
          {"cx", k.cx},
          {"cy", k.cy},
          {"distortion", std::vector<double>(final.distortion().coeffs.begin(), final.distortion().coeffs.end())},
          {"alone", {{"fx", r.camera.intrinsics().fx}, {"fy", r.camera.intrinsics().fy}, {"cx", r.camera.intrinsics().cx},
                     {"cy", r.camera.intrinsics().cy}, {"rms_px", r.rmsError}, {"std_deviations", r.stdDeviations}}},
          {"coverage", {{"x", r.coverage.x}, {"y", r.coverage.y}, {"size", r.coverage.size}, {"skew", r.coverage.skew},
                        {"grid_fraction", r.coverage.gridFraction}}},
          {"views", views}};
}

}  // namespace

void writeCalibrationReport(const RigCalibration& c, const CheckerboardSpec& spec, const std::string& path) {
  nlohmann::json cams = nlohmann::json::array();
  cams.push_back(intrinsicsJson(c.tof, c.rig.tof));
  for (size_t i = 0; i < c.colour.size(); ++i) cams.push_back(intrinsicsJson(c.colour[i], c.rig.colour[i].camera));
  nlohmann::json poses = nlohmann::json::array();
  for (size_t i = 0; i < c.rig.colour.size(); ++i) {
    const Eigen::Isometry3d& T = c.rig.colour[i].colourFromTof;
    const Eigen::Vector3d centre = T.inverse().translation();
    poses.push_back({{"camera", c.rig.colour[i].camera.name()},
                     {"colour_from_tof_translation_m", {T.translation().x(), T.translation().y(), T.translation().z()}},
                     {"centre_in_tof_frame_m", {centre.x(), centre.y(), centre.z()}},
                     {"rotation_deg", Eigen::AngleAxisd(T.linear()).angle() * 180 / M_PI},
                     {"stereo_rms_px", i < c.stereo.size() ? c.stereo[i].rmsError : 0.0},
                     {"stereo_views", i < c.stereo.size() ? c.stereo[i].viewsUsed : 0}});
  }
  const nlohmann::json j = {{"format", "tofworkbench.calibration-report"},
                            {"version", 1},
                            {"board", {{"cols", spec.cols}, {"rows", spec.rows}, {"square_m", spec.square}}},
                            {"joint_rms_px", c.jointRmsError},
                            {"cameras", cams},
                            {"poses", poses}};
  serial::writeJsonFile(path, j);
}

std::string summariseCalibration(const RigCalibration& c) {
  std::ostringstream s;
  char line[400];
  auto camera = [&](const IntrinsicsResult& r, const CameraModel& final) {
    int used = 0, outliers = 0;
    for (const auto& v : r.views) {
      used += v.used;
      outliers += v.outlier;
    }
    const auto& k = final.intrinsics();
    const auto sd = [&](size_t i) { return i < r.stdDeviations.size() ? r.stdDeviations[i] : NAN; };
    std::snprintf(line, sizeof line,
                  "%-6s %dx%d  fx %.2f (+-%.2f)  fy %.2f (+-%.2f)  cx %.2f (+-%.2f)  cy %.2f (+-%.2f)\n"
                  "       alone: RMS %.3f px from %d of %zu views; %d flagged as outliers\n"
                  "       coverage x %.0f%%  y %.0f%%  size %.0f%%  skew %.0f%%  image cells %.0f%%\n",
                  final.name().c_str(), final.width(), final.height(), k.fx, sd(0), k.fy, sd(1), k.cx, sd(2), k.cy, sd(3),
                  r.rmsError, used, r.views.size(), outliers, 100 * r.coverage.x,
                  100 * r.coverage.y, 100 * r.coverage.size, 100 * r.coverage.skew, 100 * r.coverage.gridFraction);
    s << line;
  };
  camera(c.tof, c.rig.tof);
  for (size_t i = 0; i < c.colour.size(); ++i) camera(c.colour[i], c.rig.colour[i].camera);
  for (size_t i = 0; i < c.rig.colour.size(); ++i) {
    const Eigen::Vector3d centre = c.rig.colour[i].colourFromTof.inverse().translation();
    std::snprintf(line, sizeof line, "%-6s centre in ToF frame (%.1f, %.1f, %.1f) mm, rotation %.3f deg, stereo RMS %.3f px (%d views)\n",
                  c.rig.colour[i].camera.name().c_str(), 1000 * centre.x(), 1000 * centre.y(), 1000 * centre.z(),
                  Eigen::AngleAxisd(c.rig.colour[i].colourFromTof.linear()).angle() * 180 / M_PI,
                  i < c.stereo.size() ? c.stereo[i].rmsError : 0.0, i < c.stereo.size() ? c.stereo[i].viewsUsed : 0);
    s << line;
  }
  if (c.jointRmsError > 0) {
    std::snprintf(line, sizeof line, "joint refinement of all cameras and poses: RMS %.3f px\n", c.jointRmsError);
    s << line;
  }
  return s.str();
}

}  // namespace tof::calib
