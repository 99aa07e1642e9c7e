#pragma once
// Local surface geometry of every pixel of an organized cloud (the first seed, IV-B/C): the
// normal (eigenvector of the smallest eigenvalue of the neighbourhood covariance, flipped
// towards the viewpoint), curvature (smallest eigenvalue over their sum), the 3D moment
// invariants I1, I2, I3, and the shortest rotation from the image plane onto the surface.
//
// Two neighbourhoods: Exact takes the points within a sphere of radius r around the pixel's
// point (an organized search over a window sized from depth, so no kd-tree is needed);
// IntegralImage sums first and second moments over the same window with integral images in
// constant time per pixel, ignoring the sphere (faster, rougher at depth discontinuities).
// SurfaceEvaluation chooses how the exact sphere is evaluated: every pixel of its window, or the
// window read on a metric lattice (every k-th row and column, k from depth), so that the cost per
// pixel does not grow with the camera's resolution; and whether every pixel or only a grid's.
#include <opencv2/core/mat.hpp>

#include "core/camera/camera_model.h"

namespace tof::geometry {

enum class Neighbourhood { Exact, IntegralImage };

struct SurfaceSettings {
  double radius = 0.07;  ///< metres
  Neighbourhood neighbourhood = Neighbourhood::Exact;
  int minNeighbours = 5;  ///< fewer points than this: no normal (NaN)
  int maxWindowHalf = 30; ///< pixels; caps the window for very near points

  void validate() const;  ///< InvalidArgumentError naming the setting
};

struct SurfaceGeometry {
  cv::Mat normals;     ///< CV_32FC3, unit, pointing towards the camera; NaN where unknown
  cv::Mat shape;       ///< CV_32FC4: curvature, I1, I2, I3 (of the covariance, m^2, m^4, m^6); NaN where unknown
  cv::Mat rotation;    ///< CV_32FC(9): row-major R (image plane -> surface) per pixel; NaN where unknown
  int withoutNormal = 0;  ///< valid points whose neighbourhood was too small
};

/// How computeSurface evaluates the neighbourhood (not what the neighbourhood is).
struct SurfaceEvaluation {
  /// Metres. 0: every pixel of the sphere's window (the exact sphere). Otherwise the Exact
  /// neighbourhood reads the same window (capped at maxWindowHalf pixels) on a lattice: every
  /// k-th row and column of the image, k = latticeStride(latticeSpacing, fx, z, window) at the
  /// pixel's depth z (the lattice anchored at pixel (0, 0), so neighbouring pixels share their
  /// samples), the same sphere test on each sample. Where k is 1 the result is the exact
  /// sphere's, bit for bit. Ignored by IntegralImage.
  double latticeSpacing = 0;
  /// Only pixels on every step-th row and column get geometry; the others are NaN (not counted in
  /// withoutNormal).
  int step = 1;
};

/// `points` is an organized cloud (CV_32FC3, NaN invalid) seen by `camera` (the window half
/// size at depth z is radius * fx / z). Runs on all cores.
SurfaceGeometry computeSurface(const cv::Mat& points, const CameraModel& camera, const SurfaceSettings& settings,
                               const SurfaceEvaluation& evaluation = {});

/// Samples the lattice keeps at least on each side of a pixel within its window (where the
/// spacing would leave fewer, the stride shrinks): a window capped at maxWindowHalf pixels on a
/// fine camera (1280x720 at a metre: 30 pixels are 3 cm) keeps enough points for its moments.
inline constexpr int kMinLatticeSamples = 6;

/// The lattice stride computeSurface uses at depth z for a window of half size `windowHalf`
/// pixels (the smaller of the two half sizes sphereWindow gives): floor(latticeSpacing fx / z),
/// at most windowHalf / kMinLatticeSamples, at least 1 (1 where latticeSpacing is 0).
int latticeStride(double latticeSpacing, double fx, double z, int windowHalf);

/// The shortest rotation taking the image-plane normal (0, 0, -1) onto `normal` (the seed's
/// equation 1 in camera coordinates: no roll about the line of sight).
void rotationOntoSurface(const float normal[3], float R[9]);

/// The smallest eigenvalue of a symmetric positive semi-definite 3x3 matrix (c00 c11 c22 c01
/// c02 c12) and its unit eigenvector, by Newton's method on the characteristic polynomial (a few
/// multiplications, where a closed-form solver takes cosines and arc cosines). False where the
/// answer is ill-conditioned (the two smallest eigenvalues nearly equal): solve it exactly then.
bool smallestEigenpair(const double c[6], double& lambda, double v[3]);
/// smallestEigenpair of n matrices (c: n x 6 values, lambda: n, v: n x 3; ok[k] its return
/// value), with the Newton iterations of several matrices interleaved: the same results, faster.
void smallestEigenpairs(int n, const double* c, double* lambda, double* v, unsigned char* ok);

/// Half sizes (pixels) of the image window that holds every point within `radius` of the 3D
/// point (X, Y, Z) for a pinhole of focal lengths fx, fy: a displacement d (|d| <= r) moves the
/// projection by at most f r sqrt(1 + (X/Z)^2) / (Z - r) horizontally (Cauchy-Schwarz), likewise
/// vertically. Capped at `cap` (and at `cap` when the sphere reaches the camera).
void sphereWindow(double radius, double fx, double fy, double X, double Y, double Z, int cap, int& halfX, int& halfY);

/// Median angle (degrees) between the normals of two geometries where both are known.
double medianNormalAngleDeg(const cv::Mat& normalsA, const cv::Mat& normalsB);

}  // namespace tof::geometry
