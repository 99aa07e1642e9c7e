#include "core/forest/model_file.h"

#include <cmath>

#include "core/error/errors.h"
#include "core/forest/detail/tree_json.h"
#include "core/serial/json_errors.h"
#include "core/serial/json_file.h"
#include "core/labels/class_table_json.h"
#include "core/serial/utf8.h"

namespace tof::forest::detail {

using nlohmann::json;

json treeToJson(const forest::Tree& t) {
  json feature = json::array(), threshold = json::array(), left = json::array(), right = json::array(), leaf = json::array();
  for (const forest::Node& n : t.nodes) {
    feature.push_back(n.feature), threshold.push_back(n.threshold), left.push_back(n.left), right.push_back(n.right),
        leaf.push_back(n.leaf);
  }
  json leaves = json::array();
  for (const auto& l : t.leaves) leaves.push_back(l);
  json out = {{"depth", t.depth}, {"feature", feature}, {"threshold", threshold}, {"left", left}, {"right", right},
              {"leaf", leaf}, {"leaves", leaves}};
  // What training knew of each node (since 2026-12-24; optional, so a tree read from an older file
  // is written as it was, and older readers, which ignore the arrays, read these files): the
  // training examples that reached it and a split's information gain (0 for a leaf).
  bool known = !t.nodes.empty();
  for (const forest::Node& n : t.nodes) known = known && n.samples >= 0 && (n.feature < 0 || std::isfinite(n.gain));
  if (known) {
    json samples = json::array(), gain = json::array();
    for (const forest::Node& n : t.nodes) samples.push_back(n.samples), gain.push_back(n.feature < 0 ? 0.0f : n.gain);
    out["samples"] = samples;
    out["gain"] = gain;
  }
  return out;
}

forest::Tree treeFromJson(const json& j, const std::string& path) {
  forest::Tree t;
  t.depth = serial::intField(j, "depth", path);
  const json &feature = serial::field(j, "feature", path), &threshold = serial::field(j, "threshold", path),
             &left = serial::field(j, "left", path), &right = serial::field(j, "right", path), &leaf = serial::field(j, "leaf", path);
  const size_t n = feature.size();
  if (threshold.size() != n || left.size() != n || right.size() != n || leaf.size() != n)
    throw BadInputError(path, "a tree's node arrays differ in length");
  t.nodes.resize(n);
  for (size_t i = 0; i < n; ++i)
    t.nodes[i] = forest::Node{feature[i].get<int>(), threshold[i].get<float>(), left[i].get<int>(), right[i].get<int>(), leaf[i].get<int>()};
  for (const json& l : serial::field(j, "leaves", path)) t.leaves.push_back(l.get<std::vector<float>>());
  if (j.contains("samples") || j.contains("gain")) {
    const json &samples = serial::field(j, "samples", path), &gain = serial::field(j, "gain", path);
    if (!samples.is_array() || !gain.is_array() || samples.size() != n || gain.size() != n)
      throw BadInputError(path, "a tree's node statistics (samples, gain) differ in length from its nodes");
    for (size_t i = 0; i < n; ++i) {
      t.nodes[i].samples = samples[i].get<int>();
      if (t.nodes[i].samples < 0) throw BadInputError(path, "a tree's node reached by a negative number of samples");
      t.nodes[i].gain = t.nodes[i].feature < 0 ? NAN : gain[i].get<float>();
    }
  }
  return t;
}

}  // namespace tof::forest::detail

namespace tof::forest {
namespace {

using nlohmann::json;
constexpr const char* kFormat = "tofworkbench.pixel-forest";
constexpr int kVersion = kPixelModelFormatVersion;

const char* neighbourhoodName(geometry::Neighbourhood n) { return n == geometry::Neighbourhood::Exact ? "exact" : "integral-image"; }

json specToJson(const features::FeatureSpec& s) {
  json groups = json::array();
  for (const auto& g : s.groups) groups.push_back({{"kind", features::kindName(g.kind)}, {"radius", g.radius}, {"share", g.share}});
  return {{"groups", groups},
          {"surface", {{"radius", s.surface.radius}, {"neighbourhood", neighbourhoodName(s.surface.neighbourhood)},
                       {"minNeighbours", s.surface.minNeighbours}, {"maxWindowHalf", s.surface.maxWindowHalf}}},
          {"fpfhRadius", s.fpfhRadius}, {"subsampling", s.subsampling}, {"poolSize", s.poolSize},
          {"seed", s.seed}, {"textureCamera", s.textureCamera},
          {"largeFrames", {{"abovePixels", s.largeFrames.abovePixels}, {"surfaceSpacing", s.largeFrames.surfaceSpacing},
                           {"fpfhSpacing", s.largeFrames.fpfhSpacing}, {"fpfhSpfhSites", s.largeFrames.fpfhSpfhSites}, {"depthOnGrid", s.largeFrames.depthOnGrid},
                           {"coarseToFine", s.largeFrames.coarseToFine}}}};
}

// Readers fill `out` from whatever fields are present (settings files may leave any out; model
// files are complete because the writer always writes every field).
template <class T>
void readIf(const json& j, const char* key, T& out, const std::string& path) {
  const auto it = j.find(key);
  if (it == j.end()) return;
  try {
    out = it->get<T>();
  } catch (const json::exception&) {
    throw BadInputError(path, std::string("field \"") + key + "\" has the wrong type");
  }
}

void specFromJson(const json& j, features::FeatureSpec& s, const std::string& path) {
  if (j.contains("groups")) {
    s.groups.clear();
    for (const json& g : j["groups"]) {
      features::FeatureGroup fg;
      fg.kind = features::kindFromName(serial::stringField(g, "kind", path));
      fg.radius = serial::numberField(g, "radius", path);
      readIf(g, "share", fg.share, path);
      s.groups.push_back(fg);
    }
  }
  if (j.contains("surface")) {
    const json& sf = j["surface"];
    readIf(sf, "radius", s.surface.radius, path);
    std::string n = neighbourhoodName(s.surface.neighbourhood);
    readIf(sf, "neighbourhood", n, path);
    if (n != "exact" && n != "integral-image") throw BadInputError(path, "unknown surface neighbourhood '" + n + "' (exact, integral-image)");
    s.surface.neighbourhood = n == "exact" ? geometry::Neighbourhood::Exact : geometry::Neighbourhood::IntegralImage;
    readIf(sf, "minNeighbours", s.surface.minNeighbours, path);
    readIf(sf, "maxWindowHalf", s.surface.maxWindowHalf, path);
  }
  readIf(j, "fpfhRadius", s.fpfhRadius, path);
  readIf(j, "subsampling", s.subsampling, path);
  readIf(j, "poolSize", s.poolSize, path);
  readIf(j, "seed", s.seed, path);
  readIf(j, "textureCamera", s.textureCamera, path);
  if (j.contains("largeFrames")) {
    const json& lf = j["largeFrames"];
    // Written before fpfh-sites (2026-12-23): FPFH from the grid, or the lattice as search surface.
    // Written before the coarse-to-fine walk (2026-12-24): every grid pixel walked.
    s.largeFrames.fpfhSpacing = 0, s.largeFrames.fpfhSpfhSites = false, s.largeFrames.coarseToFine = false;
    readIf(lf, "abovePixels", s.largeFrames.abovePixels, path);
    readIf(lf, "surfaceSpacing", s.largeFrames.surfaceSpacing, path);
    readIf(lf, "fpfhSpacing", s.largeFrames.fpfhSpacing, path);
    readIf(lf, "fpfhSpfhSites", s.largeFrames.fpfhSpfhSites, path);
    readIf(lf, "depthOnGrid", s.largeFrames.depthOnGrid, path);
    readIf(lf, "coarseToFine", s.largeFrames.coarseToFine, path);
  }
}

json preprocessToJson(const preprocess::PreprocessSettings& pp) {
  return {{"amplitudeFilter", pp.amplitudeFilter}, {"minAmplitude", pp.minAmplitude}, {"medianFilter", pp.medianFilter},
          {"medianSize", pp.medianSize}, {"jumpEdgeFilter", pp.jumpEdgeFilter}, {"jumpEdgeAngleDeg", pp.jumpEdgeAngleDeg}};
}

void preprocessFromJson(const json& j, preprocess::PreprocessSettings& pp, const std::string& path) {
  readIf(j, "amplitudeFilter", pp.amplitudeFilter, path);
  readIf(j, "minAmplitude", pp.minAmplitude, path);
  readIf(j, "medianFilter", pp.medianFilter, path);
  readIf(j, "medianSize", pp.medianSize, path);
  readIf(j, "jumpEdgeFilter", pp.jumpEdgeFilter, path);
  readIf(j, "jumpEdgeAngleDeg", pp.jumpEdgeAngleDeg, path);
}

json forestToJson(const ForestSettings& fs) {
  json j = {{"trees", fs.trees}, {"maxDepth", fs.maxDepth}, {"sampleFraction", fs.sampleFraction},
            {"candidateFeatures", fs.candidateFeatures}, {"thresholds", fs.thresholds}, {"minSamplesLeaf", fs.minSamplesLeaf},
            {"balanceClasses", fs.balanceClasses}, {"seed", fs.seed},
            {"growth", fs.growth == Growth::DepthFirst ? "depth-first" : "breadth-first"}};
  // Written only for the histogram search: a model of random thresholds is the same file as
  // before the option existed, and a file without the fields reads as random (version 1 either
  // way: prediction does not depend on how the thresholds were found).
  if (fs.thresholdSearch != ThresholdSearch::Random) {
    j["thresholdSearch"] = thresholdSearchName(fs.thresholdSearch);
    j["histogramBins"] = fs.histogramBins;
  }
  return j;
}

void forestFromJson(const json& j, ForestSettings& fs, const std::string& path) {
  readIf(j, "trees", fs.trees, path);
  readIf(j, "maxDepth", fs.maxDepth, path);
  readIf(j, "sampleFraction", fs.sampleFraction, path);
  readIf(j, "candidateFeatures", fs.candidateFeatures, path);
  readIf(j, "thresholds", fs.thresholds, path);
  readIf(j, "minSamplesLeaf", fs.minSamplesLeaf, path);
  readIf(j, "balanceClasses", fs.balanceClasses, path);
  readIf(j, "seed", fs.seed, path);
  std::string growth = fs.growth == Growth::DepthFirst ? "depth-first" : "breadth-first";
  readIf(j, "growth", growth, path);
  if (growth != "depth-first" && growth != "breadth-first")
    throw BadInputError(path, "unknown growth '" + growth + "' (depth-first, breadth-first)");
  fs.growth = growth == "depth-first" ? Growth::DepthFirst : Growth::BreadthFirst;
  std::string search = thresholdSearchName(fs.thresholdSearch);
  readIf(j, "thresholdSearch", search, path);
  if (search != "random" && search != "histogram")
    throw BadInputError(path, "unknown threshold search '" + search + "' (random, histogram)");
  fs.thresholdSearch = thresholdSearchFromName(search);
  readIf(j, "histogramBins", fs.histogramBins, path);
}

json functionToJson(const features::NodeFunction& f) {
  json o = {{"kind", features::kindName(f.kind)}, {"channel", f.channel}, {"fn", features::functionName(f.fn)},
            {"p", {f.p[0], f.p[1], f.p[2]}}};
  if (f.binary()) o["q"] = {f.q[0], f.q[1], f.q[2]};
  return o;
}

features::NodeFunction functionFromJson(const json& j, const std::string& path) {
  features::NodeFunction f;
  f.kind = features::kindFromName(serial::stringField(j, "kind", path));
  const int ch = serial::intField(j, "channel", path);
  if (ch < 0 || ch >= features::channelCount(f.kind)) throw BadInputError(path, "a node function reads a channel that does not exist");
  f.channel = static_cast<std::uint8_t>(ch);
  f.fn = features::functionFromName(serial::stringField(j, "fn", path));
  const json& p = serial::field(j, "p", path);
  if (!p.is_array() || p.size() != 3) throw BadInputError(path, "a node function's offset p is not three numbers");
  for (int i = 0; i < 3; ++i) f.p[i] = p[static_cast<size_t>(i)].get<float>();
  if (f.binary()) {
    const json& q = serial::field(j, "q", path);
    if (!q.is_array() || q.size() != 3) throw BadInputError(path, "a node function's offset q is not three numbers");
    for (int i = 0; i < 3; ++i) f.q[i] = q[static_cast<size_t>(i)].get<float>();
  }
  return f;
}

json contentToJson(const PixelModel& m, const Provenance& p) {
  json functions = json::array();
  for (const auto& f : m.functions) functions.push_back(functionToJson(f));
  json trees = json::array();
  for (const Tree& t : m.forest.trees()) trees.push_back(detail::treeToJson(t));
  json heldOut = json::object();  // a figure that does not exist (NaN: no pixel of the kind) is left out
  for (const auto& [key, value] : p.heldOut)
    if (std::isfinite(value)) heldOut[key] = value;
  json outOfBag = json::object();
  if (std::isfinite(p.oobAccuracy)) outOfBag["accuracy"] = p.oobAccuracy;
  if (std::isfinite(p.oobClassAverage)) outOfBag["classAverage"] = p.oobClassAverage;
  return {
      {"classes", labels::detail::classTableToJson(m.classes)},
      {"features", specToJson(m.spec)},
      {"preprocess", preprocessToJson(m.preprocess)},
      {"forest", forestToJson(m.forestSettings)},
      {"provenance",
       {{"created", p.createdUtc}, {"software", p.software}, {"dataDigest", p.dataDigest}, {"trainingPixels", p.trainingPixels},
        {"trainingFrames", p.trainingFrames}, {"trainingSeconds", p.trainingSeconds}, {"sources", serial::asUtf8(p.sources)},
        {"heldOut", heldOut}, {"outOfBag", outOfBag}}},
      {"nodeFunctions", functions},
      {"trees", trees},
  };
}

}  // namespace

TrainingSettings readTrainingSettings(const std::string& path) try {
  const json j = serial::readJsonFile(path);
  if (!j.is_object()) throw BadInputError(path, "expected a JSON object with \"features\", \"preprocess\" and \"forest\"");
  for (const auto& [key, value] : j.items())
    if (key != "features" && key != "preprocess" && key != "forest" && key != "format" && key != "version")
      throw BadInputError(path, "unknown section \"" + key + "\" (expected features, preprocess, forest)");
  TrainingSettings s;
  try {
    if (j.contains("features")) specFromJson(j["features"], s.features, path);
    if (j.contains("preprocess")) preprocessFromJson(j["preprocess"], s.preprocess, path);
    if (j.contains("forest")) forestFromJson(j["forest"], s.forest, path);
    s.features.validate();
    s.preprocess.validate();
    s.forest.validate();
  } catch (const InvalidArgumentError& e) {
    throw BadInputError(path, e.what());
  }
  return s;
} catch (const nlohmann::json::exception& e) {
  serial::throwJsonContentError(path, e);
}

void writeTrainingSettings(const TrainingSettings& s, const std::string& path) {
  serial::writeJsonFile(path, {{"format", "tofworkbench.training-settings"}, {"version", 1}, {"features", specToJson(s.features)},
                               {"preprocess", preprocessToJson(s.preprocess)}, {"forest", forestToJson(s.forest)}});
}

void writePixelModel(const PixelModel& m, const std::string& path) { writePixelModel(m, m.provenance, path); }

void writePixelModel(const PixelModel& m, const Provenance& provenance, const std::string& path) {
  json content = contentToJson(m, provenance);
  json doc = {{"format", kFormat}, {"version", kVersion}, {"digest", serial::contentDigest(content)}, {"content", content}};
  serial::writeJsonFile(path, doc);
}

PixelModel readPixelModel(const std::string& path) try {
  const json doc = serial::readJsonFile(path);
  serial::checkFormat(doc, kFormat, kVersion, path);
  const json& c = serial::field(doc, "content", path);
  if (serial::stringField(doc, "digest", path) != serial::contentDigest(c))
    throw BadInputError(path, "the model's content does not match its digest: the file is corrupt or was edited");
  try {
    PixelModel m;
    m.classes = labels::detail::classTableFromJson(serial::field(c, "classes", path), path);
    // Models written before the large-frame choice computed every frame the small frames' way.
    m.spec.largeFrames.abovePixels = 0;
    specFromJson(serial::field(c, "features", path), m.spec, path);
    preprocessFromJson(serial::field(c, "preprocess", path), m.preprocess, path);
    forestFromJson(serial::field(c, "forest", path), m.forestSettings, path);
    const json& p = serial::field(c, "provenance", path);
    m.provenance.createdUtc = serial::stringField(p, "created", path);
    m.provenance.software = serial::stringField(p, "software", path);
    m.provenance.dataDigest = serial::stringField(p, "dataDigest", path);
    m.provenance.trainingPixels = serial::field(p, "trainingPixels", path).get<long>();
    m.provenance.trainingFrames = serial::intField(p, "trainingFrames", path);
    m.provenance.trainingSeconds = serial::numberField(p, "trainingSeconds", path);
    m.provenance.sources = serial::field(p, "sources", path).get<std::vector<std::string>>();
    m.provenance.heldOut = serial::field(p, "heldOut", path).get<std::map<std::string, double>>();
    if (p.contains("outOfBag")) {  // optional: models written before it existed have none
      const json& oob = p["outOfBag"];
      m.provenance.oobAccuracy = oob.value("accuracy", static_cast<double>(NAN));
      m.provenance.oobClassAverage = oob.value("classAverage", static_cast<double>(NAN));
    }
    for (const json& f : serial::field(c, "nodeFunctions", path)) m.functions.push_back(functionFromJson(f, path));
    std::vector<Tree> trees;
    for (const json& t : serial::field(c, "trees", path)) trees.push_back(detail::treeFromJson(t, path));
    m.forest = RandomForest::fromTrees(static_cast<int>(m.classes.size()), static_cast<int>(m.functions.size()), std::move(trees));
    m.spec.validate();
    m.preprocess.validate();
    m.forestSettings.validate();
    return m;
  } catch (const InvalidArgumentError& e) {
    throw BadInputError(path, e.what());
  } catch (const json::exception& e) {
    throw BadInputError(path, std::string("a field has the wrong type: ") + e.what());
  }
} catch (const nlohmann::json::exception& e) {
  serial::throwJsonContentError(path, e);
}

}  // namespace tof::forest
