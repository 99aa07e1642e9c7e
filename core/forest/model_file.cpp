#include "core/forest/model_file.h"

#include "core/error/errors.h"
#include "core/io/detail/json_file.h"
#include "core/labels/class_table_json.h"

namespace tof::forest {
namespace {

using nlohmann::json;
constexpr const char* kFormat = "tofworkbench.pixel-forest";
constexpr int kVersion = 1;

const char* neighbourhoodName(Neighbourhood n) { return n == Neighbourhood::Exact ? "exact" : "integral-image"; }

json specToJson(const features::FeatureSpec& s) {
  json groups = json::array();
  for (const auto& g : s.groups) groups.push_back({{"kind", features::kindName(g.kind)}, {"radius", g.radius}, {"share", g.share}});
  return {{"groups", groups},
          {"surface", {{"radius", s.surface.radius}, {"neighbourhood", neighbourhoodName(s.surface.neighbourhood)},
                       {"minNeighbours", s.surface.minNeighbours}, {"maxWindowHalf", s.surface.maxWindowHalf}}},
          {"fpfhRadius", s.fpfhRadius}, {"subsampling", s.subsampling}, {"poolSize", s.poolSize},
          {"seed", s.seed}, {"textureCamera", s.textureCamera}};
}

features::FeatureSpec specFromJson(const json& j, const std::string& path) {
  using detail::field;
  features::FeatureSpec s;
  for (const json& g : field(j, "groups", path))
    s.groups.push_back({features::kindFromName(detail::stringField(g, "kind", path)), detail::numberField(g, "radius", path),
                        detail::numberField(g, "share", path)});
  const json& sf = field(j, "surface", path);
  s.surface.radius = detail::numberField(sf, "radius", path);
  const std::string n = detail::stringField(sf, "neighbourhood", path);
  if (n != "exact" && n != "integral-image") throw BadInputError(path, "unknown surface neighbourhood '" + n + "'");
  s.surface.neighbourhood = n == "exact" ? Neighbourhood::Exact : Neighbourhood::IntegralImage;
  s.surface.minNeighbours = detail::intField(sf, "minNeighbours", path);
  s.surface.maxWindowHalf = detail::intField(sf, "maxWindowHalf", path);
  s.fpfhRadius = detail::numberField(j, "fpfhRadius", path);
  s.subsampling = detail::intField(j, "subsampling", path);
  s.poolSize = detail::intField(j, "poolSize", path);
  s.seed = field(j, "seed", path).get<std::uint64_t>();
  s.textureCamera = detail::intField(j, "textureCamera", path);
  return s;
}

json functionToJson(const features::NodeFunction& f) {
  json o = {{"kind", features::kindName(f.kind)}, {"channel", f.channel}, {"fn", features::functionName(f.fn)},
            {"p", {f.p[0], f.p[1], f.p[2]}}};
  if (f.binary()) o["q"] = {f.q[0], f.q[1], f.q[2]};
  return o;
}

features::NodeFunction functionFromJson(const json& j, const std::string& path) {
  features::NodeFunction f;
  f.kind = features::kindFromName(detail::stringField(j, "kind", path));
  const int ch = detail::intField(j, "channel", path);
  if (ch < 0 || ch >= features::channelCount(f.kind)) throw BadInputError(path, "a node function reads a channel that does not exist");
  f.channel = static_cast<std::uint8_t>(ch);
  f.fn = features::functionFromName(detail::stringField(j, "fn", path));
  const json& p = detail::field(j, "p", path);
  if (!p.is_array() || p.size() != 3) throw BadInputError(path, "a node function's offset p is not three numbers");
  for (int i = 0; i < 3; ++i) f.p[i] = p[static_cast<size_t>(i)].get<float>();
  if (f.binary()) {
    const json& q = detail::field(j, "q", path);
    if (!q.is_array() || q.size() != 3) throw BadInputError(path, "a node function's offset q is not three numbers");
    for (int i = 0; i < 3; ++i) f.q[i] = q[static_cast<size_t>(i)].get<float>();
  }
  return f;
}

json treeToJson(const Tree& t) {
  json feature = json::array(), threshold = json::array(), left = json::array(), right = json::array(), leaf = json::array();
  for (const Node& n : t.nodes) {
    feature.push_back(n.feature), threshold.push_back(n.threshold), left.push_back(n.left), right.push_back(n.right),
        leaf.push_back(n.leaf);
  }
  json leaves = json::array();
  for (const auto& l : t.leaves) leaves.push_back(l);
  return {{"depth", t.depth}, {"feature", feature}, {"threshold", threshold}, {"left", left}, {"right", right},
          {"leaf", leaf}, {"leaves", leaves}};
}

Tree treeFromJson(const json& j, const std::string& path) {
  Tree t;
  t.depth = detail::intField(j, "depth", path);
  const json &feature = detail::field(j, "feature", path), &threshold = detail::field(j, "threshold", path),
             &left = detail::field(j, "left", path), &right = detail::field(j, "right", path), &leaf = detail::field(j, "leaf", path);
  const size_t n = feature.size();
  if (threshold.size() != n || left.size() != n || right.size() != n || leaf.size() != n)
    throw BadInputError(path, "a tree's node arrays differ in length");
  t.nodes.resize(n);
  for (size_t i = 0; i < n; ++i)
    t.nodes[i] = Node{feature[i].get<int>(), threshold[i].get<float>(), left[i].get<int>(), right[i].get<int>(), leaf[i].get<int>()};
  for (const json& l : detail::field(j, "leaves", path)) t.leaves.push_back(l.get<std::vector<float>>());
  return t;
}

json contentToJson(const PixelModel& m) {
  const PreprocessSettings& pp = m.preprocess;
  const ForestSettings& fs = m.forestSettings;
  json functions = json::array();
  for (const auto& f : m.functions) functions.push_back(functionToJson(f));
  json trees = json::array();
  for (const Tree& t : m.forest.trees()) trees.push_back(treeToJson(t));
  const Provenance& p = m.provenance;
  return {
      {"classes", detail::classTableToJson(m.classes)},
      {"features", specToJson(m.spec)},
      {"preprocess",
       {{"amplitudeFilter", pp.amplitudeFilter}, {"minAmplitude", pp.minAmplitude}, {"medianFilter", pp.medianFilter},
        {"medianSize", pp.medianSize}, {"jumpEdgeFilter", pp.jumpEdgeFilter}, {"jumpEdgeAngleDeg", pp.jumpEdgeAngleDeg}}},
      {"forest",
       {{"trees", fs.trees}, {"maxDepth", fs.maxDepth}, {"sampleFraction", fs.sampleFraction},
        {"candidateFeatures", fs.candidateFeatures}, {"thresholds", fs.thresholds}, {"minSamplesLeaf", fs.minSamplesLeaf},
        {"balanceClasses", fs.balanceClasses}, {"seed", fs.seed}}},
      {"provenance",
       {{"created", p.createdUtc}, {"software", p.software}, {"dataDigest", p.dataDigest}, {"trainingPixels", p.trainingPixels},
        {"trainingFrames", p.trainingFrames}, {"trainingSeconds", p.trainingSeconds}, {"sources", p.sources},
        {"heldOut", p.heldOut}}},
      {"nodeFunctions", functions},
      {"trees", trees},
  };
}

}  // namespace

void writePixelModel(const PixelModel& m, const std::string& path) {
  json content = contentToJson(m);
  json doc = {{"format", kFormat}, {"version", kVersion}, {"digest", detail::contentDigest(content)}, {"content", content}};
  detail::writeJsonFile(path, doc);
}

PixelModel readPixelModel(const std::string& path) {
  const json doc = detail::readJsonFile(path);
  detail::checkFormat(doc, kFormat, kVersion, path);
  const json& c = detail::field(doc, "content", path);
  if (detail::stringField(doc, "digest", path) != detail::contentDigest(c))
    throw BadInputError(path, "the model's content does not match its digest: the file is corrupt or was edited");
  try {
    PixelModel m;
    m.classes = detail::classTableFromJson(detail::field(c, "classes", path), path);
    m.spec = specFromJson(detail::field(c, "features", path), path);
    const json& pp = detail::field(c, "preprocess", path);
    m.preprocess.amplitudeFilter = detail::field(pp, "amplitudeFilter", path).get<bool>();
    m.preprocess.minAmplitude = detail::numberField(pp, "minAmplitude", path);
    m.preprocess.medianFilter = detail::field(pp, "medianFilter", path).get<bool>();
    m.preprocess.medianSize = detail::intField(pp, "medianSize", path);
    m.preprocess.jumpEdgeFilter = detail::field(pp, "jumpEdgeFilter", path).get<bool>();
    m.preprocess.jumpEdgeAngleDeg = detail::numberField(pp, "jumpEdgeAngleDeg", path);
    const json& fs = detail::field(c, "forest", path);
    m.forestSettings.trees = detail::intField(fs, "trees", path);
    m.forestSettings.maxDepth = detail::intField(fs, "maxDepth", path);
    m.forestSettings.sampleFraction = detail::numberField(fs, "sampleFraction", path);
    m.forestSettings.candidateFeatures = detail::intField(fs, "candidateFeatures", path);
    m.forestSettings.thresholds = detail::intField(fs, "thresholds", path);
    m.forestSettings.minSamplesLeaf = detail::intField(fs, "minSamplesLeaf", path);
    m.forestSettings.balanceClasses = detail::field(fs, "balanceClasses", path).get<bool>();
    m.forestSettings.seed = detail::field(fs, "seed", path).get<std::uint64_t>();
    const json& p = detail::field(c, "provenance", path);
    m.provenance.createdUtc = detail::stringField(p, "created", path);
    m.provenance.software = detail::stringField(p, "software", path);
    m.provenance.dataDigest = detail::stringField(p, "dataDigest", path);
    m.provenance.trainingPixels = detail::field(p, "trainingPixels", path).get<long>();
    m.provenance.trainingFrames = detail::intField(p, "trainingFrames", path);
    m.provenance.trainingSeconds = detail::numberField(p, "trainingSeconds", path);
    m.provenance.sources = detail::field(p, "sources", path).get<std::vector<std::string>>();
    m.provenance.heldOut = detail::field(p, "heldOut", path).get<std::map<std::string, double>>();
    for (const json& f : detail::field(c, "nodeFunctions", path)) m.functions.push_back(functionFromJson(f, path));
    std::vector<Tree> trees;
    for (const json& t : detail::field(c, "trees", path)) trees.push_back(treeFromJson(t, path));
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
}

}  // namespace tof::forest
