// TUM RGB-D sequences (Sturm et al. 2012): rgb.txt and depth.txt list timestamped images; depth
// PNG in 1/5000 m; depth and colour paired by nearest timestamp, as TUM's associate.py does.
#include <filesystem>
#include <sstream>

#include "core/error/errors.h"
#include "core/importers/detail/file_layout.h"
#include "core/importers/frame_pairing.h"
#include "core/importers/image_frames.h"

namespace fs = std::filesystem;

namespace tof::importers {

namespace {

class TumFormat final : public ImageFramesImporter {
 public:
  std::string id() const override { return "tum"; }
  std::string description() const override {
    return "TUM RGB-D sequence: rgb.txt and depth.txt, depth PNG in 1/5000 m, pairs by nearest timestamp";
  }
  Evidence evidence() const override { return Evidence::FolderLayout; }
  bool detect(const std::string& source) const override {
    return fs::exists(fs::path(source) / "rgb.txt") && fs::exists(fs::path(source) / "depth.txt");
  }

  void planFrames(ImportPlan& plan, ImportContext& context) const override {
    const ImportOptions& opt = context.options;
    const fs::path folder(context.folder);
    const std::string rgbList = (folder / "rgb.txt").string(), depthList = (folder / "depth.txt").string();
    const auto rgb = readTimedList(rgbList), depth = readTimedList(depthList);
    if (depth.empty()) throw BadInputError(depthList, "lists no depth images");
    const auto pairs = associateByTime(depth, rgb, opt.maxTimeGapS);
    for (const auto& [d, c] : pairs) {
      ImportFrameSource f;
      f.key = std::to_string(depth[d].seconds);
      f.depth = (folder / depth[d].path).string();
      f.colour = (folder / rgb[c].path).string();
      f.tofTimestampNs = secondsToNs(depth[d].seconds);
      f.colourTimestampNs = secondsToNs(rgb[c].seconds);
      plan.frames.push_back(std::move(f));
    }
    const size_t unmatchedDepth = depth.size() - pairs.size(), unmatchedRgb = rgb.size() - pairs.size();
    if (unmatchedDepth || unmatchedRgb) {
      std::ostringstream gap;
      gap << opt.maxTimeGapS * 1000;
      const auto n = [](size_t v) { return Text::verbatim(std::to_string(v)); };
      plan.note(Text("%1 of %2 depth and %3 of %4 colour images have no partner within %5 ms and are left out",
                     {n(unmatchedDepth), n(depth.size()), n(unmatchedRgb), n(rgb.size()), Text::verbatim(gap.str())}));
    }
  }

 protected:
  DepthConvention depthConvention() const override { return {DepthCoding::Linear, 1.0 / 5000.0}; }

  KnownCameras knownCameras(ImportPlan& plan, int w, int h, int, int) const override {
    if (w != 640 || h != 480) return {};
    plan.setIntrinsicsSource("TUM RGB-D default for registered depth (fx = fy = 525, cx = 319.5, cy = 239.5; "
                             "give an intrinsics file for the fr1/fr2/fr3 calibrations)");
    return {CameraModel("tof", w, h, {525.0, 525.0, 319.5, 239.5}), std::nullopt, false};
  }
};

}  // namespace

const FormatImporter& tumFormat() {
  static const TumFormat format;
  return format;
}

}  // namespace tof::importers
