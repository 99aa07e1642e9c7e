// ClearGrasp real frames (Sajjan et al. 2020): the D435's raw depth as OpenEXR metres
// (*-transparent-depth-img.exr), colour JPEG, masks of the transparent objects, and
// camera_intrinsics.yaml; the dataset keeps them one folder down (d435/).
#include <filesystem>

#include "core/importers/detail/file_layout.h"
#include "core/importers/frame_pairing.h"
#include "core/importers/image_frames.h"
#include "core/importers/label_classes.h"

namespace fs = std::filesystem;

namespace tof::importers {

namespace {

class ClearGraspFormat final : public ImageFramesImporter {
 public:
  std::string id() const override { return "cleargrasp"; }
  std::string description() const override {
    return "ClearGrasp real frames: *-transparent-depth-img.exr (metres), *-transparent-rgb-img.jpg, *-mask.png, "
           "camera_intrinsics.yaml";
  }
  Evidence evidence() const override { return Evidence::FolderLayout; }
  bool detect(const std::string& source) const override {
    if (hasFiles(source, "*-transparent-depth-img.exr")) return true;
    std::error_code ec;
    for (const auto& sub : fs::directory_iterator(source, ec))
      if (sub.is_directory() && hasFiles(sub.path().string(), "*-transparent-depth-img.exr")) return true;
    return false;
  }

  void planFrames(ImportPlan& plan, ImportContext& context) const override {
    // The raw D435 depth beside its colour; the opaque replicas' depth is the dataset's truth.
    static const StreamPatterns patterns = {
        {"*-transparent-depth-img.exr"}, {}, {"*-transparent-rgb-img.jpg"}, {"*-mask.png"}};
    planLayoutFrames(plan, context.folder, patterns, context.options);
  }

  void planLabels(ImportPlan& plan, const ImportContext& context) const override {
    if (context.options.depthPattern.empty())
      plan.note("ClearGrasp: the raw D435 depth (holes where the transparent objects are); the opaque "
                "replicas' depth, the dataset's truth, imports with --depth \"*-opaque-depth-img.exr\"");
    importers::planLabels(plan, context.options, "transparent object");
  }
};

}  // namespace

const FormatImporter& clearGraspFormat() {
  static const ClearGraspFormat format;
  return format;
}

}  // namespace tof::importers
