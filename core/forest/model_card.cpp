#include "core/forest/model_card.h"

#include "core/forest/sharded_training.h"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace tof::forest {

std::string modelCardMarkdown(const PixelModel& m, const std::string& modelFile, const evaluation::ConfusionMatrix* ev) {
  return modelCardMarkdown(m, m.provenance, modelFile, ev);
}

std::string modelCardMarkdown(const PixelModel& m, const Provenance& p, const std::string& modelFile,
                              const evaluation::ConfusionMatrix* ev) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(3);
  o << "# Model card: " << modelFile << "\n\n"
    << "A per-pixel random forest (Stückler & Behnke) for ToF + colour frames, written by " << (p.software.empty() ? "ToF Workbench" : p.software)
    << " on " << p.createdUtc << ". Apply it with `tofcli predict " << modelFile << " RECORDING -o OUT`.\n\n"
    << "## Classes\n\n| index | id | name | colour |\n|---|---|---|---|\n";
  for (size_t i = 0; i < m.classes.size(); ++i) {
    const labels::ClassInfo& c = m.classes.classes()[i];
    char hex[8];
    std::snprintf(hex, sizeof hex, "#%02x%02x%02x", c.colour.r, c.colour.g, c.colour.b);
    o << "| " << i << " | " << c.id << " | " << c.name << " | " << hex << " |\n";
  }
  const ForestSettings& f = m.forestSettings;
  o << "\n## Features and forest\n\n"
    << "- features: " << m.spec.describe() << "; surface neighbourhood " << m.spec.surface.radius << " m ("
    << (m.spec.surface.neighbourhood == geometry::Neighbourhood::Exact ? "exact sphere" : "integral image") << "), subsampling "
    << m.spec.subsampling << ", pool of " << m.spec.poolSize << " node functions (seed " << m.spec.seed << "), "
    << m.functions.size() << " used by the trees\n";
  const auto& lf = m.spec.largeFrames;
  if (lf.abovePixels > 0)
    o << "- frames of more than " << lf.abovePixels << " pixels (" << features::largeFrameParts(lf) << "): surface sphere "
      << (lf.surfaceSpacing > 0 ? "read on a " + std::to_string(lf.surfaceSpacing) + " m lattice" : "at every pixel of its window")
      << ", FPFH neighbours "
      << (lf.fpfhSpacing > 0 ? std::string(lf.fpfhSpfhSites ? "summed over SPFHs on a " : "from a ") + std::to_string(lf.fpfhSpacing) + " m lattice"
                             : "from the classified grid")
      << ", surface and shape queries " << (lf.depthOnGrid ? "on the classified grid" : "on every pixel") << ", the forest at "
      << (lf.coarseToFine ? "every 2nd grid pixel first, coarse to fine" : "every grid pixel") << "\n";
  o
    << "- preprocessing: amplitude " << (m.preprocess.amplitudeFilter ? ">= " + std::to_string(static_cast<int>(m.preprocess.minAmplitude)) : "off")
    << ", median " << (m.preprocess.medianFilter ? std::to_string(m.preprocess.medianSize) + "x" + std::to_string(m.preprocess.medianSize) : "off")
    << ", jump edges " << (m.preprocess.jumpEdgeFilter ? "< " + std::to_string(m.preprocess.jumpEdgeAngleDeg) + " deg" : "off") << "\n"
    << "- forest: " << f.trees << " trees, depth " << f.maxDepth << ", " << 100 * f.sampleFraction << " % of the pixels per tree, "
    << f.candidateFeatures << " functions and "
    << (f.thresholdSearch == forest::ThresholdSearch::Histogram
            ? "every edge of " + std::to_string(f.histogramBins) + " quantile bins"
            : std::to_string(f.thresholds) + " random thresholds")
    << " per node, at least " << f.minSamplesLeaf
    << " pixel(s) per leaf, " << (f.balanceClasses ? "inverse-frequency class weights" : "unweighted") << ", "
    << (f.growth == Growth::DepthFirst ? "depth first" : "breadth first") << ", seed " << f.seed << "\n\n"
    << "## Training data\n\n"
    << "- " << p.trainingPixels << " labelled pixels from " << p.trainingFrames << " frame(s), " << p.trainingSeconds << " s\n"
    << "- data digest ("
    << (p.dataDigest.rfind(kFrameDataDigestPrefix, 0) == 0
            ? "XXH3-64 of the frames' XXH3-64 of their feature rows, each seeded with that of their labels"
            : p.dataDigest.rfind(kDataDigestPrefix, 0) == 0 ? "XXH3-64 of the feature matrix, seeded with that of the labels"
                                                            : "FNV-1a 64 of labels and feature matrix")
    << "): `" << p.dataDigest << "`\n";
  for (const auto& s : p.sources) o << "- source: " << s << "\n";
  if (std::isfinite(p.oobAccuracy))
    o << "- out-of-bag accuracy of the training pixels: " << p.oobAccuracy << " (class average " << p.oobClassAverage
      << "; optimistic: neighbouring pixels are alike)\n";
  if (!p.heldOut.empty()) {
    o << "\n## Held-out frames\n\n| figure | value |\n|---|---|\n";
    for (const auto& [k, v] : p.heldOut) o << "| " << k << " | " << v << " |\n";
  }
  if (ev) {
    const evaluation::Metrics r = evaluation::computeMetrics(*ev);
    auto fmt = [](double v) {
      std::ostringstream s;
      if (std::isfinite(v)) s << std::fixed << std::setprecision(3) << v;
      else s << "-";
      return s.str();
    };
    o << "\n## Evaluation\n\n" << r.pixels << " pixels.\n\n| | global | class average |\n|---|---|---|\n"
      << "| with background | " << fmt(r.globalAccuracy) << " | " << fmt(r.averageAccuracy) << " |\n"
      << "| without background | " << fmt(r.globalAccuracyNoBackground) << " | " << fmt(r.averageAccuracyNoBackground) << " |\n\n"
      << "| class | accuracy | IoU |\n|---|---|---|\n";
    for (int c = 0; c < ev->size(); ++c)
      o << "| " << ev->classes().classes()[static_cast<size_t>(c)].name << " | " << fmt(r.classAccuracy[static_cast<size_t>(c)]) << " | "
        << fmt(r.iou[static_cast<size_t>(c)]) << " |\n";
    o << "\nConfusion (rows: truth, columns: predicted)\n\n| |";
    for (const labels::ClassInfo& c : ev->classes().classes()) o << " " << c.name << " |";
    o << "\n|---|";
    for (int c = 0; c < ev->size(); ++c) o << "---|";
    o << "\n";
    for (int t = 0; t < ev->size(); ++t) {
      o << "| " << ev->classes().classes()[static_cast<size_t>(t)].name << " |";
      for (int q = 0; q < ev->size(); ++q) o << " " << ev->at(t, q) << " |";
      o << "\n";
    }
  }
  return o.str();
}

}  // namespace tof::forest
