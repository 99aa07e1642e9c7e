// Image-sequence folders, the fallback for any folder of depth images: 16-bit depth PNG/TIFF
// (mm unless a depth scale is given), float TIFF, OpenEXR or .npy (metres), with amplitude,
// confidence, colour and label images found by name pattern. Redwood's rgbd.match and
// YCB-Video's -depth/-color/-label/-meta.mat names need no patterns either.
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error/errors.h"
#include "core/importers/frame_pairing.h"
#include "core/importers/image_frames.h"

namespace fs = std::filesystem;

namespace tof::importers {

namespace {

const StreamPatterns kPatterns = {
    {"depth/*.png", "depth/*.tiff", "depth/*.tif", "depth/*.npy", "depth/*.exr", "*_depth.png", "*_depth.tiff",
     "*_depth.tif", "*_depth.npy", "*_depth.exr", "*-depth.png", "*-depth.npy", "*-depth.exr", "depth_*.png",
     "depth_*.npy", "depth_*.exr", "depth*.png"},
    {"amplitude/*.png", "amplitude/*.npy", "ir/*.png", "ir/*.npy", "*_amplitude.png", "*_amplitude.npy", "*_ir.png",
     "*_ir.npy", "ir_*.png", "ir_*.npy"},
    {"colour/*.png", "colour/*.jpg", "color/*.png", "color/*.jpg", "rgb/*.png", "rgb/*.jpg", "image/*.png",
     "image/*.jpg", "*_rgb.png", "*_rgb.tiff", "*_rgb.tif", "*_colour.png", "*_color.png", "*_color.jpg",
     "*-color.png", "*-color.jpg", "color_*.jpg", "color_*.png", "*.png", "*.jpg"},
    {"labels/*.png", "labels/*.npy", "*_labels.png", "*_labels.npy", "*_label.png", "*_label.npy", "*-label.png",
     "*-label.npy", "*_mask.png", "*_mask.npy", "segmask_*.png"}};

// Redwood / Open3D: rgbd.match lists "depth/00000.png color/00000.jpg" pairs.
bool planFromMatchFile(ImportPlan& plan, const std::string& folder, double fps) {
  const fs::path match = fs::path(folder) / "rgbd.match";
  if (!fs::exists(match)) return false;
  std::ifstream in(match);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::istringstream s(line);
    ImportFrameSource f;
    std::string d, c;
    if (!(s >> d >> c))
      throw BadInputError(match.string() + ":" + std::to_string(number), "expected \"depth-file colour-file\"");
    f.depth = (fs::path(folder) / d).string();
    f.colour = (fs::path(folder) / c).string();
    f.key = fs::path(d).stem().string();
    f.tofTimestampNs = f.colourTimestampNs = secondsToNs(static_cast<double>(plan.frames.size()) / fps);
    plan.frames.push_back(std::move(f));
  }
  plan.note(Text("frames paired by rgbd.match; %1 ms apart (set the frame rate to change it)",
                 {Text::verbatim(std::to_string(1000.0 / fps).substr(0, 5))}));
  return true;
}

class ImageFolderFormat final : public ImageFramesImporter {
 public:
  std::string id() const override { return "images"; }
  std::string description() const override {
    return "image-sequence folders: 16-bit depth PNG/TIFF (mm unless a depth scale is given), float depth TIFF, OpenEXR "
           "or .npy (metres), optional amplitude/IR, colour PNG/JPEG and label images or arrays, matched by name "
           "pattern or index (Redwood rgbd.match, YCB-Video -depth/-color/-label/-meta.mat too)";
  }
  Evidence evidence() const override { return Evidence::AnyDepthImages; }
  bool detect(const std::string&) const override { return true; }

  void planFrames(ImportPlan& plan, ImportContext& context) const override {
    const ImportOptions& opt = context.options;
    if (opt.depthPattern.empty() && planFromMatchFile(plan, context.folder, opt.framesPerSecond)) return;
    planLayoutFrames(plan, context.folder, kPatterns, opt);
  }
};

}  // namespace

const FormatImporter& imageFolderFormat() {
  static const ImageFolderFormat format;
  return format;
}

}  // namespace tof::importers
