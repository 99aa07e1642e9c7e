// Organized PCD clouds (XYZ, XYZRGB(A), XYZI), one file or a folder of them (PCL's grabbers name
// them by time): the depth image is the cloud's z, the intrinsics the pinhole camera that
// projects its points onto their grid positions.
#include <filesystem>
#include <sstream>

#include "core/error/errors.h"
#include "core/importers/detail/file_layout.h"
#include "core/importers/detail/pcd_frames.h"
#include "core/importers/frame_pairing.h"
#include "core/importers/image_frames.h"
#include "core/importers/known_calibrations.h"

namespace fs = std::filesystem;

namespace tof::importers {

namespace {

class PcdFormat final : public FormatImporter {
 public:
  std::string id() const override { return "pcd"; }
  std::string description() const override {
    return "organized PCD clouds (XYZ, XYZRGB(A), XYZI) through PCL: depth image and intrinsics from the cloud";
  }
  Evidence evidence() const override { return Evidence::OwnFileType; }
  bool detect(const std::string& source) const override {
    if (fs::is_regular_file(source)) return fs::path(source).extension() == ".pcd";
    return hasFiles(source, "*.pcd");
  }

  void planFrames(ImportPlan& plan, ImportContext& context) const override {
    std::vector<std::string> clouds;
    if (fs::is_regular_file(context.source)) {
      clouds.push_back(context.source);
    } else {
      const auto files = matchFiles(context.folder, "*.pcd");
      for (const auto& k : sortedKeys(files)) clouds.push_back(files.at(k));
    }
    if (clouds.empty()) throw BadInputError(context.source, "no .pcd files here");
    bool named = true;
    for (const auto& c : clouds) named = named && timestampFromName(fs::path(c).stem().string()).has_value();
    for (size_t i = 0; i < clouds.size(); ++i) {
      ImportFrameSource f;
      f.key = fs::path(clouds[i]).stem().string();
      f.cloud = clouds[i];
      f.tofTimestampNs = f.colourTimestampNs =
          named ? *timestampFromName(f.key) : secondsToNs(static_cast<double>(i) / context.options.framesPerSecond);
      plan.frames.push_back(std::move(f));
    }
  }

  void planCameras(ImportPlan& plan, ImportContext& context) const override {
    const ImportOptions& opt = context.options;
    const ImportFrameSource& first = plan.frames.front();
    const auto header = checkPcd(first.cloud);
    io::checkFrameSizeBound(first.cloud, header.width, header.height, false, "the organized cloud's");
    const PcdFrame pf = loadPcdFrame(first.cloud);
    const int w = pf.depth.cols, h = pf.depth.rows;
    const int cw = pf.colour.empty() ? 0 : w, ch = pf.colour.empty() ? 0 : h;
    plan.info.hasAmplitude = !pf.amplitude.empty();
    double rms = 0;
    const Intrinsics k = fitPinhole(pf.points, rms);
    const CameraModel fitted("tof", w, h, k);
    std::ostringstream s;
    s.precision(4);
    s << rms;
    plan.setIntrinsicsSource(Text("recovered from the organized cloud (least squares, %1 px RMS)", {Text::verbatim(s.str())}));
    if (rms > 0.5)
      plan.note(Text("the cloud's points do not project onto their grid positions like a pinhole camera (%1 px RMS): "
                     "depth and intrinsics are approximate",
                     {Text::verbatim(std::to_string(rms))}));
    for (const auto& f : plan.frames) {
      const auto hf = checkPcd(f.cloud);
      if (hf.width != header.width || hf.height != header.height)
        throw BadInputError(f.cloud, "is " + std::to_string(hf.width) + "x" + std::to_string(hf.height) + ", the first cloud " +
                                         std::to_string(header.width) + "x" + std::to_string(header.height) +
                                         ": mismatched sizes within one recording");
    }
    std::optional<double> fileScale;
    plan.info.rig.tof = fitted;
    if (cw > 0) plan.info.rig.colour = {ColourCamera{CameraModel("colour", cw, ch, fitted.intrinsics()), Eigen::Isometry3d::Identity()}};
    plan.info.rig.name = plan.info.name;
    if (opt.intrinsics || !opt.intrinsicsFile.empty()) planRig(plan, context, w, h, cw, ch, {}, fileScale);
    plan.info.rig.validate(plan.source);
    if (fileScale && plan.depth.coding == DepthCoding::Linear) plan.depth.metresPerUnit = *fileScale;
    if (opt.radialDistance)
      throw InvalidArgumentError("radial distance applies to depth images; a cloud's z is already depth");
  }

  io::Frame loadFrame(const ImportPlan& plan, int i) const override {
    const ImportFrameSource& s = plan.frames[static_cast<size_t>(i)];
    io::Frame f;
    f.tofTimestampNs = s.tofTimestampNs;
    PcdFrame pf = loadPcdFrame(s.cloud);
    checkOnDepthGrid(plan, pf.depth, s.cloud, "the cloud");
    f.depth = pf.depth;
    if (plan.info.hasAmplitude) {
      if (pf.amplitude.empty()) throw BadInputError(s.cloud, "has no intensity field, the first cloud had one");
      f.amplitude = pf.amplitude;
    }
    if (!plan.info.rig.colour.empty()) {
      if (pf.colour.empty()) throw BadInputError(s.cloud, "has no rgb field, the first cloud had one");
      f.colour.push_back(pf.colour);
      f.colourTimestampNs.push_back(s.colourTimestampNs);
    }
    return f;
  }
};

}  // namespace

const FormatImporter& pcdFormat() {
  static const PcdFormat format;
  return format;
}

}  // namespace tof::importers
