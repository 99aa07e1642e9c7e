#pragma once
// What a per-pixel forest looks at (the first seed, IV-C/D), as plain data saved inside every
// model: feature groups (kind + selection radius), the surface neighbourhood, subsampling, and
// the pool of random node functions the trees choose their splits from.
#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry/surface.h"

namespace tof::features {

enum class FeatureKind : std::uint8_t {
  Texture,          ///< CIELab at query points on the surface plane, offsets in metres (depth-normalised)
  StandardTexture,  ///< CIELab at image-plane offsets in colour pixels (the seed's unnormalised baseline)
  Shape,            ///< curvature and moment invariants at 3D query points, offsets in metres
  Fpfh,             ///< FPFH bins at 3D query points, and chi-squared between two FPFHs
};

enum class Function : std::uint8_t {
  Value, Abs,                               // unary, at p
  Sum, Difference, Product,                 // binary, p and q
  AbsSum, AbsDifference, AbsProduct,
  ChiSquared,                               // FPFH(p) vs FPFH(q)
};

struct FeatureGroup {
  FeatureKind kind = FeatureKind::Texture;
  /// Selection radius r_sel: metres, or for StandardTexture half the patch side in colour pixels
  /// (8: the seed's 16 x 16 patch).
  double radius = 0.1;
  double share = 1;  ///< relative part of the pool drawn from this group
};

/// The large-frame choice applies above the SR4000's 176x144 grid (25,344 pixels).
constexpr long kLargeFrameAbovePixels = 50000;
/// The lattice spacings a part named without one gets (`largeFramesFromParts`), metres.
constexpr double kSurfaceLatticeSpacing = 0.01, kFpfhLatticeSpacing = 0.01;

/// How the geometry channels are evaluated on frames of many pixels, so that a frame's cost does
/// not grow with the camera's resolution (docs/forest.md, "Frames of many pixels"). New specs
/// have it on (the surface lattice, FPFH's SPFHs on a lattice, the classified grid): each part was
/// accepted only where the real-frame table kept its class-average accuracy within 0.01 (mean of
/// 3 seeds). Model files written before it read as off; files of 2026-12-16 to 2026-12-22 carry
/// fpfhSpacing 0 (FPFH from the grid) and keep it.
struct LargeFrameGeometry {
  /// Frames of more ToF pixels than this use the choices below; 0: none (what model files
  /// without the field read as, so that they predict exactly as they did).
  long abovePixels = kLargeFrameAbovePixels;
  /// Metres: the exact sphere's window read on a lattice of about this spacing (every k-th row
  /// and column, k from depth; SurfaceEvaluation::latticeSpacing). 0: every pixel.
  double surfaceSpacing = kSurfaceLatticeSpacing;
  /// Metres: FPFH rows on the classified grid as on small frames, their SPFHs only at every k-th
  /// grid pixel, k chosen per frame so that this lattice's cells are about this far apart at the
  /// frame's median depth. 0: an SPFH at every grid pixel, as for small frames.
  double fpfhSpacing = kFpfhLatticeSpacing;
  /// With fpfhSpacing: the lattice points' SPFHs pair with every grid point within the radius
  /// (as dense as on small frames, only fewer SPFHs; part `fpfh-sites`, the default), or with the
  /// lattice's own points only (part `fpfh`, PCL's users' downsampled search surface: faster, but
  /// a 1 cm lattice lost 0.02-0.17 of class average in the real table's depth rows). Model files
  /// without the field read as false.
  bool fpfhSpfhSites = true;
  /// Surface geometry only on the classified (subsampling) grid, whose nearest point the shape
  /// queries read; false: every pixel, the queries searching the full-resolution cloud.
  bool depthOnGrid = true;
  /// The forest's coarse-to-fine walk on these frames (forest::PredictSettings::coarseToFine:
  /// every 2nd grid pixel first, the pixels between coarse pixels of one label take it without a
  /// walk; part `coarse`). Not a feature: the frame's features are the same. Model files without
  /// the field read as false, so that they predict as they did.
  bool coarseToFine = true;

  bool appliesTo(int width, int height) const {
    return abovePixels > 0 && static_cast<long>(width) * static_cast<long>(height) > abovePixels;
  }
  bool operator==(const LargeFrameGeometry& o) const {
    return abovePixels == o.abovePixels && surfaceSpacing == o.surfaceSpacing && fpfhSpacing == o.fpfhSpacing &&
           fpfhSpfhSites == o.fpfhSpfhSites &&
           depthOnGrid == o.depthOnGrid && coarseToFine == o.coarseToFine;
  }
};

/// A large-frame choice from its parts, as users write it (`tofcli train --large-frames`):
/// "off"; "on" (the default choice above); or a comma list of "surface[=METRES]",
/// "fpfh[=METRES]", "fpfh-sites[=METRES]", "grid" and "coarse" (only those parts, spacings kSurfaceLatticeSpacing and
/// kFpfhLatticeSpacing unless given; a part not named is evaluated as on small frames), e.g.
/// "surface,grid,fpfh=0.02". On above kLargeFrameAbovePixels. InvalidArgumentError naming the
/// part otherwise.
LargeFrameGeometry largeFramesFromParts(const std::string& parts);
/// The inverse: "off", or the parts with their spacings ("surface=0.01,fpfh-sites=0.01,grid,coarse").
std::string largeFrameParts(const LargeFrameGeometry& lf);

struct FeatureSpec {
  std::vector<FeatureGroup> groups;
  geometry::SurfaceSettings surface;     ///< neighbourhood of normals, curvature and moment invariants
  LargeFrameGeometry largeFrames;  ///< their evaluation on frames of many pixels
  double fpfhRadius = 0.07;    ///< metres
  int subsampling = 2;         ///< pixels are classified on every n-th row and column
  int poolSize = 2000;         ///< random node functions drawn once; each node tries a subset
  std::uint64_t seed = 1;      ///< draws the pool
  int textureCamera = 0;       ///< colour camera of the rig whose image the texture features read

  void validate() const;  ///< InvalidArgumentError naming the setting
  bool uses(FeatureKind k) const;
  /// "texture 0.1 m + shape 0.07 m", for tables and model cards.
  std::string describe() const;
};

/// Number of channels of a kind: 3 (L, a, b), 4 (curvature, I1, I2, I3) or 33 FPFH bins.
int channelCount(FeatureKind kind);
const char* kindName(FeatureKind kind);
const char* functionName(Function f);
FeatureKind kindFromName(const std::string& name);  ///< InvalidArgumentError for an unknown one
Function functionFromName(const std::string& name);

/// One node function: a channel read at one or two query offsets, combined by `fn`.
struct NodeFunction {
  FeatureKind kind = FeatureKind::Texture;
  std::uint8_t channel = 0;
  Function fn = Function::Value;
  float p[3] = {0, 0, 0};  ///< offsets: metres (Texture: in the surface plane, z unused), pixels (StandardTexture)
  float q[3] = {0, 0, 0};
  bool binary() const { return fn != Function::Value && fn != Function::Abs; }
  bool operator==(const NodeFunction& o) const;
};

/// Draws spec.poolSize node functions from the groups (reproducible from spec.seed).
std::vector<NodeFunction> drawPool(const FeatureSpec& spec);

/// "texture L: |p - q|, p=(0.01,-0.02) q=(...)" for inspection.
std::string describe(const NodeFunction& f);

/// Named configurations: the rows of the seed's Table I ("standard-texture", "texture-0.025",
/// "texture-0.1", "depth-0.07", "texture-depth-0.025", "texture-depth-0.1") and "all".
FeatureSpec presetSpec(const std::string& name);
std::vector<std::string> presetNames();

}  // namespace tof::features
