#pragma once
// Fast Point Feature Histograms (Rusu et al.; the first seed, IV-C-4) of an organized cloud on
// a regular pixel grid (every `step`-th pixel in both directions). computeFpfh finds each
// point's radius neighbours by an organized search (a window sized from depth, then the 3D
// distance) and otherwise follows PCL's FPFHEstimation step for step (pair features, 11 bins
// per angle, SPFH weighted by inverse squared distance, each third normalised to 100), so its
// histograms match PCL's; computeFpfhPcl runs PCL itself (kd-tree search) as the reference.
#include <atomic>
#include <opencv2/core/mat.hpp>

#include "core/camera/camera_model.h"
#include "core/task/progress.h"

namespace tof::geometry {

constexpr int kFpfhBins = 33;  ///< 3 angular features x 11 bins, each group summing to 100 (PCL's convention)

/// `points` CV_32FC3 and `normals` CV_32FC3 of one size (NaN where invalid). Returns a CV_32FC1
/// matrix with one row per grid pixel (row-major over the grid of ceil(H/step) x ceil(W/step))
/// and kFpfhBins columns, NaN rows where the pixel has no point or normal.
/// `camera` sees `points` (it sizes the search window). All cores.
///
/// `neighbourStep` (a multiple of `step`; 0 or `step`: the grid itself) draws the neighbours from
/// a coarser lattice, every neighbourStep-th pixel, the way PCL's users downsample the search
/// surface: each lattice point's SPFH from its lattice neighbours, each grid point's FPFH from the
/// SPFHs of the lattice points within the radius (PCL's FPFHEstimation with the lattice as its
/// search surface and the grid as its input). Rows stay one per grid pixel.
/// `lattice` says what the lattice points' SPFHs pair with: the lattice's own points
/// (SearchSurface, above), or every grid point within the radius (SpfhSites: SPFHs as dense as
/// on the grid, only fewer of them, and each FPFH sums the lattice's SPFHs).
enum class FpfhLattice { SearchSurface, SpfhSites };
cv::Mat computeFpfh(const cv::Mat& points, const cv::Mat& normals, const CameraModel& camera, double radius, int step,
                    const JobControl& job = {}, int neighbourStep = 0, FpfhLattice lattice = FpfhLattice::SearchSurface);
namespace detail {
/// computeFpfh's kernels run sixteen lanes wide (AVX-512) or eight (AVX2) where the processor
/// has it, four (SSE) otherwise, with the same histograms bit for bit; true here makes them four
/// wide everywhere, and fpfhMaxLanes (16, 8 or 4) caps the width (for the test that proves them
/// the same).
extern std::atomic<bool> fpfhSseOnly;
extern std::atomic<int> fpfhMaxLanes;
}  // namespace detail
cv::Mat computeFpfhPcl(const cv::Mat& points, const cv::Mat& normals, double radius, int step, const JobControl& job = {});

}  // namespace tof::geometry
