#pragma once
// Whole-object descriptors of seeds 001 and 002 (issue 20, item 2): one entry point,
// describe(), that turns a SegmentedObject into a fixed-length vector per kind and settings.
// Exact definitions, lengths and measured times: docs/experiments/objects.md, "Descriptors".
//
// Seed 001 (Real-Time 3D Visual Sensor...): Histogram of Depth, Shape Distribution,
// hue-saturation histogram, dense SIFT quantised on a k-means codebook (codebook.h).
// Seed 002 (Object Recognition and Tracking for Indoor Robots...): MPEG-7 Scalable Colour,
// Colour Layout and Edge Histogram, Hu's seven moments of the mask, four 3D shape measures.
//
// Histograms (HOD, SD, HS, DSIFT) sum to 1. An object without the data a kind needs (no colour
// crop, no points, fewer than two points after decimation, ...) gives a zero vector of the
// kind's length with Description::available false and a note naming the object: never NaN.
// describe() keeps no state: objects may be described on several threads at once.
#include <cstdint>
#include <string>
#include <vector>

#include "core/objects/object.h"

namespace tof::objects {

struct Codebook;

enum class DescriptorKind {
  HistogramOfDepth,   ///< seed 001: depths relative to the mean, 5 mm bins
  ShapeDistribution,  ///< seed 001: all pairwise 3D distances after decimation
  HueSaturation,      ///< seed 001: 2D hue x saturation histogram of the colour crop
  DenseSift,          ///< seed 001: SIFT on a grid, bag of words on a k-means codebook
  ScalableColour,     ///< seed 002: MPEG-7 SCD, HSV 256 bins, Haar transform, truncated
  ColourLayout,       ///< seed 002: MPEG-7 CLD, 8x8 YCbCr block means, DCT, zigzag
  EdgeHistogram,      ///< seed 002: MPEG-7 EHD, 4x4 sub-images x 5 edge types
  HuMoments,          ///< seed 002: Hu's seven moments of the depth mask
  ShapeMeasures,      ///< seed 002: compactness, symmetry, local convexity, smoothness
};

/// Every kind, in the enum's order.
const std::vector<DescriptorKind>& allDescriptorKinds();

/// Short name for command lines and column names: hod, sd, hs, dsift, scd, cld, ehd, hu, shape.
std::string descriptorName(DescriptorKind kind);
/// The kinds' short names joined by commas ("hod,sd"; empty for none), as --descriptors takes them.
std::string descriptorNames(const std::vector<DescriptorKind>& kinds);
/// The kind of a short name (case-insensitive); InvalidArgumentError listing the names otherwise.
DescriptorKind parseDescriptorKind(const std::string& name);
/// True for kinds whose vector is a histogram summing to 1 (Bhattacharyya applies):
/// HOD, SD, HS, DSIFT.
bool isHistogramDescriptor(DescriptorKind kind);
/// True for kinds that read the colour crop (HS, DSIFT, SCD, CLD, EHD).
bool usesColour(DescriptorKind kind);

/// Every setting of every kind; validate() before use (describe() does it).
struct DescriptorSettings {
  // Histogram of Depth
  float hodBinMetres = 0.005f;  ///< bin width (seed 001: 5 mm)
  int hodBins = 41;             ///< odd: the mean depth sits in the middle bin; the end bins take the rest
  // Shape Distribution
  int sdDecimation = 5;         ///< keep every n-th point before all pairs (seed 001: 5)
  float sdBinMetres = 0.01f;    ///< distance bin width
  int sdBins = 40;              ///< distances from 0; the last bin takes longer ones
  // Hue-saturation
  int hueBins = 16;
  int saturationBins = 8;
  // Dense SIFT
  int siftStep = 8;             ///< grid step in colour pixels
  int siftPatchSize = 16;       ///< width of the descriptor's 4x4 cells in colour pixels (cv::KeyPoint size = width / 6: OpenCV's SIFT spans 6 x size)
  /// Seed 001 normalises dense SIFT's scale with depth: when > 0, the descriptor is this wide on
  /// the object (metres) and the step scales with it; the colour pixels per metre come from the
  /// object itself (depth-grid focal length x the colour/depth mask area ratio, at the mean
  /// depth). 0, or an object without a usable depth grid: siftStep and siftPatchSize in pixels.
  float siftPatchMetres = 0.02f;
  int codebookWords = 500;      ///< seed 001: 500 words
  // MPEG-7 Scalable Colour
  int scalableColourCoefficients = 256;  ///< 16, 32, 64, 128 or 256
  // MPEG-7 Colour Layout: coefficients kept per channel after the zigzag scan (seed 002: 28/15/15)
  int colourLayoutY = 28;
  int colourLayoutCb = 15;
  int colourLayoutCr = 15;
  // MPEG-7 Edge Histogram
  int edgeBlocks = 1100;        ///< image blocks wanted over the crop (MPEG-7: 1100)
  float edgeThreshold = 11.0f;  ///< minimum edge strength on 0..255 grey (MPEG-7 XM: 11)
  // 3D shape measures
  float meshMaxEdgeMetres = 0.02f;   ///< depth-grid neighbours farther apart are not connected
  float normalRadiusMetres = 0.01f;  ///< normals by PCA over the depth-grid window of about this radius
  float symmetryToleranceMetres = 0.01f;  ///< reflected points farther than this count as unmatched

  /// InvalidArgumentError naming the first setting out of range.
  void validate() const;
};

/// The vector length of `kind` under `settings` (throws what validate() throws).
int descriptorLength(DescriptorKind kind, const DescriptorSettings& settings);
/// Column names of that vector, e.g. hod_0..hod_40, shape_compactness (ARFF/CSV headers).
std::vector<std::string> descriptorColumnNames(DescriptorKind kind, const DescriptorSettings& settings);

/// What describeObject() returns: always descriptorLength() finite values.
struct Description {
  std::vector<float> values;
  bool available = true;  ///< false: the object lacks the data (values are all 0, note says why)
  std::string note;       ///< empty when available
};

/// One descriptor of one object. `codebook` is needed by DenseSift only (InvalidArgumentError
/// without it, or when its word count differs from settings.codebookWords). Malformed objects
/// (mask or crop of the wrong type or size) throw InvalidArgumentError naming the object.
Description describeObject(const SegmentedObject& object, DescriptorKind kind,
                           const DescriptorSettings& settings, const Codebook* codebook = nullptr);

/// describeObject(...).values.
std::vector<float> describe(const SegmentedObject& object, DescriptorKind kind,
                            const DescriptorSettings& settings, const Codebook* codebook = nullptr);

/// "hod,sd,hs" -> those kinds in that order (names as parseDescriptorKind; a kind named twice
/// or an empty list is an InvalidArgumentError).
std::vector<DescriptorKind> parseDescriptorKinds(const std::string& commaSeparated);

/// Several kinds of one object, in the order asked: what a classifier's row is made of.
struct ObjectDescription {
  std::vector<DescriptorKind> kinds;
  std::vector<Description> parts;  ///< one per kind
  /// Every part's values one after the other (length: sum of descriptorLength()).
  std::vector<float> concatenated() const;
  /// The kinds whose part is not available (for a classifier's "dropped" report).
  std::vector<DescriptorKind> unavailable() const;
};
ObjectDescription describeAll(const SegmentedObject& object, const std::vector<DescriptorKind>& kinds,
                              const DescriptorSettings& settings, const Codebook* codebook = nullptr);
/// Column names of describeAll(...).concatenated().
std::vector<std::string> descriptorColumnNames(const std::vector<DescriptorKind>& kinds, const DescriptorSettings& settings);

/// Bhattacharyya distance of seed 001, eq. (4): sqrt(1 - sum_i sqrt(a_i b_i)), after scaling
/// each histogram to sum 1. 0 for equal histograms, 1 for disjoint ones; 1 when either sums to
/// 0 (no data). InvalidArgumentError for different lengths, negative or non-finite entries.
float bhattacharyyaDistance(const std::vector<float>& a, const std::vector<float>& b);

}  // namespace tof::objects
