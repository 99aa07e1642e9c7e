// University of Washington RGB-D Object dataset (Lai et al. 2011): *_depth.png in millimetres
// beside *.png colour and *_mask.png object masks (or *_loc.txt); and the RGB-D Scenes v1 folders
// (NAME_K.png, NAME_K_depth.png). The camera from the dataset's depthtoclouds.m.
#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/importers/detail/file_layout.h"
#include "core/importers/frame_pairing.h"
#include "core/importers/image_frames.h"
#include "core/importers/label_classes.h"

namespace fs = std::filesystem;

namespace tof::importers {

namespace {

// UW RGB-D Scenes v1: a folder NAME holding NAME_K.png and NAME_K_depth.png (K = 1, 2, ...), its
// labelled boxes in NAME.mat beside it. Its frames carry no masks, so the object dataset's rule
// does not see it; without this it imports as plain images with the generic fx = 525.
bool isUwScenesFolder(const std::string& source) {
  fs::path dir = fs::absolute(source).lexically_normal();
  if (dir.filename().empty()) dir = dir.parent_path();  // "table_1/"
  const std::string name = dir.filename().string();
  if (name.empty()) return false;
  const auto depth = matchFiles(source, "*_depth.png");
  if (depth.empty()) return false;
  std::error_code ec;
  if (fs::is_regular_file(dir.parent_path() / (name + ".mat"), ec)) return true;
  // Without the .mat: every depth file is NAME_<digits>_depth.png beside its NAME_<digits>.png.
  for (const auto& [key, path] : depth) {
    const std::string file = fs::path(path).filename().string();
    const std::string stem = file.substr(0, file.size() - 10);  // less "_depth.png"
    if (stem.size() <= name.size() + 1 || stem.compare(0, name.size() + 1, name + "_") != 0) return false;
    if (!std::all_of(stem.begin() + static_cast<long>(name.size()) + 1, stem.end(),
                     [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
      return false;
    if (!fs::is_regular_file(fs::path(path).parent_path() / (stem + ".png"), ec)) return false;
  }
  return true;
}

class WashingtonFormat final : public ImageFramesImporter {
 public:
  std::string id() const override { return "washington"; }
  std::string description() const override {
    return "University of Washington RGB-D Object / Scenes: *_depth.png, *.png, optional *_mask.png";
  }
  Evidence evidence() const override { return Evidence::FolderLayout; }
  bool detect(const std::string& source) const override {
    if (hasFiles(source, "*_depth.png") && (hasFiles(source, "*_mask.png") || hasFiles(source, "*_loc.txt"))) return true;
    return isUwScenesFolder(source);
  }

  void planFrames(ImportPlan& plan, ImportContext& context) const override {
    static const StreamPatterns patterns = {{"*_depth.png"}, {}, {"*.png"}, {"*_mask.png"}};
    planLayoutFrames(plan, context.folder, patterns, context.options);
  }

  // Masks: the object is the category, from the folder name ("apple_1" -> "apple").
  void planLabels(ImportPlan& plan, const ImportContext& context) const override {
    std::string f = fs::absolute(context.folder).lexically_normal().filename().string();
    const size_t u = f.find_last_of('_');
    if (u != std::string::npos && u + 1 < f.size() && std::isdigit(static_cast<unsigned char>(f[u + 1]))) f = f.substr(0, u);
    importers::planLabels(plan, context.options, f);
  }

 protected:
  KnownCameras knownCameras(ImportPlan& plan, int w, int h, int, int) const override {
    // The dataset's own depthtoclouds.m: f = 570.3 px, centre (320, 240) 1-based.
    const double s = w / 640.0;
    plan.setIntrinsicsSource("University of Washington RGB-D dataset (depthtoclouds.m: f = 570.3 px, centre 319, 239)");
    return {CameraModel("tof", w, h, {570.3 * s, 570.3 * s, 319.0 * s, 239.0 * s}), std::nullopt, false};
  }
};

}  // namespace

const FormatImporter& washingtonFormat() {
  static const WashingtonFormat format;
  return format;
}

}  // namespace tof::importers
