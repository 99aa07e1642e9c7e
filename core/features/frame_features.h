#pragma once
// Everything the node functions of one frame read, computed once per frame: the preprocessed
// cloud, surface geometry and rotations, FPFHs on the subsampling grid, and the CIELab image of
// the texture camera with its projection. Node functions are then evaluated at any pixel.
#include <opencv2/core/mat.hpp>
#include <vector>

#include "core/camera/rig.h"
#include "core/features/feature_spec.h"
#include "core/io/frame.h"
#include "core/preprocess/preprocess.h"
#include "core/task/progress.h"

namespace tof::features {

struct FrameFeatures {
  CameraModel tof;
  cv::Mat removed;   ///< CV_8UC1 Removed value per ToF pixel (from preprocessing)
  cv::Mat points;    ///< CV_32FC3 after preprocessing, NaN invalid
  SurfaceGeometry surface;
  cv::Mat fpfh;      ///< kFpfhBins columns, one row per grid pixel (step = fpfhStep); empty if unused
  int fpfhStep = 1;
  // Texture: CIELab (L 0..100, a, b) of the texture camera and where each ToF point lands in it.
  cv::Mat lab;                ///< CV_32FC3; empty if no texture group
  CameraModel textureCamera;
  float textureR[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  ///< texture-camera-from-ToF rotation (row-major)
  float textureT[3] = {0, 0, 0};
  cv::Mat texturePixel;       ///< CV_32FC2 projection of each ToF point, NaN where outside

  int width() const { return points.cols; }
  int height() const { return points.rows; }
};

/// Preprocesses `frame` and computes what `spec` needs. Texture reads rig.colour[spec.textureCamera]
/// (its image from the frame); a rig without colour cameras but a colour image on the depth grid
/// (already registered data) reads that image through the ToF camera. Throws BadInputError-free
/// InvalidArgumentError with what is missing (no colour camera, no valid depth).
FrameFeatures prepareFrame(const Frame& frame, const Rig& rig, const FeatureSpec& spec,
                           const PreprocessSettings& preprocess, const JobControl& job = {});

/// Value of one node function at ToF pixel (x, y); NaN where a query falls off the data.
float evaluate(const NodeFunction& f, const FrameFeatures& ff, int x, int y);

/// A set of pixels across frames (indices into a frame list), e.g. the labelled training pixels.
struct PixelSet {
  std::vector<int> frame, x, y;
  size_t size() const { return frame.size(); }
  void add(int f, int px, int py) { frame.push_back(f), x.push_back(px), y.push_back(py); }
};

/// Pixels on the subsampling grid with valid depth (and, if `labels` is given per frame, a
/// non-zero label).
PixelSet gridPixels(const std::vector<FrameFeatures>& frames, int subsampling, const std::vector<cv::Mat>* labels = nullptr);

/// The feature matrix (CV_32FC1, one row per pixel, one column per function). All cores.
cv::Mat featureMatrix(const std::vector<NodeFunction>& functions, const std::vector<FrameFeatures>& frames,
                      const PixelSet& pixels, const JobControl& job = {});

}  // namespace tof::features
