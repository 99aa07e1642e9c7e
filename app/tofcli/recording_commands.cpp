// tofcli info / validate / render: look into a recording without the GUI.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/tofcli/cli_common.h"
#include "core/error/errors.h"
#include "core/imaging/colour_map.h"
#include "core/io/image_io.h"
#include "core/io/recording.h"
#include "core/project/project.h"

namespace tofcli {
namespace {

void printCamera(const tof::CameraModel& c) {
  const auto& k = c.intrinsics();
  const auto& d = c.distortion().coeffs;
  std::printf("  %-6s %4dx%-4d fx %.2f fy %.2f cx %.2f cy %.2f  fov %.1f x %.1f deg  k1 %.4f k2 %.4f p1 %.5f p2 %.5f k3 %.4f\n",
              c.name().c_str(), c.width(), c.height(), k.fx, k.fy, k.cx, k.cy, c.horizontalFovDeg(),
              c.verticalFovDeg(), d[0], d[1], d[2], d[3], d[4]);
}

void recordingInfo(const std::string& folder);

void info(const std::string& folder) {
  if (!std::filesystem::exists(tof::project::projectManifestPath(folder))) {
    recordingInfo(folder);
    return;
  }
  const tof::project::Project p = tof::project::loadProject(folder);
  std::printf("project    %s\n", folder.c_str());
  std::printf("name       %s\n", p.name.c_str());
  std::printf("classes   ");
  for (const auto& c : p.classes.classes()) std::printf(" %u:%s", c.id, c.name.c_str());
  std::printf("\n");
  for (const auto& r : p.recordings) {
    std::printf("\n[%s]\n", r.id.c_str());
    recordingInfo(p.recordingPath(r));
  }
}

void recordingInfo(const std::string& folder) {
  const tof::io::RecordingReader r(folder);
  const auto& i = r.info();
  std::printf("recording  %s\n", folder.c_str());
  std::printf("name       %s\n", i.name.c_str());
  if (!i.description.empty()) std::printf("about      %s\n", i.description.c_str());
  std::printf("frames     %d\n", r.frameCount());
  if (r.frameCount() > 0) {
    const double span = (r.indexEntry(r.frameCount() - 1).tofTimestampNs - r.indexEntry(0).tofTimestampNs) * 1e-9;
    std::printf("duration   %.3f s\n", span);
  }
  std::printf("depth      %s\n", i.depthEncoding == tof::io::DepthEncoding::Float32Tiff ? "32-bit float TIFF, metres"
                                                                                    : "16-bit PNG, millimetres");
  std::printf("streams    depth%s%s%s, %zu colour\n", i.hasAmplitude ? ", amplitude" : "", i.hasConfidence ? ", confidence" : "",
              i.hasGroundTruth ? ", ground truth" : "", i.rig.colour.size());
  std::printf("rig        %s\n", i.rig.name.c_str());
  printCamera(i.rig.tof);
  for (const auto& c : i.rig.colour) {
    printCamera(c.camera);
    const Eigen::Vector3d centre = c.colourFromTof.inverse().translation();
    std::printf("         centre in ToF frame (m): %+.4f %+.4f %+.4f\n", centre.x(), centre.y(), centre.z());
  }
  if (!i.classes.empty()) {
    std::printf("classes   ");
    for (const auto& c : i.classes.classes()) std::printf(" %u:%s", c.id, c.name.c_str());
    std::printf("\n");
  }
  if (const std::string w = tof::io::depthRangeWarning(r); !w.empty()) std::printf("warning    %s\n", w.c_str());
}

int validate(const std::string& folder, bool quiet) {
  const tof::io::RecordingReader r(folder, /*checkFrameSizes=*/false);  // every broken frame reported below
  auto progress = stderrProgress(quiet);
  int bad = 0;
  for (int i = 0; i < r.frameCount(); ++i) {
    try {
      (void)r.readFrame(i);
    } catch (const tof::Error& e) {
      std::printf("frame %d: %s\n", i, e.what());
      ++bad;
    }
    if (progress) progress(i + 1, r.frameCount(), "checking frame " + std::to_string(i + 1));
  }
  std::printf("%s: %d of %d frames readable\n", folder.c_str(), r.frameCount() - bad, r.frameCount());
  return bad == 0 ? 0 : 1;
}

void render(const std::string& folder, int frame, const std::string& stream, const std::string& out) {
  const tof::io::RecordingReader r(folder);
  const tof::io::Frame f = r.readFrame(frame);
  cv::Mat img;
  if (stream == "depth") {
    img = tof::imaging::renderDepth(f.depth, tof::imaging::percentileWindow(f.depth));
  } else if (stream == "amplitude") {
    if (f.amplitude.empty()) throw tof::BadInputError(folder, "this recording has no amplitude stream");
    img = tof::imaging::renderGrey(f.amplitude, tof::imaging::percentileWindow(f.amplitude));
  } else if (stream == "ground-truth") {
    if (f.groundTruth.empty()) throw tof::BadInputError(folder, "this recording has no ground truth");
    img = tof::imaging::renderLabels(f.groundTruth, r.info().classes);
  } else {
    const size_t c = stream == "colour1" ? 1 : 0;
    if (c >= f.colour.size()) throw tof::BadInputError(folder, "this recording has no " + stream + " stream");
    img = f.colour[c];
  }
  tof::io::writeImageAtomic(out, img);
  std::printf("wrote %s (%dx%d)\n", out.c_str(), img.cols, img.rows);
}

}  // namespace

void registerRecordingCommands(CLI::App& app) {
  auto folder = std::make_shared<std::string>();
  CLI::App* infoCmd = app.add_subcommand("info", "Print a recording's (or each recording of a project's) frames, streams, rig and classes");
  infoCmd->add_option("folder", *folder, "Recording folder (format v1) or project folder")->required();
  infoCmd->callback([folder] { info(*folder); });

  auto quiet = std::make_shared<bool>(false);
  CLI::App* validateCmd = app.add_subcommand("validate", "Read every frame of a recording and report the broken ones");
  validateCmd->add_option("recording", *folder, "Recording folder (format v1)")->required();
  validateCmd->add_flag("-q,--quiet", *quiet, "No progress on stderr");
  validateCmd->callback([folder, quiet] {
    if (const int rc = validate(*folder, *quiet); rc != 0) throw CLI::RuntimeError(rc);
  });

  struct RenderOptions {
    int frame = 0;
    std::string stream = "depth", out;
  };
  auto ro = std::make_shared<RenderOptions>();
  CLI::App* renderCmd = app.add_subcommand("render", "Write one stream of one frame as a viewable PNG");
  renderCmd->add_option("recording", *folder, "Recording folder (format v1)")->required();
  renderCmd->add_option("-f,--frame", ro->frame, "Frame index")->check(CLI::NonNegativeNumber)->capture_default_str();
  renderCmd->add_option("--stream", ro->stream, "depth, amplitude, colour0, colour1 or ground-truth")
      ->check(CLI::IsMember({"depth", "amplitude", "colour0", "colour1", "ground-truth"}))
      ->capture_default_str();
  renderCmd->add_option("-o,--out", ro->out, "PNG file to write")->required();
  renderCmd->callback([folder, ro] { render(*folder, ro->frame, ro->stream, ro->out); });
}

}  // namespace tofcli
