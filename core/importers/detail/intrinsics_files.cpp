#include "core/importers/detail/intrinsics_files.h"

#include <cmath>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <vector>

#include "core/error/errors.h"
#include "core/serial/atomic_file.h"
#include "core/serial/json_errors.h"
#include "core/serial/json_file.h"

namespace tof::importers {
namespace {

std::string sizeText(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// The SDK's mode table: the sensor image is binned to `binned`, then cropped at `crop`.
struct AzureMode {
  int width, height, binnedW, binnedH, cropX, cropY;
  const char* name;
};
const AzureMode kDepthModes[] = {{320, 288, 512, 512, 96, 90, "NFOV 2x2 binned"},
                                 {640, 576, 1024, 1024, 192, 180, "NFOV unbinned"},
                                 {512, 512, 512, 512, 0, 0, "WFOV 2x2 binned"},
                                 {1024, 1024, 1024, 1024, 0, 0, "WFOV unbinned / passive IR"}};
const AzureMode kColourModes[] = {{1280, 720, 1280, 960, 0, 120, "720P"},     {1920, 1080, 1920, 1440, 0, 180, "1080P"},
                                  {2560, 1440, 2560, 1920, 0, 240, "1440P"},  {2048, 1536, 2048, 1536, 0, 0, "1536P"},
                                  {3840, 2160, 3840, 2880, 0, 360, "2160P"},  {4096, 3072, 4096, 3072, 0, 0, "3072P"}};

const AzureMode* findMode(int w, int h, bool depth) {
  if (depth) {
    for (const auto& m : kDepthModes)
      if (m.width == w && m.height == h) return &m;
  } else {
    for (const auto& m : kColourModes)
      if (m.width == w && m.height == h) return &m;
  }
  return nullptr;
}

CameraModel azureCamera(const nlohmann::json& cam, int w, int h, bool depth, const std::string& path) {
  const auto& p = serial::field(serial::field(cam, "Intrinsics", path), "ModelParameters", path);
  if (!p.is_array() || p.size() < 14) throw BadInputError(path, "Azure Kinect camera has fewer than 14 model parameters");
  std::vector<double> v;
  for (const auto& x : p) v.push_back(x.get<double>());
  // k4a_calibration_intrinsic_parameters_t: cx cy fx fy k1..k6 codx cody p2 p1
  Distortion d;
  d.coeffs = {v[4], v[5], v[13], v[12], v[6], v[7], v[8], v[9]};
  return CameraModel(depth ? "tof" : "colour", w, h, azureModeIntrinsics(v[0], v[1], v[2], v[3], w, h, depth), d);
}

IntrinsicsFile readAzure(const nlohmann::json& j, const std::string& path, int dw, int dh, int cw, int ch) {
  const auto& cams = serial::field(serial::field(j, "CalibrationInformation", path), "Cameras", path);
  const nlohmann::json *depthCam = nullptr, *colourCam = nullptr;
  for (const auto& c : cams) {
    const std::string purpose = c.value("Purpose", std::string());
    if (purpose == "CALIBRATION_CameraPurposeDepth") depthCam = &c;
    if (purpose == "CALIBRATION_CameraPurposePhotoVideo") colourCam = &c;
  }
  if (!depthCam) throw BadInputError(path, "Azure Kinect calibration has no depth camera");
  const AzureMode* dm = findMode(dw, dh, true);
  if (!dm)
    throw BadInputError(path, "depth images are " + sizeText(dw, dh) +
                                  ": not an Azure Kinect depth mode (320x288, 640x576, 512x512, 1024x1024)");
  IntrinsicsFile out;
  out.depth = azureCamera(*depthCam, dw, dh, true, path);
  out.description = std::string("Azure Kinect factory calibration (depth ") + dm->name;
  if (colourCam && cw > 0) {
    const AzureMode* cm = findMode(cw, ch, false);
    if (!cm) throw BadInputError(path, "colour images are " + sizeText(cw, ch) + ": not an Azure Kinect colour mode");
    ColourCamera c;
    c.camera = azureCamera(*colourCam, cw, ch, false, path);
    // The colour camera's Rt maps depth-camera points into the colour camera (metres):
    // x_colour = R x_depth + t. Checked on the pyk4a frame: depth edges fall on colour edges.
    const auto& rt = serial::field(*colourCam, "Rt", path);
    const auto& R = serial::field(rt, "Rotation", path);
    const auto& t = serial::field(rt, "Translation", path);
    if (R.size() != 9 || t.size() != 3) throw BadInputError(path, "Azure Kinect colour camera Rt is malformed");
    Eigen::Matrix3d rot;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) rot(r, k) = R[static_cast<size_t>(r * 3 + k)].get<double>();
    c.colourFromTof.linear() = rot;
    c.colourFromTof.translation() = Eigen::Vector3d(t[0].get<double>(), t[1].get<double>(), t[2].get<double>());
    out.colour = c;
    out.description += std::string(", colour ") + cm->name;
    out.descriptionText = Text("Azure Kinect factory calibration (depth %1, colour %2)",
                               {Text::verbatim(dm->name), Text::verbatim(cm->name)});
  } else {
    out.descriptionText = Text("Azure Kinect factory calibration (depth %1)", {Text::verbatim(dm->name)});
  }
  out.description += ")";
  return out;
}

IntrinsicsFile readOpen3d(const nlohmann::json& j, const std::string& path) {
  const int w = serial::intField(j, "width", path), h = serial::intField(j, "height", path);
  const auto& m = serial::field(j, "intrinsic_matrix", path);
  if (!m.is_array() || m.size() != 9) throw BadInputError(path, "\"intrinsic_matrix\" must hold 9 numbers");
  // Column-major (Eigen's layout, as Open3D writes it): fx at 0, fy at 4, cx at 6, cy at 7.
  IntrinsicsFile out;
  out.depth = CameraModel("tof", w, h, {m[0].get<double>(), m[4].get<double>(), m[6].get<double>(), m[7].get<double>()});
  out.description = "Open3D camera intrinsics";
  return out;
}

// The key, or the key with a leading underscore (autolab perception's .intr files: "_fx").
const nlohmann::json* plainKey(const nlohmann::json& j, const std::string& key) {
  for (const std::string& k : {key, "_" + key})
    if (j.contains(k)) return &j.at(k);
  return nullptr;
}

bool isPlainIntrinsics(const nlohmann::json& j) {
  return plainKey(j, "fx") && plainKey(j, "fy") &&
         ((plainKey(j, "cx") && plainKey(j, "cy")) || (plainKey(j, "x_offset") && plainKey(j, "y_offset")));
}

// {"fx": .., "fy": .., "cx": .., "cy": ..} or with x_offset / y_offset for the principal point,
// optional "width" / "height" (null allowed); the keys may start with '_' as in autolab's .intr.
IntrinsicsFile readPlainJson(const nlohmann::json& j, const std::string& path) {
  const bool offsets = !(plainKey(j, "cx") && plainKey(j, "cy"));
  auto number = [&](const std::string& key) {
    const nlohmann::json* v = plainKey(j, key);
    if (!v->is_number()) throw BadInputError(path, "\"" + key + "\" is not a number");
    const double x = v->get<double>();
    if (!std::isfinite(x)) throw BadInputError(path, "\"" + key + "\" is not finite");
    return x;
  };
  auto size = [&](const std::string& key) {
    const nlohmann::json* v = plainKey(j, key);
    if (!v || v->is_null()) return 0;
    if (!v->is_number_integer() || v->get<long>() < 1 || v->get<long>() > (1 << 16))
      throw BadInputError(path, "\"" + key + "\" is not an image size in pixels");
    return v->get<int>();
  };
  const int w = size("width"), h = size("height");
  if ((w == 0) != (h == 0)) throw BadInputError(path, "gives only one of \"width\" and \"height\"");
  const double fx = number("fx"), fy = number("fy");
  const double cx = number(offsets ? "x_offset" : "cx"), cy = number(offsets ? "y_offset" : "cy");
  if (!(fx > 0) || !(fy > 0)) throw BadInputError(path, "focal lengths must be positive");
  IntrinsicsFile out;
  out.depth = CameraModel("tof", w, h, {fx, fy, cx, cy});
  const bool underscore = j.contains("_fx");
  out.description = underscore ? "autolab perception intrinsics (_fx, _fy, _cx, _cy)"
                    : offsets  ? "JSON intrinsics (fx, fy, x_offset, y_offset)"
                               : "JSON intrinsics (fx, fy, cx, cy)";
  return out;
}

// A flat YAML file of "key: number" lines with fx, fy, cx, cy (ClearGrasp's camera_intrinsics.yaml,
// many ROS-free tools): read into the plain JSON form; xres / yres or width / height size it.
std::optional<nlohmann::json> plainYaml(const std::string& text) {
  static const std::regex line(R"(^\s*([A-Za-z_]+)\s*:\s*([-+0-9.eE]+)\s*(#.*)?$)");
  nlohmann::json j = nlohmann::json::object();
  std::istringstream in(text);
  std::string l;
  std::smatch m;
  while (std::getline(in, l)) {
    if (!l.empty() && l.back() == '\r') l.pop_back();
    if (!std::regex_match(l, m, line)) continue;
    std::string key = m[1];
    if (key == "xres" || key == "image_width") key = "width";
    if (key == "yres" || key == "image_height") key = "height";
    const double v = std::strtod(m[2].str().c_str(), nullptr);
    if (key == "width" || key == "height")
      j[key] = static_cast<long>(std::llround(v));
    else
      j[key] = v;
  }
  if (!isPlainIntrinsics(j)) return std::nullopt;
  return j;
}

double xmlNumber(const std::string& block, const std::string& tag, const std::string& path) {
  const std::regex re("<" + tag + ">\\s*([-+0-9.eE]+)\\s*</" + tag + ">");
  std::smatch m;
  if (!std::regex_search(block, m, re)) throw BadInputError(path, "no <" + tag + "> in the intrinsics XML");
  return std::stod(m[1]);
}

IntrinsicsFile readPclXml(const std::string& text, const std::string& path, int dw, int dh) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex("<depth>([\\s\\S]*?)</depth>")))
    throw BadInputError(path, "PCL grabber XML has no <depth> block");
  const std::string depth = m[1];
  IntrinsicsFile out;
  out.depth = CameraModel("tof", dw, dh,
                          {xmlNumber(depth, "focal_length_x", path), xmlNumber(depth, "focal_length_y", path),
                           xmlNumber(depth, "principal_point_x", path), xmlNumber(depth, "principal_point_y", path)});
  if (depth.find("z_multiplication_factor") != std::string::npos)
    out.metresPerUnit = xmlNumber(depth, "z_multiplication_factor", path);
  out.description = "PCL grabber intrinsics XML";
  return out;
}

IntrinsicsFile readMatrixText(const std::string& text, const std::string& path, int dw, int dh) {
  std::istringstream s(text);
  std::vector<double> v;
  double x;
  while (s >> x) v.push_back(x);
  if (v.size() != 9 || v[1] != 0 || v[3] != 0 || v[6] != 0 || v[7] != 0 || v[8] != 1)
    throw UnsupportedFormatError(path, "not a recognised intrinsics file (Open3D JSON, Azure Kinect calibration.json, "
                                       "PCL grabber XML, ToF Workbench calibration.json or a 3x3 K matrix as text)");
  IntrinsicsFile out;
  out.depth = CameraModel("tof", dw, dh, {v[0], v[4], v[2], v[5]});
  out.description = "3x3 camera matrix";
  return out;
}

}  // namespace

Intrinsics azureModeIntrinsics(double cx, double cy, double fx, double fy, int width, int height, bool depthCamera) {
  const AzureMode* m = findMode(width, height, depthCamera);
  if (!m) throw InvalidArgumentError(sizeText(width, height) + " is not an Azure Kinect camera mode");
  // Normalised, 0-cornered parameters: scale to the binned size, shift by the crop and by half
  // a pixel to OpenCV's centre-of-pixel convention.
  return {fx * m->binnedW, fy * m->binnedH, cx * m->binnedW - m->cropX - 0.5, cy * m->binnedH - m->cropY - 0.5};
}

IntrinsicsFile readAzureCalibration(const std::string& json, const std::string& where, int dw, int dh, int cw, int ch) try {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json);
  } catch (const nlohmann::json::exception& e) {
    throw BadInputError(where, std::string("the calibration is not valid JSON: ") + e.what());
  }
  if (!j.contains("CalibrationInformation")) throw BadInputError(where, "the calibration has no CalibrationInformation");
  return readAzure(j, where, dw, dh, cw, ch);
} catch (const nlohmann::json::exception& e) {
  serial::throwJsonContentError(where, e);
}

IntrinsicsFile readIntrinsicsFile(const std::string& path, int dw, int dh, int cw, int ch) try {
  const std::string text = serial::readFileBytes(path);
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '{') {
    const nlohmann::json j = serial::readJsonFile(path);
    if (j.contains("CalibrationInformation")) return readAzure(j, path, dw, dh, cw, ch);
    if (j.contains("intrinsic_matrix")) return readOpen3d(j, path);
    if (isPlainIntrinsics(j)) return readPlainJson(j, path);
    if (j.value("format", std::string()) == "tofworkbench.rig") {
      const Rig rig = readRig(path);
      IntrinsicsFile out;
      out.depth = rig.tof;
      if (!rig.colour.empty()) out.colour = rig.colour[0];
      out.description = "ToF Workbench calibration";
      return out;
    }
    throw UnsupportedFormatError(path,
                                 "a JSON file, but neither Open3D intrinsics, an Azure Kinect calibration, a "
                                 "ToF Workbench calibration nor fx, fy, cx, cy (or x_offset, y_offset) keys");
  }
  if (text.find("<depth>") != std::string::npos) return readPclXml(text, path, dw, dh);
  if (const auto yaml = plainYaml(text)) {
    IntrinsicsFile out = readPlainJson(*yaml, path);
    out.description = "YAML intrinsics (fx, fy, cx, cy)";
    return out;
  }
  return readMatrixText(text, path, dw, dh);
} catch (const nlohmann::json::exception& e) {
  serial::throwJsonContentError(path, e);
}

}  // namespace tof::importers
