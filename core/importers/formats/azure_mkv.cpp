// Azure Kinect recordings (.mkv from k4arecorder): one frame per depth image, its IR image as the
// amplitude, the colour image nearest in time; the cameras from the file's calibration.json
// attachment (or the options).
#include <filesystem>

#include "core/error/errors.h"
#include "core/importers/detail/azure_mkv.h"
#include "core/importers/detail/intrinsics_files.h"
#include "core/importers/image_frames.h"

namespace fs = std::filesystem;

namespace tof::importers {

namespace {

class AzureMkvFormat final : public FormatImporter {
 public:
  std::string id() const override { return "azure-mkv"; }
  std::string description() const override {
    return "Azure Kinect recording (.mkv from k4arecorder): depth, IR and colour tracks, the factory calibration inside";
  }
  Evidence evidence() const override { return Evidence::OwnFileType; }
  bool detect(const std::string& source) const override {
    return fs::is_regular_file(source) && fs::path(source).extension() == ".mkv";
  }

  // The cameras come with the frames: whether the calibration has a colour camera decides
  // which captures are complete frames, and the file is scanned once.
  void planFrames(ImportPlan& plan, ImportContext& context) const override {
    const ImportOptions& opt = context.options;
    const std::string& file = plan.source;
    if (!fs::is_regular_file(file)) throw BadInputError(file, "an Azure Kinect recording is one .mkv file; this is a folder");
    const MkvLayout l = scanAzureMkv(file);
    const int cw = l.hasColour ? l.colourWidth : 0, ch = l.hasColour ? l.colourHeight : 0;  // within the frame bounds (scanAzureMkv)
    IntrinsicsFile cams;
    if (!opt.intrinsicsFile.empty()) {
      cams = readIntrinsicsFile(opt.intrinsicsFile, l.depthWidth, l.depthHeight, cw, ch);
      plan.setIntrinsicsSource(Text("%1, from %2", {cams.text(), Text::verbatim(opt.intrinsicsFile)}));
    } else if (!l.calibrationJson.empty()) {
      try {
        cams = readAzureCalibration(l.calibrationJson, file + " (calibration.json attachment)", l.depthWidth,
                                    l.depthHeight, cw, ch);
        plan.setIntrinsicsSource(Text("%1, from the recording's calibration.json attachment", {cams.text()}));
      } catch (const BadInputError& e) {
        // A damaged attachment stops the import only when nothing else gives the depth camera;
        // the colour camera is known from the attachment alone, so its track is left out.
        if (!opt.intrinsics) throw;
        plan.note(Text("the calibration.json attachment cannot be read (%1): the depth camera is the one given",
                       {Text::verbatim(e.what())}));
      }
    } else if (!opt.intrinsics) {
      throw BadInputError(file, "has no calibration.json attachment; give the cameras (tofcli import --intrinsics FILE or --fx-fy-cx-cy)");
    }
    if (opt.intrinsics) {
      cams.depth = CameraModel("tof", l.depthWidth, l.depthHeight, *opt.intrinsics);
      plan.setIntrinsicsSource("given by the user");
    }
    if (!cams.depth) throw BadInputError(file, "the calibration describes no depth camera");
    plan.info.rig.name = plan.info.name;
    plan.info.rig.tof = *cams.depth;
    plan.info.rig.colour.clear();
    if (l.hasColour) {
      if (!cams.colour)
        plan.note("the calibration has no colour camera: the colour track is left out");
      else
        plan.info.rig.colour = {*cams.colour};
    }
    plan.info.rig.validate(file);
    plan.colourRegisteredToDepth = false;
    plan.info.hasAmplitude = l.hasIr;
    plan.depth = {DepthCoding::Linear, opt.depthScale ? *opt.depthScale : 0.001};
    int withoutColour = 0;
    for (size_t i = 0; i < l.captures.size(); ++i) {
      const MkvCapture& c = l.captures[i];
      if (!plan.info.rig.colour.empty() && c.colourNs < 0) {
        ++withoutColour;  // a frame of a recording with colour needs its colour image
        continue;
      }
      ImportFrameSource f;
      f.key = std::to_string(i);
      f.depth = file;
      f.tofTimestampNs = c.depthNs;
      f.colourTimestampNs = c.colourNs < 0 ? c.depthNs : c.colourNs;
      plan.frames.push_back(std::move(f));
    }
    if (withoutColour > 0)
      plan.note(Text("%1 depth images have no colour image within half a frame and are left out", {Text::verbatim(std::to_string(withoutColour))}));
    if (l.unpairedColour > 0)
      plan.note(Text("%1 colour images have no depth image near them", {Text::verbatim(std::to_string(l.unpairedColour))}));
    if (plan.frames.empty()) throw BadInputError(file, "no complete frames to import (see the notes)");
  }

  void planCameras(ImportPlan&, ImportContext&) const override {}  // planned with the frames

  io::Frame loadFrame(const ImportPlan& plan, int i) const override {
    const ImportFrameSource& s = plan.frames[static_cast<size_t>(i)];
    io::Frame f;
    f.tofTimestampNs = s.tofTimestampNs;
    const bool colour = !plan.info.rig.colour.empty();
    const MkvImages m = readAzureMkvCapture(s.depth, {s.tofTimestampNs, colour ? s.colourTimestampNs : -1});
    checkOnDepthGrid(plan, m.depth, s.depth, "depth image");
    f.depth = decodeDepth(m.depth, plan.depth);
    if (plan.info.hasAmplitude) f.amplitude = m.ir;
    if (colour) {
      const CameraModel& cam = plan.info.rig.colour[0].camera;
      if (m.colour.cols != cam.width() || m.colour.rows != cam.height())
        throw BadInputError(s.depth, "the colour image at " + std::to_string(static_cast<double>(s.colourTimestampNs) * 1e-9) +
                                         " s is " + std::to_string(m.colour.cols) + "x" + std::to_string(m.colour.rows) +
                                         ", the recording's colour camera " + std::to_string(cam.width()) + "x" +
                                         std::to_string(cam.height()));
      f.colour.push_back(m.colour);
      f.colourTimestampNs.push_back(s.colourTimestampNs);
    }
    return f;
  }
};

}  // namespace

const FormatImporter& azureMkvFormat() {
  static const AzureMkvFormat format;
  return format;
}

}  // namespace tof::importers
