// tofcli calibrate: the rig from a checkerboard recording, or one camera or a stereo pair from
// image files.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <opencv2/core/mat.hpp>

#include "app/tofcli/cli_common.h"
#include "core/calib/calibration.h"
#include "core/calib/calibration_report.h"
#include "core/calib/image_sets.h"
#include "core/error/errors.h"
#include "core/io/image_io.h"
#include "core/io/recording.h"

namespace fs = std::filesystem;

namespace tofcli {
namespace {

struct Options {
  std::string recording, out, exportDir, report, board = "9x6", model = "5";
  std::vector<std::string> images;
  double squareMm = 40;
  bool fixPrincipalPoint = false, fixAspect = false, zeroTangent = false, keepOutliers = false, noJoint = false,
       classic = false, oneCamera = false, quiet = false;
  int threads = 0;
};

tof::calib::IntrinsicsOptions intrinsicsOptions(const Options& o) {
  tof::calib::IntrinsicsOptions io;
  io.model = o.model == "rational" ? tof::calib::DistortionModel::Rational : tof::calib::DistortionModel::FiveCoefficient;
  io.fixPrincipalPoint = o.fixPrincipalPoint;
  io.fixAspectRatio = o.fixAspect;
  io.zeroTangential = o.zeroTangent;
  io.rejectOutliers = !o.keepOutliers;
  io.jointRefinement = !o.noJoint;
  return io;
}

void exportCameras(const tof::Rig& rig, const std::string& dir) {
  if (dir.empty()) return;
  const int n = tof::calib::exportCameraYaml(rig, dir);
  std::printf("exported OpenCV and ROS camera_info YAML of %d cameras to %s\n", n, dir.c_str());
}

/// A rig calibrated (from a recording or a stereo pair): its summary, then the report, the
/// cameras' YAML and the rig JSON. Everything is computed before anything is written; each file
/// is written atomically.
void writeRigCalibration(const tof::calib::RigCalibration& c, const tof::calib::CheckerboardSpec& spec, const Options& o) {
  std::printf("%s", tof::calib::summariseCalibration(c).c_str());
  if (!o.report.empty()) tof::calib::writeCalibrationReport(c, spec, o.report);
  exportCameras(c.rig, o.exportDir);
  tof::writeRig(c.rig, o.out);
  std::printf("wrote the rig to %s\n", o.out.c_str());
}

void calibrateRecording(const Options& o) {
  const auto spec = parseBoard(o.board, o.squareMm);
  tof::JobControl job;
  job.progress = stderrProgress(o.quiet);
  writeRigCalibration(tof::calib::calibrateRig(o.recording, spec, intrinsicsOptions(o), job), spec, o);
}

/// Two cameras' images of the same boards, split and paired as the workbench's Calibrate from
/// Images does (core/calib/image_sets.h): the first camera by name is the reference, the other
/// gets its pose; written as a rig JSON.
void calibrateImagePair(const Options& o, const std::vector<std::vector<std::string>>& cameras) {
  const auto spec = parseBoard(o.board, o.squareMm);
  tof::JobControl job;
  job.progress = stderrProgress(o.quiet);
  std::printf("stereo pair: %zu views of %s and %s\n", cameras[0].size(), tof::calib::cameraOfImage(cameras[0][0]).c_str(),
              tof::calib::cameraOfImage(cameras[1][0]).c_str());
  const tof::calib::RigDetections d = tof::calib::detectBoardsInImages(cameras, spec, job);
  for (size_t c = 0; c < d.cameras.size(); ++c)
    for (size_t v = 0; v < d.cameras[c].size(); ++v)
      if (!d.cameras[c][v].found)
        std::printf("%s: %s\n", fs::path(cameras[c][v]).filename().string().c_str(), d.cameras[c][v].failure.c_str());
  writeRigCalibration(tof::calib::calibrateFromDetections(d, spec, intrinsicsOptions(o), {}, job), spec, o);
}

void calibrateImages(const Options& o) {
  const auto spec = parseBoard(o.board, o.squareMm);
  tof::calib::DetectionOptions det;
  det.sectorBased = !o.classic;
  std::vector<tof::calib::BoardDetection> views;
  std::vector<std::string> names;
  for (const auto& f : o.images) {
    const cv::Mat img = tof::io::readImageChecked(f, {0, 0, -1, "calibration"});
    views.push_back(tof::calib::detectCheckerboard(img, spec, det));
    names.push_back(fs::path(f).filename().string());
    if (!views.back().found) std::printf("%s: %s\n", names.back().c_str(), views.back().failure.c_str());
  }
  tof::calib::IntrinsicsResult r = tof::calib::calibrateIntrinsics("camera", views, names, spec, intrinsicsOptions(o));
  std::vector<bool> excluded;
  for (const auto& v : r.views) excluded.push_back(v.outlier && !o.keepOutliers);
  for (const auto& v : r.views)
    std::printf("  %-16s %s%s\n", v.name.c_str(), v.used ? (std::to_string(v.rmsError).substr(0, 5) + " px").c_str() : "not found",
                v.outlier ? "  OUTLIER" : "");
  const bool reject = std::find(excluded.begin(), excluded.end(), true) != excluded.end();
  if (reject) r = tof::calib::calibrateIntrinsics("camera", views, names, spec, intrinsicsOptions(o), excluded);
  const auto& k = r.camera.intrinsics();
  std::printf("camera %dx%d: fx %.3f fy %.3f cx %.3f cy %.3f, RMS %.4f px%s\n", r.camera.width(), r.camera.height(), k.fx,
              k.fy, k.cx, k.cy, r.rmsError, reject ? " (outliers left out)" : "");
  if (fs::path(o.out).extension() == ".json") {
    tof::Rig rig;
    rig.name = "camera from " + std::to_string(views.size()) + " images";
    rig.tof = r.camera;
    tof::writeRig(rig, o.out);
  } else {
    tof::calib::writeOpenCvYaml(r.camera, o.out);
  }
  std::printf("wrote %s\n", o.out.c_str());
}

}  // namespace

void registerApplyRig(CLI::App& app) {
  auto rigFile = std::make_shared<std::string>();
  auto recordings = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand("apply-rig", "Use a calibrated rig for recordings of the same rig (the previous "
                                                  "calibration is kept as calibration.previous.json)");
  cmd->add_option("rig", *rigFile, "rig JSON written by tofcli calibrate or the workbench")->required();
  cmd->add_option("recordings", *recordings, "recording folders")->required();
  cmd->callback([rigFile, recordings] {
    const tof::Rig rig = tof::readRig(*rigFile);
    for (const auto& r : *recordings) tof::io::applyRigToRecording(rig, r);  // each checked: matching cameras
    std::printf("%zu recording(s) now use %s\n", recordings->size(), rigFile->c_str());
  });
}

void registerCalibrate(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("calibrate", "Calibrate the rig from a checkerboard recording, or one camera or a stereo pair from images");
  cmd->footer(
      "With a recording: every camera's intrinsics (the ToF camera from its amplitude images), each colour\n"
      "camera's pose relative to the ToF camera, then a joint refinement of all of them; writes the rig JSON.\n"
      "With --images: one camera's intrinsics; writes OpenCV YAML (or a rig JSON if -o ends in .json).\n"
      "Images of two cameras (two names with as many files each: left01.jpg ... right01.jpg ...) are a\n"
      "stereo pair, views paired in natural order: both intrinsics, the second camera's pose relative to\n"
      "the first (by name), a joint refinement; writes the rig JSON (-o must end in .json).\n"
      "Outlier views (error over 3x the median view's) are flagged and left out unless --keep-outliers.\n"
      "Nothing is written unless calibration succeeds; an existing output file is replaced atomically.");
  cmd->add_option("recording", o->recording, "Checkerboard recording folder (format v1)");
  cmd->add_option("--images", o->images, "Calibrate one camera, or a stereo pair, from these image files instead");
  cmd->add_flag("--one-camera", o->oneCamera, "Treat all --images as one camera's, even when their names make a pair");
  cmd->add_option("-o,--out", o->out, "Rig JSON (recording, stereo pair) or OpenCV YAML / rig JSON (one camera's --images) to write")->required();
  cmd->add_option("--board", o->board, "Inner corners, COLSxROWS")->capture_default_str();
  cmd->add_option("--square", o->squareMm, "Square size in mm")->check(CLI::Range(1.0, 500.0))->capture_default_str();
  cmd->add_option("--model", o->model, "Distortion model: 5 (k1 k2 p1 p2 k3) or rational (8 coefficients)")
      ->check(CLI::IsMember({"5", "rational"}))
      ->capture_default_str();
  cmd->add_flag("--fix-principal-point", o->fixPrincipalPoint, "Keep the principal point at the image centre");
  cmd->add_flag("--fix-aspect", o->fixAspect, "Force fx = fy");
  cmd->add_flag("--zero-tangential", o->zeroTangent, "Force p1 = p2 = 0");
  cmd->add_flag("--keep-outliers", o->keepOutliers, "Flag outlier views but keep them in the calibration");
  cmd->add_flag("--no-joint", o->noJoint, "Skip the joint refinement of all cameras (recording or stereo pair)");
  cmd->add_flag("--classic", o->classic, "Use only OpenCV's classic detector (one camera's --images; as OpenCV's sample does)");
  cmd->add_option("--export-dir", o->exportDir, "Also write OpenCV and ROS camera_info YAML per camera here (recording or stereo pair)");
  cmd->add_option("--report", o->report, "Write the full evidence (per-view and per-corner errors ...) as JSON (recording or stereo pair)");
  cmd->add_flag("-q,--quiet", o->quiet, "No progress on stderr");
  addThreadsOption(cmd, o->threads);
  cmd->callback([o] {
    ThreadLimit limit(o->threads);
    // Output folders first, so a typo fails now and not after minutes of calibration.
    for (const std::string& f : {o->out, o->report})
      if (!f.empty() && !fs::path(f).parent_path().empty()) fs::create_directories(fs::path(f).parent_path());
    if (o->recording.empty() == o->images.empty())
      throw tof::InvalidArgumentError("give either a recording folder or --images, not both or neither");
    if (o->images.empty()) return calibrateRecording(*o);
    const auto cameras = o->oneCamera ? std::vector<std::vector<std::string>>{} : tof::calib::splitImagesByCamera(o->images);
    if (cameras.size() != 2) return calibrateImages(*o);  // one camera: the files in the order given
    if (fs::path(o->out).extension() != ".json")
      throw tof::InvalidArgumentError("the images are a stereo pair (" + tof::calib::cameraOfImage(cameras[0][0]) + ", " +
                                      tof::calib::cameraOfImage(cameras[1][0]) +
                                      "), written as a rig: give -o NAME.json (--export-dir also writes each camera's "
                                      "OpenCV YAML), or --one-camera");
    if (o->classic) throw tof::InvalidArgumentError("--classic applies to one camera's images, not to a stereo pair");
    calibrateImagePair(*o, cameras);
  });
}

}  // namespace tofcli
