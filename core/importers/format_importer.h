#pragma once
// Core-internal: what one import format does (detect it, plan its frames and cameras, load a
// frame), behind one interface. Each format is one file in formats/, listed once in
// format_registry.cpp; planImport() asks the registry, never a format's name.
#include <string>

#include "core/importers/import_plan.h"

namespace tof::importers {

/// What a positive detect() stands on. Detection asks the formats by this, strongest first,
/// and within one kind in the registry's order: the first that says yes is the source's format.
enum class Evidence {
  OwnFileType,     ///< files of the format's own type (a .pcd cloud, an .mkv recording); also asked about single files
  FolderLayout,    ///< a folder laid out the format's way (rgb.txt and depth.txt, calibration.json, ...)
  AnyDepthImages,  ///< the fallback: any folder of depth images
};

/// What planImport() hands to a format, and what a format's planCameras() leaves for the
/// checks every format shares.
struct ImportContext {
  std::string source;             ///< the folder or file given
  std::string folder;             ///< the source if a folder, else the file's folder
  const ImportOptions& options;
  cv::Mat firstRawDepth;          ///< planCameras(): the first frame's 16-bit depth, for the 8-bit check (or empty)
};

/// One import format. Stateless: the registry holds one instance of each, shared by every import.
class FormatImporter {
 public:
  virtual ~FormatImporter() = default;

  virtual std::string id() const = 0;           ///< "tum": --format, ImportPlan::format
  virtual std::string description() const = 0; ///< one line for help texts
  virtual Evidence evidence() const = 0;
  /// Whether `source` is this format (a file only if evidence() is OwnFileType). Reads names
  /// and small index files, never images.
  virtual bool detect(const std::string& source) const = 0;

  /// plan.frames (the files or times of each frame) and notes. planImport() then cuts the plan
  /// to --max-frames and checks that every file is there.
  virtual void planFrames(ImportPlan& plan, ImportContext& context) const = 0;
  /// Sizes from the first frame, plan.depth (with the source's own depth scale), the rig
  /// (plan.info.rig, plan.intrinsicsSource), streams and radial distance. planImport() applies
  /// the user's depth scale afterwards.
  virtual void planCameras(ImportPlan& plan, ImportContext& context) const = 0;
  /// Called when a frame has a label image: the class table. Default: label_classes.h's
  /// planLabels(), a mask's foreground called "object"; formats that know better override it.
  virtual void planLabels(ImportPlan& plan, const ImportContext& context) const;

  /// Frame i of a plan this format made (i is in range).
  virtual io::Frame loadFrame(const ImportPlan& plan, int i) const = 0;
};

}  // namespace tof::importers
