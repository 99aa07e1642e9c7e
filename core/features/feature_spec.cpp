#include "core/features/feature_spec.h"

#include <cmath>
#include <cstdlib>
#include <random>
#include <sstream>

#include "core/error/errors.h"
#include "core/geometry/fpfh.h"

namespace tof::features {

int channelCount(FeatureKind k) {
  switch (k) {
    case FeatureKind::Texture:
    case FeatureKind::StandardTexture: return 3;
    case FeatureKind::Shape: return 4;
    case FeatureKind::Fpfh: return geometry::kFpfhBins;
  }
  return 0;
}

const char* kindName(FeatureKind k) {
  switch (k) {
    case FeatureKind::Texture: return "texture";
    case FeatureKind::StandardTexture: return "standard-texture";
    case FeatureKind::Shape: return "shape";
    case FeatureKind::Fpfh: return "fpfh";
  }
  return "?";
}

const char* functionName(Function f) {
  switch (f) {
    case Function::Value: return "value";
    case Function::Abs: return "abs";
    case Function::Sum: return "sum";
    case Function::Difference: return "difference";
    case Function::Product: return "product";
    case Function::AbsSum: return "abs-sum";
    case Function::AbsDifference: return "abs-difference";
    case Function::AbsProduct: return "abs-product";
    case Function::ChiSquared: return "chi-squared";
  }
  return "?";
}

FeatureKind kindFromName(const std::string& n) {
  for (auto k : {FeatureKind::Texture, FeatureKind::StandardTexture, FeatureKind::Shape, FeatureKind::Fpfh})
    if (n == kindName(k)) return k;
  throw InvalidArgumentError("unknown feature kind '" + n + "' (texture, standard-texture, shape, fpfh)");
}

Function functionFromName(const std::string& n) {
  for (int i = 0; i <= static_cast<int>(Function::ChiSquared); ++i)
    if (n == functionName(static_cast<Function>(i))) return static_cast<Function>(i);
  throw InvalidArgumentError("unknown node function '" + n + "'");
}

bool NodeFunction::operator==(const NodeFunction& o) const {
  for (int i = 0; i < 3; ++i)
    if (p[i] != o.p[i] || q[i] != o.q[i]) return false;
  return kind == o.kind && channel == o.channel && fn == o.fn;
}

void FeatureSpec::validate() const {
  if (groups.empty()) throw InvalidArgumentError("the feature specification has no feature group");
  for (const auto& g : groups) {
    if (g.kind == FeatureKind::StandardTexture) {
      if (!(g.radius >= 1 && g.radius <= 200))
        throw InvalidArgumentError("the standard-texture half patch must be 1..200 pixels, not " + std::to_string(g.radius));
    } else if (!(g.radius > 0.001 && g.radius <= 2)) {
      throw InvalidArgumentError(std::string("the ") + kindName(g.kind) + " selection radius must be in (0.001, 2] m, not " +
                                 std::to_string(g.radius));
    }
    if (!(g.share > 0)) throw InvalidArgumentError("a feature group's share must be positive");
  }
  surface.validate();
  if (uses(FeatureKind::Fpfh) && !(fpfhRadius > 0.001 && fpfhRadius <= 2))
    throw InvalidArgumentError("the FPFH radius must be in (0.001, 2] m, not " + std::to_string(fpfhRadius));
  if (largeFrames.abovePixels < 0) throw InvalidArgumentError("the large-frame pixel count must not be negative");
  if (!(largeFrames.surfaceSpacing >= 0 && largeFrames.surfaceSpacing <= 0.5))
    throw InvalidArgumentError("the large-frame surface lattice spacing must be 0..0.5 m, not " + std::to_string(largeFrames.surfaceSpacing));
  if (!(largeFrames.fpfhSpacing >= 0 && largeFrames.fpfhSpacing <= 0.5))
    throw InvalidArgumentError("the large-frame FPFH lattice spacing must be 0..0.5 m, not " + std::to_string(largeFrames.fpfhSpacing));
  if (subsampling < 1 || subsampling > 16) throw InvalidArgumentError("subsampling must be 1..16, not " + std::to_string(subsampling));
  if (poolSize < 1 || poolSize > 100000) throw InvalidArgumentError("the node-function pool must hold 1..100000 functions");
  if (textureCamera < 0) throw InvalidArgumentError("the texture camera index must not be negative");
}

LargeFrameGeometry largeFramesFromParts(const std::string& parts) {
  LargeFrameGeometry lf;
  if (parts == "on") return lf;
  if (parts == "off") {
    lf.abovePixels = 0;
    return lf;
  }
  lf.surfaceSpacing = 0, lf.fpfhSpacing = 0, lf.fpfhSpfhSites = false, lf.depthOnGrid = false, lf.coarseToFine = false;
  std::stringstream list(parts);
  std::string part;
  bool any = false;
  while (std::getline(list, part, ',')) {
    const auto eq = part.find('=');
    const std::string name = part.substr(0, eq);
    double spacing = -1;
    if (eq != std::string::npos) {
      const std::string value = part.substr(eq + 1);
      char* end = nullptr;
      spacing = std::strtod(value.c_str(), &end);
      if (value.empty() || *end != '\0' || !(spacing > 0 && spacing <= 0.5))
        throw InvalidArgumentError("the large-frame part '" + part + "' needs a spacing in (0, 0.5] metres after '='");
    }
    if (name == "surface") {
      lf.surfaceSpacing = spacing > 0 ? spacing : kSurfaceLatticeSpacing;
    } else if (name == "fpfh" || name == "fpfh-sites") {
      lf.fpfhSpacing = spacing > 0 ? spacing : kFpfhLatticeSpacing;
      lf.fpfhSpfhSites = name == "fpfh-sites";
    } else if (name == "grid" && eq == std::string::npos) {
      lf.depthOnGrid = true;
    } else if (name == "coarse" && eq == std::string::npos) {
      lf.coarseToFine = true;
    } else {
      throw InvalidArgumentError("unknown large-frame part '" + part +
                                 "': write off, on, or a comma list of surface[=METRES], fpfh[=METRES], fpfh-sites[=METRES], grid and coarse");
    }
    any = true;
  }
  if (!any) throw InvalidArgumentError("no large-frame part given: write off, on, or e.g. surface=0.02,fpfh,grid");
  return lf;
}

std::string largeFrameParts(const LargeFrameGeometry& lf) {
  if (lf.abovePixels <= 0) return "off";
  std::ostringstream s;
  const char* sep = "";
  if (lf.surfaceSpacing > 0) s << "surface=" << lf.surfaceSpacing, sep = ",";
  if (lf.fpfhSpacing > 0) s << sep << (lf.fpfhSpfhSites ? "fpfh-sites=" : "fpfh=") << lf.fpfhSpacing, sep = ",";
  if (lf.depthOnGrid) s << sep << "grid", sep = ",";
  if (lf.coarseToFine) s << sep << "coarse", sep = ",";
  const std::string out = s.str();
  return out.empty() ? "off" : out;
}

bool FeatureSpec::uses(FeatureKind k) const {
  for (const auto& g : groups)
    if (g.kind == k) return true;
  return false;
}

std::string FeatureSpec::describe() const {
  std::ostringstream s;
  for (size_t i = 0; i < groups.size(); ++i) {
    if (i) s << " + ";
    s << kindName(groups[i].kind) << ' ' << groups[i].radius << (groups[i].kind == FeatureKind::StandardTexture ? " px" : " m");
  }
  return s.str();
}

std::vector<NodeFunction> drawPool(const FeatureSpec& spec) {
  spec.validate();
  std::mt19937_64 rng(spec.seed);
  std::vector<double> shares;
  for (const auto& g : spec.groups) shares.push_back(g.share);
  std::discrete_distribution<int> pickGroup(shares.begin(), shares.end());
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::vector<NodeFunction> pool;
  pool.reserve(static_cast<size_t>(spec.poolSize));
  auto offset = [&](const FeatureGroup& g, float o[3]) {
    const float r = static_cast<float>(g.radius);
    switch (g.kind) {
      case FeatureKind::StandardTexture:  // integer pixel offsets in the patch [-r, r)
        o[0] = std::floor(unit(rng) * r), o[1] = std::floor(unit(rng) * r), o[2] = 0;
        return;
      case FeatureKind::Texture:  // uniform in the disc of radius r on the surface plane
        do o[0] = unit(rng), o[1] = unit(rng); while (o[0] * o[0] + o[1] * o[1] > 1);
        o[0] *= r, o[1] *= r, o[2] = 0;
        return;
      default:  // uniform in the ball of radius r
        do o[0] = unit(rng), o[1] = unit(rng), o[2] = unit(rng); while (o[0] * o[0] + o[1] * o[1] + o[2] * o[2] > 1);
        o[0] *= r, o[1] *= r, o[2] *= r;
    }
  };
  for (int i = 0; i < spec.poolSize; ++i) {
    const FeatureGroup& g = spec.groups[static_cast<size_t>(pickGroup(rng))];
    NodeFunction f;
    f.kind = g.kind;
    f.channel = static_cast<std::uint8_t>(std::uniform_int_distribution<int>(0, channelCount(g.kind) - 1)(rng));
    // Functions: unary (value, abs) and the six binary ones; FPFH adds chi-squared, drawn as
    // often as a bin comparison.
    const int kinds = g.kind == FeatureKind::Fpfh ? 9 : 8;
    f.fn = static_cast<Function>(std::uniform_int_distribution<int>(0, kinds - 1)(rng));
    offset(g, f.p);
    if (f.binary()) offset(g, f.q);
    pool.push_back(f);
  }
  return pool;
}

std::string describe(const NodeFunction& f) {
  std::ostringstream s;
  s << kindName(f.kind);
  if (f.fn != Function::ChiSquared) s << '[' << static_cast<int>(f.channel) << ']';
  s << ' ' << functionName(f.fn) << " p=(" << f.p[0] << ',' << f.p[1] << ',' << f.p[2] << ')';
  if (f.binary()) s << " q=(" << f.q[0] << ',' << f.q[1] << ',' << f.q[2] << ')';
  return s.str();
}

std::vector<std::string> presetNames() {
  return {"standard-texture", "texture-0.025", "texture-0.1", "depth-0.07", "texture-depth-0.025", "texture-depth-0.1", "all"};
}

FeatureSpec presetSpec(const std::string& name) {
  FeatureSpec s;
  s.surface.radius = 0.07;
  s.fpfhRadius = 0.07;
  const FeatureGroup shape{FeatureKind::Shape, 0.07, 1}, fpfh{FeatureKind::Fpfh, 0.07, 1};
  if (name == "standard-texture") s.groups = {{FeatureKind::StandardTexture, 8, 1}};
  else if (name == "texture-0.025") s.groups = {{FeatureKind::Texture, 0.025, 1}};
  else if (name == "texture-0.1") s.groups = {{FeatureKind::Texture, 0.1, 1}};
  else if (name == "depth-0.07") s.groups = {shape, fpfh};
  else if (name == "texture-depth-0.025") s.groups = {{FeatureKind::Texture, 0.025, 2}, shape, fpfh};
  else if (name == "texture-depth-0.1") s.groups = {{FeatureKind::Texture, 0.1, 2}, shape, fpfh};
  else if (name == "all") s.groups = {{FeatureKind::Texture, 0.1, 2}, {FeatureKind::StandardTexture, 8, 1}, shape, fpfh};
  else {
    std::string known;
    for (const auto& n : presetNames()) known += (known.empty() ? "" : ", ") + n;
    throw InvalidArgumentError("unknown feature preset '" + name + "' (" + known + ")");
  }
  return s;
}

}  // namespace tof::features
