#pragma once
// Everything the node functions of one frame read, computed once per frame: the preprocessed
// cloud, surface geometry and rotations, FPFHs on the subsampling grid, and the CIELab image of
// the texture camera with its projection. Node functions are then evaluated at any pixel.
#include <cstdint>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <utility>
#include <vector>

#include "core/camera/rig.h"
#include "core/features/feature_spec.h"
#include "core/io/frame.h"
#include "core/preprocess/preprocess.h"
#include "core/task/progress.h"

namespace tof::features {

/// A camera's projection in float, inline: the node functions' inner loop projects millions of
/// query points. Same model as CameraModel::project (OpenCV's 8-coefficient distortion).
struct FastProjector {
  float fx = 1, fy = 1, cx = 0, cy = 0;
  float k[8] = {};
  bool distorted = false;
  bool rational = false;  ///< k4..k6 (the denominator of the rational model) are not all zero
  int width = 0, height = 0;

  static FastProjector of(const CameraModel& c) {
    FastProjector p;
    p.fx = static_cast<float>(c.intrinsics().fx), p.fy = static_cast<float>(c.intrinsics().fy);
    p.cx = static_cast<float>(c.intrinsics().cx), p.cy = static_cast<float>(c.intrinsics().cy);
    for (int i = 0; i < 8; ++i) p.k[i] = static_cast<float>(c.distortion().coeffs[static_cast<size_t>(i)]);
    p.distorted = !c.distortion().isZero();
    p.rational = p.k[5] != 0 || p.k[6] != 0 || p.k[7] != 0;
    p.width = c.width(), p.height = c.height();
    return p;
  }
  /// Pixel coordinates of a point in this camera's frame; false behind the camera.
  bool project(float X, float Y, float Z, float& u, float& v) const {
    if (!(Z > 1e-6f)) return false;  // also false for NaN
    float x = X / Z, y = Y / Z;
    if (distorted) {
      const float r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
      float radial = 1 + k[0] * r2 + k[1] * r4 + k[4] * r6;
      if (rational) radial /= 1 + k[5] * r2 + k[6] * r4 + k[7] * r6;
      const float xd = x * radial + 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x);
      const float yd = y * radial + k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y;
      x = xd, y = yd;
    }
    u = fx * x + cx, v = fy * y + cy;
    return true;
  }
  /// The nearest pixel inside the image.
  bool pixel(float X, float Y, float Z, int& px, int& py) const {
    float u, v;
    if (!project(X, Y, Z, u, v)) return false;
    if (!(u > -0.5f && v > -0.5f && u < static_cast<float>(width) - 0.5f && v < static_cast<float>(height) - 0.5f)) return false;
    px = static_cast<int>(u + 0.5f), py = static_cast<int>(v + 0.5f);  // non-negative: truncation rounds
    return true;
  }
};

/// A channel of OpenCV's 8-bit CIELab (L * 255/100, a + 128, b + 128) in its own units: L 0..100,
/// a and b about -128..127 (steps of 0.4 in L).
inline float labChannel(std::uint8_t value, int channel) {
  return channel == 0 ? static_cast<float>(value) * (100.0f / 255.0f) : static_cast<float>(value) - 128.0f;
}

/// What the node functions read at one ToF pixel, in one place (one or two cache lines).
struct PixelGeometry {
  float P[3];   ///< the point (ToF frame); NaN if invalid
  float R[9];   ///< image plane -> surface rotation (row-major); NaN if the pixel has no normal
  float Pc[3];  ///< the point in the texture camera's frame
  float M[6];   ///< texture-from-ToF rotation times R, first two columns (row-major 3x2): surface-plane offsets -> texture camera
};

/// std::allocator whose resize() leaves trivial elements uninitialised: the per-pixel records
/// are all written right after (at 640x480 zero-filling them first costs milliseconds).
template <class T>
struct UninitialisedAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = UninitialisedAllocator<U>;
  };
  UninitialisedAllocator() = default;
  template <class U>
  UninitialisedAllocator(const UninitialisedAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

/// A ToF pixel as the depth queries read it: the point and the shape channels in one 32-byte
/// record (half a cache line), so the 3x3 nearest-pixel search and the value it returns share
/// the lines they load.
struct alignas(32) QueryPoint {
  float p[4];      ///< X, Y, Z (NaN if invalid or padding), 0
  float shape[4];  ///< SurfaceGeometry::shape at the pixel
};

/// Records of NaN around the query cloud on every side: a 3x3 search around any projection the
/// depth queries accept (up to two pixels outside the image) stays inside, with no bounds checks.
constexpr int kQueryPad = 4;
static_assert(sizeof(QueryPoint) == 32, "a query record is half a cache line");

struct FrameFeatures {
  CameraModel tof;
  cv::Mat removed;   ///< CV_8UC1 Removed value per ToF pixel (from preprocessing)
  cv::Mat points;    ///< CV_32FC3 after preprocessing, NaN invalid
  geometry::SurfaceGeometry surface;
  cv::Mat fpfh;      ///< kFpfhBins columns, one row per grid pixel (step = fpfhStep); empty if unused
  int fpfhStep = 1;
  // Texture: CIELab of the texture camera and where each ToF point lands in it.
  cv::Mat lab;                ///< CV_8UC3 as OpenCV's 8-bit Lab (labChannel gives the units); empty if no texture group
  CameraModel textureCamera;
  cv::Mat texturePixel;       ///< CV_32FC2 projection of each ToF point, NaN where outside
  FastProjector tofProjector, textureProjector;
  std::vector<PixelGeometry, UninitialisedAllocator<PixelGeometry>> geometry;  ///< row-major over the ToF grid
  /// The shape queries' cloud on every queryStep-th pixel (1, or on large frames the subsampling
  /// grid: FeatureSpec::largeFrames), (gw + 2 kQueryPad) x (gh + 2 kQueryPad) records, row-major,
  /// gw = ceil(W / queryStep); grid pixel (cx, cy) at (cy + kQueryPad) * (gw + 2 kQueryPad) + cx +
  /// kQueryPad. Empty unless the spec has shape features.
  std::vector<QueryPoint, UninitialisedAllocator<QueryPoint>> queryCloud;
  int queryStep = 1;
  /// The spec's large-frame choices applied to this frame (more pixels than largeFrames.abovePixels).
  bool largeFrame = false;
  /// The FPFH grid's points (every fpfhStep-th pixel), padded the same way: (ceil(W / fpfhStep) +
  /// 2 kQueryPad) records a row; the shape channels unused. Empty unless the spec has FPFH.
  std::vector<QueryPoint, UninitialisedAllocator<QueryPoint>> fpfhCloud;

  int width() const { return points.cols; }
  int height() const { return points.rows; }
};

/// The large-frame FPFH lattice: every k-th pixel, k a multiple of spec.subsampling (so that its
/// points have normals on the classified grid), the cells about spec.largeFrames.fpfhSpacing apart
/// at the median depth of the grid's points with a normal; the subsampling where that is finer.
int fpfhLatticeStep(const cv::Mat& points, const cv::Mat& normals, const CameraModel& camera, const FeatureSpec& spec);

/// Preprocesses `frame` and computes what `spec` needs. Texture reads rig.colour[spec.textureCamera]
/// (its image from the frame); a rig without colour cameras but a colour image on the depth grid
/// (already registered data) reads that image through the ToF camera. Throws BadInputError-free
/// InvalidArgumentError with what is missing (no colour camera, no valid depth).
FrameFeatures prepareFrame(const io::Frame& frame, const Rig& rig, const FeatureSpec& spec,
                           const preprocess::PreprocessSettings& preprocess, const JobControl& job = {});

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
