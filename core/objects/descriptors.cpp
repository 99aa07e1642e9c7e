// describe(): names, settings, lengths, the dispatch to each kind, and the Bhattacharyya
// distance. The kinds themselves: descriptors_seed001.cpp, mpeg7.cpp, shape_measures.cpp.
#include "core/objects/descriptors.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/objects/codebook.h"
#include "core/objects/detail/descriptor_parts.h"

namespace tof::objects {

namespace {

struct KindName {
  DescriptorKind kind;
  const char* name;
};
constexpr KindName kKindNames[] = {
    {DescriptorKind::HistogramOfDepth, "hod"}, {DescriptorKind::ShapeDistribution, "sd"},
    {DescriptorKind::HueSaturation, "hs"},     {DescriptorKind::DenseSift, "dsift"},
    {DescriptorKind::ScalableColour, "scd"},   {DescriptorKind::ColourLayout, "cld"},
    {DescriptorKind::EdgeHistogram, "ehd"},    {DescriptorKind::HuMoments, "hu"},
    {DescriptorKind::ShapeMeasures, "shape"},
};

void requireRange(const char* name, double value, double lo, double hi) {
  if (!std::isfinite(value) || value < lo || value > hi)
    throw InvalidArgumentError("descriptor setting " + std::string(name) + " = " + std::to_string(value) +
                               " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

}  // namespace

const std::vector<DescriptorKind>& allDescriptorKinds() {
  static const std::vector<DescriptorKind> kinds = [] {
    std::vector<DescriptorKind> v;
    for (const auto& k : kKindNames) v.push_back(k.kind);
    return v;
  }();
  return kinds;
}

std::string descriptorName(DescriptorKind kind) {
  for (const auto& k : kKindNames)
    if (k.kind == kind) return k.name;
  throw InvalidArgumentError("unknown descriptor kind " + std::to_string(static_cast<int>(kind)));
}

std::string descriptorNames(const std::vector<DescriptorKind>& kinds) {
  std::string s;
  for (DescriptorKind k : kinds) s += (s.empty() ? "" : ",") + descriptorName(k);
  return s;
}

DescriptorKind parseDescriptorKind(const std::string& name) {
  std::string lower = name;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  std::string all;
  for (const auto& k : kKindNames) {
    if (lower == k.name) return k.kind;
    all += (all.empty() ? "" : ", ") + std::string(k.name);
  }
  throw InvalidArgumentError("unknown descriptor '" + name + "' (known: " + all + ")");
}

bool isHistogramDescriptor(DescriptorKind kind) {
  return kind == DescriptorKind::HistogramOfDepth || kind == DescriptorKind::ShapeDistribution ||
         kind == DescriptorKind::HueSaturation || kind == DescriptorKind::DenseSift;
}

bool usesColour(DescriptorKind kind) {
  return kind == DescriptorKind::HueSaturation || kind == DescriptorKind::DenseSift ||
         kind == DescriptorKind::ScalableColour || kind == DescriptorKind::ColourLayout ||
         kind == DescriptorKind::EdgeHistogram;
}

void DescriptorSettings::validate() const {
  requireRange("hodBinMetres", hodBinMetres, 1e-5, 1.0);
  requireRange("hodBins", hodBins, 1, 100000);
  if (hodBins % 2 == 0)
    throw InvalidArgumentError("descriptor setting hodBins = " + std::to_string(hodBins) +
                               " must be odd (the mean depth sits in the middle bin)");
  requireRange("sdDecimation", sdDecimation, 1, 1000000);
  requireRange("sdBinMetres", sdBinMetres, 1e-5, 10.0);
  requireRange("sdBins", sdBins, 1, 100000);
  requireRange("hueBins", hueBins, 1, 360);
  requireRange("saturationBins", saturationBins, 1, 256);
  requireRange("siftStep", siftStep, 1, 4096);
  requireRange("siftPatchSize", siftPatchSize, 2, 4096);
  requireRange("siftPatchMetres", siftPatchMetres, 0.0, 10.0);
  requireRange("codebookWords", codebookWords, 1, 1000000);
  const int sc = scalableColourCoefficients;
  if (sc != 16 && sc != 32 && sc != 64 && sc != 128 && sc != 256)
    throw InvalidArgumentError("descriptor setting scalableColourCoefficients = " + std::to_string(sc) +
                               " must be 16, 32, 64, 128 or 256");
  requireRange("colourLayoutY", colourLayoutY, 1, 64);
  requireRange("colourLayoutCb", colourLayoutCb, 1, 64);
  requireRange("colourLayoutCr", colourLayoutCr, 1, 64);
  requireRange("edgeBlocks", edgeBlocks, 1, 10000000);
  requireRange("edgeThreshold", edgeThreshold, 0.0, 2000.0);
  requireRange("meshMaxEdgeMetres", meshMaxEdgeMetres, 1e-5, 10.0);
  requireRange("normalRadiusMetres", normalRadiusMetres, 1e-4, 1.0);
  requireRange("symmetryToleranceMetres", symmetryToleranceMetres, 1e-5, 10.0);
}

int descriptorLength(DescriptorKind kind, const DescriptorSettings& s) {
  s.validate();
  switch (kind) {
    case DescriptorKind::HistogramOfDepth: return s.hodBins;
    case DescriptorKind::ShapeDistribution: return s.sdBins;
    case DescriptorKind::HueSaturation: return s.hueBins * s.saturationBins;
    case DescriptorKind::DenseSift: return s.codebookWords;
    case DescriptorKind::ScalableColour: return s.scalableColourCoefficients;
    case DescriptorKind::ColourLayout: return s.colourLayoutY + s.colourLayoutCb + s.colourLayoutCr;
    case DescriptorKind::EdgeHistogram: return 80;
    case DescriptorKind::HuMoments: return 7;
    case DescriptorKind::ShapeMeasures: return 4;
  }
  throw InvalidArgumentError("unknown descriptor kind " + std::to_string(static_cast<int>(kind)));
}

std::vector<std::string> descriptorColumnNames(DescriptorKind kind, const DescriptorSettings& s) {
  const int n = descriptorLength(kind, s);
  const std::string base = descriptorName(kind);
  std::vector<std::string> names;
  names.reserve(static_cast<size_t>(n));
  if (kind == DescriptorKind::ShapeMeasures) {
    return {"shape_compactness", "shape_symmetry", "shape_local_convexity", "shape_smoothness"};
  }
  if (kind == DescriptorKind::HueSaturation) {
    for (int h = 0; h < s.hueBins; ++h)
      for (int sat = 0; sat < s.saturationBins; ++sat)
        names.push_back("hs_h" + std::to_string(h) + "_s" + std::to_string(sat));
    return names;
  }
  if (kind == DescriptorKind::ColourLayout) {
    for (int i = 0; i < s.colourLayoutY; ++i) names.push_back("cld_y" + std::to_string(i));
    for (int i = 0; i < s.colourLayoutCb; ++i) names.push_back("cld_cb" + std::to_string(i));
    for (int i = 0; i < s.colourLayoutCr; ++i) names.push_back("cld_cr" + std::to_string(i));
    return names;
  }
  if (kind == DescriptorKind::EdgeHistogram) {
    static const char* types[] = {"vertical", "horizontal", "diag45", "diag135", "nondirectional"};
    for (int sub = 0; sub < 16; ++sub)
      for (const char* t : types) names.push_back("ehd_" + std::to_string(sub / 4) + std::to_string(sub % 4) + "_" + t);
    return names;
  }
  for (int i = 0; i < n; ++i) names.push_back(base + "_" + std::to_string(i));
  return names;
}

Description describeObject(const SegmentedObject& object, DescriptorKind kind, const DescriptorSettings& settings,
                           const Codebook* codebook) {
  const int length = descriptorLength(kind, settings);  // validates the settings
  Description d;
  switch (kind) {
    case DescriptorKind::HistogramOfDepth: d = detail::histogramOfDepth(object, settings); break;
    case DescriptorKind::ShapeDistribution: d = detail::shapeDistribution(object, settings); break;
    case DescriptorKind::HueSaturation: d = detail::hueSaturation(object, settings); break;
    case DescriptorKind::DenseSift: d = detail::denseSiftWords(object, settings, codebook); break;
    case DescriptorKind::ScalableColour: d = detail::scalableColour(object, settings); break;
    case DescriptorKind::ColourLayout: d = detail::colourLayout(object, settings); break;
    case DescriptorKind::EdgeHistogram: d = detail::edgeHistogram(object, settings); break;
    case DescriptorKind::HuMoments: d = detail::huMoments(object, settings); break;
    case DescriptorKind::ShapeMeasures: d = detail::shapeMeasures(object, settings); break;
  }
  // The contract, checked here once for every kind: the length, and no NaN or infinity.
  if (static_cast<int>(d.values.size()) != length)
    throw Error("internal: descriptor " + descriptorName(kind) + " of " + detail::objectName(object) + " has " +
                std::to_string(d.values.size()) + " values, not " + std::to_string(length));
  for (const float v : d.values)
    if (!std::isfinite(v))
      return detail::noData(object, length, descriptorName(kind) + ": non-finite value in the input data");
  return d;
}

std::vector<float> describe(const SegmentedObject& object, DescriptorKind kind, const DescriptorSettings& settings,
                            const Codebook* codebook) {
  return describeObject(object, kind, settings, codebook).values;
}

std::vector<DescriptorKind> parseDescriptorKinds(const std::string& list) {
  std::vector<DescriptorKind> kinds;
  size_t start = 0;
  while (start <= list.size()) {
    const size_t end = std::min(list.find(',', start), list.size());
    std::string name = list.substr(start, end - start);
    name.erase(0, name.find_first_not_of(" \t"));
    name.erase(name.find_last_not_of(" \t") + 1);
    if (!name.empty()) {
      const DescriptorKind k = parseDescriptorKind(name);
      if (std::find(kinds.begin(), kinds.end(), k) != kinds.end())
        throw InvalidArgumentError("descriptor '" + name + "' named twice in '" + list + "'");
      kinds.push_back(k);
    }
    start = end + 1;
  }
  if (kinds.empty()) throw InvalidArgumentError("no descriptor named in '" + list + "'");
  return kinds;
}

std::vector<float> ObjectDescription::concatenated() const {
  std::vector<float> all;
  for (const Description& d : parts) all.insert(all.end(), d.values.begin(), d.values.end());
  return all;
}

std::vector<DescriptorKind> ObjectDescription::unavailable() const {
  std::vector<DescriptorKind> out;
  for (size_t i = 0; i < parts.size() && i < kinds.size(); ++i)
    if (!parts[i].available) out.push_back(kinds[i]);
  return out;
}

ObjectDescription describeAll(const SegmentedObject& object, const std::vector<DescriptorKind>& kinds,
                              const DescriptorSettings& settings, const Codebook* codebook) {
  ObjectDescription d;
  d.kinds = kinds;
  for (DescriptorKind k : kinds) d.parts.push_back(describeObject(object, k, settings, codebook));
  return d;
}

std::vector<std::string> descriptorColumnNames(const std::vector<DescriptorKind>& kinds, const DescriptorSettings& settings) {
  std::vector<std::string> names;
  for (DescriptorKind k : kinds) {
    const std::vector<std::string> n = descriptorColumnNames(k, settings);
    names.insert(names.end(), n.begin(), n.end());
  }
  return names;
}

float bhattacharyyaDistance(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size())
    throw InvalidArgumentError("Bhattacharyya distance of histograms of different lengths (" +
                               std::to_string(a.size()) + " and " + std::to_string(b.size()) + ")");
  double sa = 0, sb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(a[i]) || !std::isfinite(b[i]) || a[i] < 0 || b[i] < 0)
      throw InvalidArgumentError("Bhattacharyya distance: bin " + std::to_string(i) + " is negative or not finite (" +
                                 std::to_string(a[i]) + ", " + std::to_string(b[i]) + ")");
    sa += a[i];
    sb += b[i];
  }
  if (sa <= 0 || sb <= 0) return 1.0f;
  double bc = 0;
  for (size_t i = 0; i < a.size(); ++i) bc += std::sqrt(static_cast<double>(a[i]) * static_cast<double>(b[i]));
  bc /= std::sqrt(sa * sb);
  return static_cast<float>(std::sqrt(std::max(0.0, 1.0 - bc)));
}

namespace detail {

std::string objectName(const SegmentedObject& object) { return "object " + std::to_string(object.id); }

Description noData(const SegmentedObject& object, int length, const std::string& note) {
  Description d;
  d.values.assign(static_cast<size_t>(length), 0.0f);
  d.available = false;
  d.note = objectName(object) + ": " + note;
  return d;
}

void normaliseToSumOne(std::vector<float>& v) {
  double sum = 0;
  for (float x : v) sum += x;
  if (sum <= 0) return;
  for (float& x : v) x = static_cast<float>(x / sum);
}

std::vector<cv::Vec3f> finitePoints(const SegmentedObject& object) {
  std::vector<cv::Vec3f> pts;
  if (object.cloud.empty()) return pts;
  if (object.cloud.type() != CV_32FC3)
    throw InvalidArgumentError(objectName(object) + ": cloud must be CV_32FC3 (points in metres)");
  const cv::Mat c = object.cloud.isContinuous() ? object.cloud : object.cloud.clone();
  const auto* p = c.ptr<cv::Vec3f>();
  const size_t n = c.total();
  pts.reserve(n);
  for (size_t i = 0; i < n; ++i)
    if (std::isfinite(p[i][0]) && std::isfinite(p[i][1]) && std::isfinite(p[i][2])) pts.push_back(p[i]);
  return pts;
}

bool hasColour(const SegmentedObject& object) {
  if (object.colourCrop.empty()) return false;
  if (object.colourCrop.type() != CV_8UC3)
    throw InvalidArgumentError(objectName(object) + ": colour crop must be CV_8UC3 (BGR)");
  if (object.colourMask.empty()) return false;
  if (object.colourMask.type() != CV_8UC1 || object.colourMask.size() != object.colourCrop.size())
    throw InvalidArgumentError(objectName(object) + ": colour mask must be CV_8UC1 of the crop's size (" +
                               std::to_string(object.colourCrop.cols) + "x" + std::to_string(object.colourCrop.rows) + ")");
  return cv::countNonZero(object.colourMask) > 0;
}

}  // namespace detail
}  // namespace tof::objects
