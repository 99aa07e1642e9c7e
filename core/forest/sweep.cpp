#include "core/forest/sweep.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/error/errors.h"
#include "core/features/recording_features.h"
#include "core/forest/model_history.h"

namespace tof::forest {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

const std::vector<SweepParameterInfo>& table() {
  static const std::vector<SweepParameterInfo> t = {
      {"trees", "trees of the forest", "1..1000", true, false},
      {"max-depth", "maximum depth of a tree", "1..64", true, false},
      {"fraction", "fraction of the training pixels drawn for each tree (pixels per tree)", "(0, 1]", true, false},
      {"candidates", "node functions tried per node", "1 or more", true, false},
      {"thresholds", "random thresholds tried per node function", "1 or more", true, false},
      {"bins", "quantile bins per node function (histogram threshold search)", "2..256", true, false},
      {"min-leaf", "minimum pixels per leaf", "1 or more", true, false},
      {"pool", "random node functions the trees choose from", "1..100000", true, false},
      {"subsampling", "classify every n-th pixel in both directions", "1..16", true, true},
      {"features", "feature preset", "a preset name", false, true},
      {"radius", "surface neighbourhood radius (normals, curvature, moment invariants), metres", "(0.0005, 2)", true, true},
      {"fpfh-radius", "FPFH radius, metres", "(0.001, 2]", true, true},
      {"texture-radius", "selection radius of the texture groups, metres", "(0.001, 2]", true, false},
      {"neighbourhood", "surface neighbourhood method", "exact or integral-image", false, true},
  };
  return t;
}

int parseInt(const std::string& parameter, const std::string& v) {
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno == ERANGE || x < -1000000000L || x > 1000000000L)
    throw InvalidArgumentError("sweep parameter " + parameter + ": '" + v + "' is not a whole number");
  return static_cast<int>(x);
}

double parseDouble(const std::string& parameter, const std::string& v) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(x))
    throw InvalidArgumentError("sweep parameter " + parameter + ": '" + v + "' is not a number");
  return x;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

/// What frame preparation depends on (features::prepareFrame reads these): points with the same
/// key share prepared frames.
std::string preparationKey(const TrainingSettings& s) {
  const features::FeatureSpec& f = s.features;
  std::ostringstream k;
  k.precision(17);
  const bool fpfh = f.uses(features::FeatureKind::Fpfh);
  const bool texture = f.uses(features::FeatureKind::Texture) || f.uses(features::FeatureKind::StandardTexture);
  k << "surface " << f.surface.radius << ' ' << static_cast<int>(f.surface.neighbourhood) << ' ' << f.surface.minNeighbours << ' '
    << f.surface.maxWindowHalf << " fpfh " << fpfh << ' ' << (fpfh ? f.fpfhRadius : 0) << " texture " << texture << ' '
    << (texture ? f.textureCamera : 0) << " sub " << f.subsampling << " large " << f.largeFrames.abovePixels << ' '
    << f.largeFrames.surfaceSpacing << ' ' << f.largeFrames.fpfhSpacing << ' ' << f.largeFrames.fpfhSpfhSites << ' '
    << f.largeFrames.depthOnGrid;
  const preprocess::PreprocessSettings& p = s.preprocess;
  k << " pre " << p.amplitudeFilter << ' ' << p.minAmplitude << ' ' << p.medianFilter << ' ' << p.medianSize << ' '
    << p.jumpEdgeFilter << ' ' << p.jumpEdgeAngleDeg;
  return k.str();
}

std::string ordinal(int n) {
  const int h = n % 100, t = n % 10;
  const char* suffix = (h >= 11 && h <= 13) ? "th" : t == 1 ? "st" : t == 2 ? "nd" : t == 3 ? "rd" : "th";
  return std::to_string(n) + suffix;
}

std::string fmt(double v, const char* f = "%.6g") {
  if (!std::isfinite(v)) return "";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

const std::vector<SweepParameterInfo>& sweepParameters() { return table(); }

const SweepParameterInfo& sweepParameter(const std::string& name) {
  std::string n = name;
  if (n == "depth" || n == "max_depth") n = "max-depth";
  if (n == "preset") n = "features";
  if (n == "pixels-per-tree") n = "fraction";
  for (const auto& p : table())
    if (p.name == n) return p;
  std::string known;
  for (const auto& p : table()) known += (known.empty() ? "" : ", ") + p.name;
  throw InvalidArgumentError("there is no sweep parameter '" + name + "' (" + known + ")");
}

void applySweepValue(TrainingSettings& s, const std::string& parameter, const std::string& v) {
  const std::string& p = sweepParameter(parameter).name;
  if (p == "trees") s.forest.trees = parseInt(p, v);
  else if (p == "max-depth") s.forest.maxDepth = parseInt(p, v);
  else if (p == "fraction") s.forest.sampleFraction = parseDouble(p, v);
  else if (p == "candidates") s.forest.candidateFeatures = parseInt(p, v);
  else if (p == "thresholds") s.forest.thresholds = parseInt(p, v);
  else if (p == "bins") {
    s.forest.histogramBins = parseInt(p, v);
    s.forest.thresholdSearch = ThresholdSearch::Histogram;
  } else if (p == "min-leaf") s.forest.minSamplesLeaf = parseInt(p, v);
  else if (p == "pool") s.features.poolSize = parseInt(p, v);
  else if (p == "subsampling") s.features.subsampling = parseInt(p, v);
  else if (p == "features") {
    features::FeatureSpec preset;
    try {
      preset = features::presetSpec(v);
    } catch (const InvalidArgumentError& e) {
      throw InvalidArgumentError("sweep parameter features: " + std::string(e.what()));  // names the presets
    }
    // The preset's groups and radii; everything else (pool, subsampling, seed, neighbourhood) stays.
    s.features.groups = preset.groups;
    s.features.surface.radius = preset.surface.radius;
    s.features.fpfhRadius = preset.fpfhRadius;
  } else if (p == "radius") s.features.surface.radius = parseDouble(p, v);
  else if (p == "fpfh-radius") s.features.fpfhRadius = parseDouble(p, v);
  else if (p == "texture-radius") {
    const double r = parseDouble(p, v);
    bool any = false;
    for (auto& g : s.features.groups)
      if (g.kind == features::FeatureKind::Texture) g.radius = r, any = true;
    if (!any) throw InvalidArgumentError("sweep parameter texture-radius: the feature preset has no texture group");
  } else if (p == "neighbourhood") {
    if (v == "exact") s.features.surface.neighbourhood = geometry::Neighbourhood::Exact;
    else if (v == "integral-image") s.features.surface.neighbourhood = geometry::Neighbourhood::IntegralImage;
    else throw InvalidArgumentError("sweep parameter neighbourhood: '" + v + "' is neither exact nor integral-image");
  }
}

SweepAxis SweepAxis::parse(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw InvalidArgumentError("a sweep parameter is written NAME=V1,V2,... (e.g. trees=5,10,20), not '" + text + "'");
  SweepAxis a;
  const SweepParameterInfo& info = sweepParameter(trim(text.substr(0, eq)));
  a.parameter = info.name;
  std::stringstream list(text.substr(eq + 1));
  std::string item;
  while (std::getline(list, item, ',')) {
    item = trim(item);
    if (item.empty()) continue;
    const auto dash = item.find('-', 1);
    if (info.numeric && dash != std::string::npos && item.find_first_of(".eE") == std::string::npos) {  // 1-20 or 1-20:5
      const auto colon = item.find(':');
      const int from = parseInt(a.parameter, item.substr(0, dash));
      const int to = parseInt(a.parameter, item.substr(dash + 1, colon == std::string::npos ? std::string::npos : colon - dash - 1));
      const int step = colon == std::string::npos ? 1 : parseInt(a.parameter, item.substr(colon + 1));
      if (step < 1 || to < from || (to - from) / step > 100000)
        throw InvalidArgumentError("sweep parameter " + a.parameter + ": the range '" + item + "' is not FROM-TO[:STEP] with FROM <= TO and STEP >= 1");
      for (int x = from; x <= to; x += step) a.values.push_back(std::to_string(x));
    } else {
      a.values.push_back(item);
    }
  }
  if (a.values.empty()) throw InvalidArgumentError("sweep parameter " + a.parameter + " has no value (e.g. " + a.parameter + "=V1,V2)");
  std::set<std::string> seen;
  TrainingSettings probe;
  for (const auto& v : a.values) {
    if (!seen.insert(v).second) throw InvalidArgumentError("sweep parameter " + a.parameter + ": value '" + v + "' is given twice");
    applySweepValue(probe, a.parameter, v);  // the value's kind; its range is validate()'s
  }
  return a;
}

std::vector<double> SweepAxis::numbers() const {
  std::vector<double> out;
  const bool num = numeric();
  for (const auto& v : values) out.push_back(num ? std::strtod(v.c_str(), nullptr) : NAN);
  return out;
}

bool SweepAxis::numeric() const { return sweepParameter(parameter).numeric; }

SweepSpec SweepSpec::parse(const std::vector<std::string>& texts) {
  if (texts.empty() || texts.size() > 2)
    throw InvalidArgumentError("a sweep varies one or two parameters, not " + std::to_string(texts.size()));
  SweepSpec s;
  for (const auto& t : texts) {
    s.axes.push_back(SweepAxis::parse(t));
    if (s.axes.size() == 2 && s.axes[0].parameter == s.axes[1].parameter)
      throw InvalidArgumentError("sweep parameter " + s.axes[0].parameter + " is given twice; list its values in one");
  }
  return s;
}

int SweepSpec::pointCount() const {
  if (axes.empty()) return 0;
  int n = 1;
  for (const auto& a : axes) n *= static_cast<int>(a.values.size());
  return n;
}

std::vector<int> SweepSpec::valueIndices(int index) const {
  std::vector<int> out(axes.size());
  for (size_t k = axes.size(); k-- > 0;) {
    const int n = static_cast<int>(axes[k].values.size());
    out[k] = index % n;
    index /= n;
  }
  return out;
}

TrainingSettings SweepSpec::settingsAt(const TrainingSettings& base, int index) const {
  TrainingSettings s = base;
  const auto idx = valueIndices(index);
  for (size_t k = 0; k < axes.size(); ++k) applySweepValue(s, axes[k].parameter, axes[k].values[static_cast<size_t>(idx[k])]);
  return s;
}

std::string SweepSpec::describe(int index) const {
  const auto idx = valueIndices(index);
  std::string out;
  for (size_t k = 0; k < axes.size(); ++k)
    out += (k ? ", " : "") + axes[k].parameter + "=" + axes[k].values[static_cast<size_t>(idx[k])];
  return out;
}

void SweepSpec::validate(const TrainingSettings& base) const {
  if (axes.empty() || axes.size() > 2) throw InvalidArgumentError("a sweep varies one or two parameters, not " + std::to_string(axes.size()));
  for (const auto& a : axes) {
    for (const auto& v : a.values) {
      TrainingSettings s = base;
      try {
        applySweepValue(s, a.parameter, v);
        s.features.validate();
        s.preprocess.validate();
        s.forest.validate();
      } catch (const InvalidArgumentError& e) {
        const std::string what = e.what();
        if (what.rfind("sweep parameter ", 0) == 0) throw;
        throw InvalidArgumentError("sweep parameter " + a.parameter + ": value '" + v + "' is outside its range " +
                                   sweepParameter(a.parameter).range + " (" + what + ")");
      }
    }
  }
}

SweepPlan planSweep(const std::string& input, const SweepSpec& spec, const SweepOptions& options) {
  spec.validate(options.base);
  if (options.holdOutEvery < 0) throw InvalidArgumentError("hold out every n-th frame needs n >= 1, not " + std::to_string(options.holdOutEvery));
  SweepPlan plan;
  plan.points = spec.pointCount();
  std::set<std::string> keys;
  for (int i = 0; i < plan.points; ++i) keys.insert(preparationKey(spec.settingsAt(options.base, i)));
  plan.preparations = static_cast<int>(keys.size());
  plan.trainingFrames = features::countLabelledFrames(input, options.frames);
  if (options.holdOutEvery > 0) {
    plan.heldOutFrames = plan.trainingFrames / options.holdOutEvery;
    plan.heldOutRule = "every " + ordinal(options.holdOutEvery) + " labelled frame";
  } else {
    plan.heldOutFrames = features::unpaintedGroundTruthFrames(input, options.frames).count();
    plan.heldOutRule = "ground-truth frames without painted labels";
  }
  return plan;
}

double estimateSweepSeconds(double firstSeconds, double firstPrepareSeconds, int points, int preparations) {
  const double perPoint = std::max(0.0, firstSeconds - firstPrepareSeconds);
  return firstSeconds + std::max(0, points - 1) * perPoint + std::max(0, preparations - 1) * firstPrepareSeconds;
}

std::vector<const SweepPoint*> SweepResult::inSpecOrder() const {
  std::vector<const SweepPoint*> out;
  for (const auto& p : points) out.push_back(&p);
  std::sort(out.begin(), out.end(), [](const SweepPoint* a, const SweepPoint* b) { return a->index < b->index; });
  return out;
}

SweepResult runSweep(const std::string& input, const SweepSpec& spec, const SweepOptions& options, const JobControl& job,
                     const SweepCallback& onPoint) {
  const auto start = Clock::now();
  const SweepPlan plan = planSweep(input, spec, options);
  if (plan.trainingFrames == 0)
    throw InvalidArgumentError(input + " has no labelled frames to train on" +
                               (features::isProjectInput(input) ? " (paint labels first)" : ""));
  if (plan.heldOutFrames == 0)
    throw InvalidArgumentError(
        "no held-out frames to evaluate the sweep on: " +
        std::string(options.holdOutEvery > 0 ? "holding out every " + ordinal(options.holdOutEvery) + " frame of " +
                                                   std::to_string(plan.trainingFrames) + " leaves none"
                    : features::isProjectInput(input) ? "every ground-truth frame of " + input + " carries painted labels (or it has no ground truth)"
                                       : input + " is a recording, whose every frame is training data") +
        "; hold out every n-th frame instead (tofcli sweep --hold-out-every N)");
  std::unique_ptr<ModelHistory> history;
  if (!options.keepModelsIn.empty()) {
    if (!features::isProjectInput(options.keepModelsIn))
      throw InvalidArgumentError(options.keepModelsIn + " is not a project (no project.json): models are kept in a project's models/");
    history = std::make_unique<ModelHistory>(ModelHistory::load(options.keepModelsIn));
  }

  SweepResult result;
  result.spec = spec;
  result.heldOutRule = plan.heldOutRule;
  const int n = plan.points;
  // Points needing the same preparation run one after another, in spec order otherwise.
  std::vector<std::string> keys(static_cast<size_t>(n));
  std::map<std::string, int> firstSeen;
  for (int i = 0; i < n; ++i) {
    keys[static_cast<size_t>(i)] = preparationKey(spec.settingsAt(options.base, i));
    firstSeen.emplace(keys[static_cast<size_t>(i)], i);
  }
  std::vector<int> order(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) order[static_cast<size_t>(i)] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return firstSeen[keys[static_cast<size_t>(a)]] < firstSeen[keys[static_cast<size_t>(b)]];
  });

  // Progress over the whole sweep: each point a thousandth-divided share, inner steps within it.
  int done = 0;
  std::string current;
  JobControl inner;
  inner.cancel = job.cancel;
  if (job.progress)
    inner.progress = [&job, &done, &current, n](long d, long t, const std::string& what) {
      const long share = t > 0 ? std::min(999L, 1000L * d / t) : 0;
      job.report(1000L * done + share, 1000L * n, "setting " + std::to_string(done + 1) + " of " + std::to_string(n) + " (" + current + "): " + what);
    };

  std::string preparedKey;
  features::LabelledFrames train, held;
  double prepareMsPerFrame = 0, firstSeconds = NAN, firstPrepare = 0, overhead = 0;
  try {
    for (int idx : order) {
      job.checkCancelled();
      const auto pointStart = Clock::now();
      current = spec.describe(idx);
      const TrainingSettings s = spec.settingsAt(options.base, idx);
      double prepareSeconds = 0;
      if (keys[static_cast<size_t>(idx)] != preparedKey) {
        preparedKey.clear();
        train = {};
        held = {};
        const auto t0 = Clock::now();
        train = features::prepareLabelled(input, options.frames, s.features, s.preprocess, inner);
        if (options.holdOutEvery > 0) {
          held = features::holdOutEveryNth(train, options.holdOutEvery);
          if (held.features.empty())
            throw InvalidArgumentError("holding out every " + ordinal(options.holdOutEvery) + " of the " +
                                       std::to_string(train.features.size()) + " labelled frames of " + input +
                                       " leaves none to evaluate on; choose a smaller n");
        } else {
          held = features::prepareHeldOut(features::unpaintedGroundTruthFrames(input, options.frames), train.classes, s.features,
                                          s.preprocess, inner);
          if (held.features.empty())
            throw InvalidArgumentError("no held-out frame of " + input + " has ground truth; hold out every n-th frame instead");
        }
        prepareSeconds = secondsSince(t0);
        prepareMsPerFrame = 1000 * prepareSeconds / static_cast<double>(train.features.size() + held.features.size());
        preparedKey = keys[static_cast<size_t>(idx)];
        result.trainingFrames = static_cast<int>(train.features.size());
        result.heldOutFrames = static_cast<int>(held.features.size());
        result.trainingSources = train.sources;
        result.heldOutSources = held.sources;
      }
      const auto t1 = Clock::now();
      PixelModel model = trainPixelModel(train.features, train.labels, train.classes, s.features, s.preprocess, s.forest, inner);
      const double trainSeconds = secondsSince(t1);
      // Trained: from here the point is finished whatever a cancel says.
      const auto t2 = Clock::now();
      auto cm = std::make_shared<evaluation::ConfusionMatrix>(confusionOn(model, held.features, held.labels));
      const double predictSeconds = secondsSince(t2);
      SweepPoint p;
      p.index = idx;
      const auto vi = spec.valueIndices(idx);
      for (size_t k = 0; k < spec.axes.size(); ++k) p.values.push_back(spec.axes[k].values[static_cast<size_t>(vi[k])]);
      p.settings = s;
      p.metrics = evaluation::computeMetrics(*cm);
      p.confusion = cm;
      p.trainSeconds = trainSeconds;
      p.predictMsPerFrame = 1000 * predictSeconds / static_cast<double>(held.features.size());
      p.prepareMsPerFrame = prepareMsPerFrame;
      model.provenance.software = options.software.empty() ? model.provenance.software : options.software;
      model.provenance.sources = train.sources;
      model.provenance.heldOut = {{"frames", static_cast<double>(held.features.size())},
                                  {"globalAccuracy", p.metrics.globalAccuracy},
                                  {"averageAccuracy", p.metrics.averageAccuracy},
                                  {"globalAccuracyNoBackground", p.metrics.globalAccuracyNoBackground},
                                  {"averageAccuracyNoBackground", p.metrics.averageAccuracyNoBackground},
                                  {"meanIou", p.metrics.meanIou}};
      p.trainingPixels = model.provenance.trainingPixels;
      p.nodeFunctions = static_cast<int>(model.functions.size());
      p.model = std::make_shared<const PixelModel>(std::move(model));
      if (history) {
        const ModelHistory::PendingWrite w = history->add(p.model, 1000 * trainSeconds, false, options.software);
        w.run();
        p.modelFile = w.file;
      }
      ++done;
      SweepProgress progress;
      progress.done = done;
      progress.total = n;
      progress.elapsedSeconds = secondsSince(start);
      if (done == 1) {
        firstSeconds = secondsSince(pointStart), firstPrepare = prepareSeconds;
        overhead = progress.elapsedSeconds - firstSeconds;  // planning before the first point
      }
      progress.estimatedTotalSeconds = overhead + estimateSweepSeconds(firstSeconds, firstPrepare, n, plan.preparations);
      progress.estimatedRemainingSeconds = std::max(0.0, progress.estimatedTotalSeconds - progress.elapsedSeconds);
      result.points.push_back(std::move(p));
      job.report(1000L * done, 1000L * n, "setting " + std::to_string(done) + " of " + std::to_string(n) + " done (" + current + ")");
      if (onPoint) onPoint(result.points.back(), progress);
    }
  } catch (const CancelledError&) {
    result.cancelled = true;
  }
  result.seconds = secondsSince(start);
  return result;
}

std::string sweepCsv(const SweepResult& r) {
  std::string out;
  for (const auto& a : r.spec.axes) out += csvField(a.parameter) + ",";
  out +=
      "global_accuracy,class_average_accuracy,global_accuracy_no_background,class_average_accuracy_no_background,mean_iou,"
      "train_seconds,predict_ms_per_frame,prepare_ms_per_frame,training_pixels,node_functions,model_file\n";
  for (const SweepPoint* p : r.inSpecOrder()) {
    for (const auto& v : p->values) out += csvField(v) + ",";
    const auto& m = p->metrics;
    out += fmt(m.globalAccuracy) + "," + fmt(m.averageAccuracy) + "," + fmt(m.globalAccuracyNoBackground) + "," +
           fmt(m.averageAccuracyNoBackground) + "," + fmt(m.meanIou) + "," + fmt(p->trainSeconds, "%.4f") + "," +
           fmt(p->predictMsPerFrame, "%.3f") + "," + fmt(p->prepareMsPerFrame, "%.3f") + "," + std::to_string(p->trainingPixels) +
           "," + std::to_string(p->nodeFunctions) + "," + csvField(p->modelFile) + "\n";
  }
  return out;
}

std::string sweepJson(const SweepResult& r) {
  using nlohmann::json;
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json axes = json::array();
  for (const auto& a : r.spec.axes) axes.push_back({{"parameter", a.parameter}, {"values", a.values}});
  json points = json::array();
  for (const SweepPoint* p : r.inSpecOrder()) {
    const auto& m = p->metrics;
    json values = json::object();
    for (size_t k = 0; k < r.spec.axes.size(); ++k) values[r.spec.axes[k].parameter] = p->values[k];
    points.push_back({{"index", p->index},
                      {"values", values},
                      {"globalAccuracy", num(m.globalAccuracy)},
                      {"averageAccuracy", num(m.averageAccuracy)},
                      {"globalAccuracyNoBackground", num(m.globalAccuracyNoBackground)},
                      {"averageAccuracyNoBackground", num(m.averageAccuracyNoBackground)},
                      {"meanIou", num(m.meanIou)},
                      {"pixels", m.pixels},
                      {"trainSeconds", num(p->trainSeconds)},
                      {"predictMsPerFrame", num(p->predictMsPerFrame)},
                      {"prepareMsPerFrame", num(p->prepareMsPerFrame)},
                      {"trainingPixels", p->trainingPixels},
                      {"nodeFunctions", p->nodeFunctions},
                      {"modelFile", p->modelFile}});
  }
  const json j = {{"format", "tofworkbench.sweep"},
                  {"version", 1},
                  {"axes", axes},
                  {"cancelled", r.cancelled},
                  {"trainingFrames", r.trainingFrames},
                  {"heldOutFrames", r.heldOutFrames},
                  {"heldOutRule", r.heldOutRule},
                  {"trainingSources", r.trainingSources},
                  {"heldOutSources", r.heldOutSources},
                  {"seconds", num(r.seconds)},
                  {"points", points}};
  return j.dump(1) + "\n";
}

}  // namespace tof::forest
