#include "core/camera/rig.h"

#include <cmath>

#include "core/error/errors.h"
#include "core/serial/json_errors.h"
#include "core/serial/json_file.h"

namespace tof {
namespace {

constexpr const char* kRigFormat = "tofworkbench.rig";
constexpr int kRigVersion = 1;

nlohmann::json cameraToJson(const CameraModel& c) {
  const auto& k = c.intrinsics();
  const auto& d = c.distortion().coeffs;
  nlohmann::json dist = nlohmann::json::array();
  const size_t n = c.distortion().isRational() ? 8 : 5;
  for (size_t i = 0; i < n; ++i) dist.push_back(d[i]);
  return {{"name", c.name()}, {"width", c.width()}, {"height", c.height()}, {"fx", k.fx},
          {"fy", k.fy},       {"cx", k.cx},         {"cy", k.cy},           {"distortion", dist}};
}

CameraModel cameraFromJson(const nlohmann::json& j, const std::string& path) {
  using serial::field;
  using serial::intField;
  using serial::numberField;
  using serial::stringField;
  Intrinsics k{numberField(j, "fx", path), numberField(j, "fy", path), numberField(j, "cx", path),
               numberField(j, "cy", path)};
  Distortion d;
  const auto& dist = field(j, "distortion", path);
  if (!dist.is_array() || (dist.size() != 0 && dist.size() != 4 && dist.size() != 5 && dist.size() != 8))
    throw BadInputError(path, "\"distortion\" must be an array of 0, 4, 5 or 8 numbers (OpenCV order)");
  for (size_t i = 0; i < dist.size(); ++i) {
    if (!dist[i].is_number()) throw BadInputError(path, "\"distortion\" holds a non-number");
    d.coeffs[i] = dist[i].get<double>();
  }
  CameraModel cam(stringField(j, "name", path), intField(j, "width", path), intField(j, "height", path), k, d);
  try {
    cam.validate(path);
  } catch (const InvalidArgumentError& e) {
    throw BadInputError(path, e.what());
  }
  return cam;
}

nlohmann::json poseToJson(const Eigen::Isometry3d& T) {
  nlohmann::json r = nlohmann::json::array(), t = nlohmann::json::array();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.push_back(T.linear()(i, j));
  for (int i = 0; i < 3; ++i) t.push_back(T.translation()(i));
  return {{"rotation", r}, {"translation_m", t}};
}

Eigen::Isometry3d poseFromJson(const nlohmann::json& j, const std::string& path) {
  const auto& r = serial::field(j, "rotation", path);
  const auto& t = serial::field(j, "translation_m", path);
  if (!r.is_array() || r.size() != 9 || !t.is_array() || t.size() != 3)
    throw BadInputError(path, "a pose needs a 9-number \"rotation\" (row-major) and a 3-number \"translation_m\"");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) T.linear()(i, k) = r[i * 3 + k].get<double>();
    T.translation()(i) = t[i].get<double>();
  }
  const Eigen::Matrix3d R = T.linear();
  if ((R * R.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0)
    throw BadInputError(path, "a pose's \"rotation\" is not a rotation matrix");
  return T;
}

}  // namespace

void Rig::validate(const std::string& where) const {
  tof.validate(where);
  if (colour.size() > 2)
    throw InvalidArgumentError(where + ": a rig has at most two colour cameras, this one has " +
                               std::to_string(colour.size()));
  for (const auto& c : colour) {
    c.camera.validate(where);
    if (!c.colourFromTof.matrix().allFinite())
      throw InvalidArgumentError(where + ": colour camera '" + c.camera.name() + "' has a non-finite pose");
  }
}

double depthCorrectionAt(const std::vector<double>& correction, double z) {
  double c = 0, zk = 1;
  for (double k : correction) {
    c += k * zk;
    zk *= z;
  }
  return c;
}

void applyDepthCorrection(cv::Mat& depth, const std::vector<double>& correction) {
  if (correction.empty()) return;
  if (depth.type() != CV_32FC1) throw InvalidArgumentError("depth correction needs CV_32FC1 depth");
  for (int y = 0; y < depth.rows; ++y) {
    float* d = depth.ptr<float>(y);
    for (int x = 0; x < depth.cols; ++x)
      if (std::isfinite(d[x])) d[x] = static_cast<float>(d[x] - depthCorrectionAt(correction, d[x]));
  }
}

Rig readRig(const std::string& path) try {
  const nlohmann::json j = serial::readJsonFile(path);
  serial::checkFormat(j, kRigFormat, kRigVersion, path);
  Rig rig;
  rig.name = j.value("name", std::string());
  rig.tof = cameraFromJson(serial::field(j, "tof", path), path);
  const auto& colour = j.value("colour", nlohmann::json::array());
  if (!colour.is_array()) throw BadInputError(path, "\"colour\" must be an array");
  if (colour.size() > 2) throw BadInputError(path, "a rig has at most two colour cameras");
  if (j.contains("tof_depth_correction")) {
    const auto& c = j["tof_depth_correction"];
    if (!c.is_array() || c.size() > 8) throw BadInputError(path, "\"tof_depth_correction\" must be an array of at most 8 numbers");
    for (const auto& k : c) {
      if (!k.is_number()) throw BadInputError(path, "\"tof_depth_correction\" holds a non-number");
      rig.tofDepthCorrection.push_back(k.get<double>());
    }
  }
  for (const auto& c : colour) {
    ColourCamera cc;
    cc.camera = cameraFromJson(serial::field(c, "camera", path), path);
    cc.colourFromTof = poseFromJson(serial::field(c, "colour_from_tof", path), path);
    rig.colour.push_back(cc);
  }
  return rig;
} catch (const nlohmann::json::exception& e) {
  serial::throwJsonContentError(path, e);
}

void writeRig(const Rig& rig, const std::string& path) {
  rig.validate(path);
  nlohmann::json colour = nlohmann::json::array();
  for (const auto& c : rig.colour)
    colour.push_back({{"camera", cameraToJson(c.camera)}, {"colour_from_tof", poseToJson(c.colourFromTof)}});
  nlohmann::json j = {{"format", kRigFormat}, {"version", kRigVersion}, {"name", rig.name},
                      {"tof", cameraToJson(rig.tof)}, {"colour", colour}};
  if (!rig.tofDepthCorrection.empty()) j["tof_depth_correction"] = rig.tofDepthCorrection;
  serial::writeJsonFile(path, j);
}

}  // namespace tof
