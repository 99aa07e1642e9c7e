#include "core/importers/known_calibrations.h"

#include <filesystem>
#include <sstream>
#include <vector>

#include "core/error/errors.h"
#include "core/importers/detail/file_layout.h"
#include "core/importers/detail/intrinsics_files.h"
#include "core/importers/detail/mat_v5.h"
#include "core/serial/json_file.h"

namespace fs = std::filesystem;

namespace tof::importers {

namespace {

CameraModel defaultCamera(int w, int h, ImportPlan& plan) {
  // PrimeSense / Kinect v1 defaults at 640x480 (Open3D's camera_primesense.json), scaled.
  const double s = w / 640.0;
  plan.setIntrinsicsSource("assumed: PrimeSense defaults (fx = fy = 525 px at 640x480, centred); the source has "
                           "no intrinsics (give the sensor's intrinsics)");
  plan.note("no intrinsics in the source: assuming PrimeSense defaults; give your sensor's intrinsics");
  return CameraModel("tof", w, h, {525.0 * s, 525.0 * s, (w - 1) / 2.0, (h - 1) / 2.0});
}

// `image`: the first frame's image of that camera, named in the message.
CameraModel sized(const CameraModel& c, int w, int h, const std::string& file, const std::string& image) {
  if (c.width() == w && c.height() == h) return c;
  if (c.width() != 0 && (c.width() != w || c.height() != h))
    throw BadInputError(file, "the intrinsics are for " + std::to_string(c.width()) + "x" + std::to_string(c.height()) +
                                  " images, the depth images are " + std::to_string(w) + "x" + std::to_string(h) + " (" +
                                  image + "): intrinsics of another camera or mode (give the sensor's intrinsics for " +
                                  "this resolution)");
  return CameraModel(c.name(), w, h, c.intrinsics(), c.distortion());
}

// YCB-Video's <key>-meta.mat: depth = value / factor_depth metres, and the camera matrix.
struct YcbMeta {
  double factorDepth = 0;
  Intrinsics k;
};

YcbMeta readYcbMeta(const std::string& path) {
  const auto arrays = readMatArrays(path, {"factor_depth", "intrinsic_matrix"});
  const auto factor = arrays.find("factor_depth"), k = arrays.find("intrinsic_matrix");
  if (factor == arrays.end()) throw BadInputError(path, "has no factor_depth (YCB-Video's depth scale)");
  if (k == arrays.end()) throw BadInputError(path, "has no intrinsic_matrix (YCB-Video's camera matrix)");
  if (factor->second.values.size() != 1 || !(factor->second.values[0] > 0) || !std::isfinite(factor->second.values[0]))
    throw BadInputError(path, "factor_depth must be one positive number");
  const MatArray& K = k->second;
  if (K.dims.size() != 2 || K.rows() != 3 || K.cols() != 3) throw BadInputError(path, "intrinsic_matrix must be 3x3");
  if (K.at(1, 0) != 0 || K.at(2, 0) != 0 || K.at(2, 1) != 0 || K.at(2, 2) != 1 || !(K.at(0, 0) > 0) ||
      !(K.at(1, 1) > 0))
    throw BadInputError(path, "intrinsic_matrix is not a camera matrix [fx 0 cx; 0 fy cy; 0 0 1]");
  if (K.at(0, 1) != 0) throw BadInputError(path, "intrinsic_matrix has a skew, which the pinhole camera here has not");
  return {factor->second.values[0], {K.at(0, 0), K.at(1, 1), K.at(0, 2), K.at(1, 2)}};
}

// autolab perception's <camera>.intr (Dex-Net's PhoXi and Kinect v2 folders) beside the frames:
// the only one, or the only one made for the depth images' size. Files of that name that are not
// autolab's JSON are not intrinsics for us and are passed over.
std::string intrFileFor(const std::string& folder, int w, int h) {
  std::vector<std::pair<std::string, nlohmann::json>> intr;
  for (const auto& [k, path] : matchFiles(folder, "*.intr")) {
    try {
      nlohmann::json j = serial::readJsonFile(path);
      if (j.is_object() && j.contains("_fx")) intr.emplace_back(path, std::move(j));
    } catch (const BadInputError&) {
    }
  }
  if (intr.size() == 1) return intr.front().first;
  std::string found;
  for (const auto& [path, json] : intr) {
    const nlohmann::json& j = json;  // a lambda may not capture a structured binding before C++20 (clang)
    const auto size = [&](const char* key) {
      return j.contains(key) && j[key].is_number_integer() ? j[key].get<int>() : 0;
    };
    if (size("_width") == w && size("_height") == h) {
      if (!found.empty()) return {};  // two for this size: the user says which
      found = path;
    }
  }
  return found;
}

// A calibration file beside the frames (or the recording's folder), "" if there is none.
std::string calibrationFileFor(const ImportPlan& plan, const std::string& folder, int w, int h) {
  std::vector<fs::path> candidates = {
      fs::path(folder) / "calibration.json", fs::path(folder).parent_path() / "calibration.json",
      fs::path(folder) / "intrinsics.txt", fs::path(folder) / "camera_intrinsics.json",
      fs::path(folder) / "intrinsics.json", fs::path(folder) / "camera_intrinsics.yaml"};
  // Frames found one folder down (ClearGrasp's d435/) keep their camera file beside them.
  const fs::path frameDir = plan.frames.empty() ? fs::path(folder) : fs::path(plan.frames.front().depth).parent_path();
  if (frameDir.lexically_normal() != fs::path(folder).lexically_normal())
    for (const char* name : {"camera_intrinsics.yaml", "camera_intrinsics.json", "intrinsics.json", "intrinsics.txt"})
      candidates.push_back(frameDir / name);
  for (const auto& c : candidates)
    // A calibration.json counts if it is a sensor's or ours, not any JSON of that name.
    if (fs::is_regular_file(c) && (c.filename() != "calibration.json" || fileContains(c.string(), "CalibrationInformation") ||
                                   fileContains(c.string(), "tofworkbench.rig")))
      return c.string();
  return intrFileFor(folder, w, h);
}

// One recording, one depth scale and one camera: every frame's meta.mat must agree.
void useYcbMeta(ImportPlan& plan, const std::string& meta, int w, int h, std::optional<CameraModel>& depth,
                std::optional<double>& fileScale) {
  const YcbMeta m = readYcbMeta(meta);
  fileScale = 1.0 / m.factorDepth;
  depth = CameraModel("tof", w, h, m.k);
  plan.setIntrinsicsSource(Text("YCB-Video intrinsic_matrix (%1)", {Text::verbatim(meta)}));
  for (const auto& f : plan.frames) {
    if (f.meta == meta) continue;
    const YcbMeta o = readYcbMeta(f.meta);
    if (o.factorDepth != m.factorDepth)
      throw BadInputError(f.meta, "factor_depth " + std::to_string(o.factorDepth) + " differs from " +
                                      std::to_string(m.factorDepth) + " in " + meta +
                                      ": a recording has one depth scale");
    if (o.k.fx != m.k.fx || o.k.fy != m.k.fy || o.k.cx != m.k.cx || o.k.cy != m.k.cy)
      throw BadInputError(f.meta, "intrinsic_matrix differs from the one in " + meta +
                                      ": a recording has one camera (import each camera's frames separately)");
  }
  std::ostringstream factor;
  factor << m.factorDepth;
  plan.note(Text("YCB-Video frames: depth = value / factor_depth (%1) and the camera from the %2 -meta.mat files (all agree)",
                 {Text::verbatim(factor.str()), Text::verbatim(std::to_string(plan.frames.size()))}));
}

}  // namespace

void planRig(ImportPlan& plan, const ImportContext& context, int w, int h, int cw, int ch, const KnownCameras& known,
             std::optional<double>& fileScale) {
  const ImportOptions& opt = context.options;
  // 1. what the format's own files say
  std::string file = opt.intrinsicsFile;
  const std::string meta = plan.frames.empty() ? std::string() : plan.frames.front().meta;
  if (file.empty() && meta.empty()) file = calibrationFileFor(plan, context.folder, w, h);
  std::optional<CameraModel> depth = known.depth;
  std::optional<ColourCamera> colour = known.colour;
  if (!meta.empty()) useYcbMeta(plan, meta, w, h, depth, fileScale);
  if (!file.empty()) {
    const auto f = readIntrinsicsFile(file, w, h, cw, ch);
    if (f.depth) depth = sized(*f.depth, w, h, file, plan.frames.empty() ? std::string() : plan.frames.front().depth);
    if (f.colour) colour = f.colour;
    if (f.metresPerUnit) fileScale = f.metresPerUnit;
    plan.setIntrinsicsSource(Text("%1 (%2)", {f.text(), Text::verbatim(file)}));
  }
  if (opt.intrinsics) {
    depth = CameraModel("tof", w, h, *opt.intrinsics);
    plan.setIntrinsicsSource("given by the user");
  }
  if (!depth) depth = defaultCamera(w, h, plan);
  plan.info.rig.tof = CameraModel("tof", w, h, depth->intrinsics(), depth->distortion());
  if (cw > 0) {
    ColourCamera c;
    if (colour) {
      c = *colour;
      c.camera = CameraModel("colour", cw, ch, colour->camera.intrinsics(), colour->camera.distortion());
      if (colour->camera.width() && (colour->camera.width() != cw || colour->camera.height() != ch))
        throw BadInputError(file, "the colour intrinsics are for " + std::to_string(colour->camera.width()) + "x" +
                                      std::to_string(colour->camera.height()) + " images, the colour images are " +
                                      std::to_string(cw) + "x" + std::to_string(ch) + " (" +
                                      (plan.frames.empty() ? std::string() : plan.frames.front().colour) +
                                      "): intrinsics of another camera or mode");
      if (known.calibratedColourIsOwnCamera) plan.colourRegisteredToDepth = false;
    } else {
      // Registered RGB-D: colour on the depth grid, the same camera (scaled if the size differs).
      const Intrinsics k = depth->intrinsics();
      const double sx = static_cast<double>(cw) / w, sy = static_cast<double>(ch) / h;
      c.camera = CameraModel("colour", cw, ch, {k.fx * sx, k.fy * sy, (k.cx + 0.5) * sx - 0.5, (k.cy + 0.5) * sy - 0.5},
                             depth->distortion());
      if (cw != w || ch != h)
        plan.note(Text("colour is %1, depth %2, and there is no colour calibration: assuming both see the same field of view",
                       {Text::verbatim(std::to_string(cw) + "x" + std::to_string(ch)),
                        Text::verbatim(std::to_string(w) + "x" + std::to_string(h))}));
    }
    plan.info.rig.colour = {c};
  }
  plan.info.rig.name = plan.info.name;
  plan.info.rig.validate(plan.source);
}

}  // namespace tof::importers
