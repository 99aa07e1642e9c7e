#pragma once
// Core-internal: frames whose streams are image files (depth PNG/TIFF/PGM, .npy or OpenEXR;
// amplitude and confidence; colour; label images), read and checked against the recording's
// grid, and the base class of the formats made of them.
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "core/importers/format_importer.h"
#include "core/importers/known_calibrations.h"
#include "core/labels/class_table.h"

namespace tof::importers {

/// What numpy calls readNpyImage()'s matrices, for messages.
std::string npyTypeName(int cvType);

/// An image's size from its header (PNG, TIFF, JPEG, BMP, PNM, .npy, OpenEXR), no pixels decoded.
cv::Size frameImageSize(const std::string& path, const std::string& role);

/// A colour image as 8-bit BGR.
cv::Mat readColour(const std::string& path);

/// A depth image as stored: CV_16UC1 (units of the depth convention) or CV_32FC1 (metres). `how`
/// (if given) says what was read, for the plan's notes.
cv::Mat readRawDepth(const std::string& path, std::string* how = nullptr);

/// A label image's values: a palette PNG keeps its indices (and gives its palette), .npy
/// integer arrays, 8/16-bit grey images.
cv::Mat readLabelImage(const std::string& path, std::vector<labels::Rgb>* palette);

/// BadInputError naming the file when `m` is not on the recording's depth grid.
void checkOnDepthGrid(const ImportPlan& plan, const cv::Mat& m, const std::string& path, const std::string& what);

/// A note when 16-bit depth never exceeds 255 over the first frames (8-bit depth saved as 16-bit?).
void warnIfEightBitDepth(ImportPlan& plan, const cv::Mat& firstRawDepth);

/// The formats whose frames are image files. planCameras() reads the first frame's sizes
/// (checking every frame's headers against them) and plans the rig (known_calibrations.h);
/// loadFrame() reads and converts the images.
class ImageFramesImporter : public FormatImporter {
 public:
  void planCameras(ImportPlan& plan, ImportContext& context) const override;
  io::Frame loadFrame(const ImportPlan& plan, int i) const override;

 protected:
  /// How the format's 16-bit depth images encode metres (default: millimetres).
  virtual DepthConvention depthConvention() const;
  /// The format's published calibration for depth images of w x h and colour of cw x ch (0:
  /// none), if it has one; may say so in plan.intrinsicsSource.
  virtual KnownCameras knownCameras(ImportPlan& plan, int w, int h, int cw, int ch) const;
};

}  // namespace tof::importers
