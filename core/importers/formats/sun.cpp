// SUN RGB-D frames (Song et al. 2015): depth/*.png in millimetres with the bits rotated by 3,
// image/*.jpg colour, intrinsics.txt (a 3x3 K matrix) beside them.
#include <filesystem>

#include "core/importers/frame_pairing.h"
#include "core/importers/image_frames.h"

namespace fs = std::filesystem;

namespace tof::importers {

namespace {

class SunFormat final : public ImageFramesImporter {
 public:
  std::string id() const override { return "sun"; }
  std::string description() const override {
    return "SUN RGB-D frames: bit-rotated millimetre depth PNG, colour JPEG, intrinsics.txt";
  }
  Evidence evidence() const override { return Evidence::FolderLayout; }
  bool detect(const std::string& source) const override {
    return fs::exists(fs::path(source) / "intrinsics.txt") && fs::is_directory(fs::path(source) / "depth") &&
           fs::is_directory(fs::path(source) / "image");
  }

  void planFrames(ImportPlan& plan, ImportContext& context) const override {
    static const StreamPatterns patterns = {{"depth/*.png"}, {}, {"image/*.jpg", "image/*.png"}, {}};
    planLayoutFrames(plan, context.folder, patterns, context.options);
  }

 protected:
  DepthConvention depthConvention() const override { return {DepthCoding::SunBitRotated, 0.001}; }
};

}  // namespace

const FormatImporter& sunFormat() {
  static const SunFormat format;
  return format;
}

}  // namespace tof::importers
