// Azure Kinect frames as the SDK's tools write them (depth_*.png, ir_*.png, color_*.jpg) beside
// the device's calibration.json (in the folder or the one above), which gives both cameras and
// the colour camera's pose.
#include <filesystem>

#include "core/importers/detail/file_layout.h"
#include "core/importers/frame_pairing.h"
#include "core/importers/image_frames.h"

namespace fs = std::filesystem;

namespace tof::importers {

namespace {

class AzureKinectFormat final : public ImageFramesImporter {
 public:
  std::string id() const override { return "azure-kinect"; }
  std::string description() const override {
    return "Azure Kinect frames (depth_*.png, ir_*.png, color_*.jpg) with the device's calibration.json";
  }
  Evidence evidence() const override { return Evidence::FolderLayout; }
  bool detect(const std::string& source) const override {
    for (const fs::path& c : {fs::path(source) / "calibration.json", fs::path(source).parent_path() / "calibration.json"})
      if (fileContains(c.string(), "CalibrationInformation")) return true;
    return false;
  }

  void planFrames(ImportPlan& plan, ImportContext& context) const override {
    static const StreamPatterns patterns = {{"depth_*.png"}, {"ir_*.png"}, {"color_*.jpg", "color_*.png"}, {}};
    planLayoutFrames(plan, context.folder, patterns, context.options);
  }

 protected:
  KnownCameras knownCameras(ImportPlan&, int, int, int, int) const override {
    KnownCameras k;
    k.calibratedColourIsOwnCamera = true;
    return k;
  }
};

}  // namespace

const FormatImporter& azureKinectFormat() {
  static const AzureKinectFormat format;
  return format;
}

}  // namespace tof::importers
