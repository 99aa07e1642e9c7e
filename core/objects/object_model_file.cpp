#include "core/objects/object_model_file.h"

#include <cmath>
#include <ctime>

#include "core/error/errors.h"
#include "core/forest/detail/tree_json.h"
#include "core/serial/json_errors.h"
#include "core/serial/json_file.h"
#include "core/serial/digest.h"
#include "core/objects/descriptor_json.h"
#include "core/serial/utf8.h"

namespace tof::objects {
namespace {

using nlohmann::json;
constexpr const char* kFormat = "tofworkbench.object-classifier";
constexpr int kVersion = 1;

json forestSettingsJson(const forest::ForestSettings& s) {
  return {{"trees", s.trees}, {"maxDepth", s.maxDepth}, {"sampleFraction", s.sampleFraction}, {"candidateFeatures", s.candidateFeatures},
          {"thresholds", s.thresholds}, {"minSamplesLeaf", s.minSamplesLeaf}, {"balanceClasses", s.balanceClasses}, {"seed", s.seed},
          {"growth", s.growth == forest::Growth::DepthFirst ? "depth-first" : "breadth-first"},
          {"thresholdSearch", forest::thresholdSearchName(s.thresholdSearch)}, {"histogramBins", s.histogramBins}};
}

forest::ForestSettings forestSettingsFrom(const json& j, const std::string& path) {
  forest::ForestSettings s;
  s.trees = serial::intField(j, "trees", path);
  s.maxDepth = serial::intField(j, "maxDepth", path);
  s.sampleFraction = serial::numberField(j, "sampleFraction", path);
  s.candidateFeatures = serial::intField(j, "candidateFeatures", path);
  s.thresholds = serial::intField(j, "thresholds", path);
  s.minSamplesLeaf = serial::intField(j, "minSamplesLeaf", path);
  s.balanceClasses = serial::field(j, "balanceClasses", path).get<bool>();
  s.seed = serial::field(j, "seed", path).get<std::uint64_t>();
  const std::string g = serial::stringField(j, "growth", path);
  if (g != "depth-first" && g != "breadth-first") throw BadInputError(path, "unknown forest growth '" + g + "'");
  s.growth = g == "depth-first" ? forest::Growth::DepthFirst : forest::Growth::BreadthFirst;
  s.thresholdSearch = forest::thresholdSearchFromName(serial::stringField(j, "thresholdSearch", path));
  s.histogramBins = serial::intField(j, "histogramBins", path);
  s.validate();
  return s;
}

json contentJson(const ObjectModel& m) {
  const ObjectClassifier& c = m.classifier;
  json kinds = json::array();
  for (DescriptorKind k : c.kinds()) kinds.push_back(descriptorName(k));
  json classifier = {{"kind", objectClassifierName(c.kind())}, {"trainingEntries", c.trainingEntries()}};
  if (c.kind() == ObjectClassifierKind::Knn) {
    const KnnSettings& s = c.knnSettings();
    json features = json::array();
    for (size_t k = 0; k < c.kinds().size(); ++k) {
      const KnnFeatureStats& st = c.knnStats()[k];
      features.push_back({{"kind", descriptorName(c.kinds()[k])}, {"lambda", st.lambda}, {"meanSquaredDistance", st.meanSquaredDistance},
                          {"maxSquaredDistance", st.maxSquaredDistance}, {"mean", st.mean}, {"scale", st.scale}});
    }
    json entries = json::array();
    for (const ObjectEntry& e : c.database().entries) {
      json avail = json::array();
      for (char a : e.available) avail.push_back(a != 0);
      entries.push_back({{"class", c.classes()[static_cast<size_t>(e.classIndex)]}, {"instance", e.instance}, {"view", e.view},
                         {"parts", e.parts}, {"available", avail}});
    }
    classifier["knn"] = {{"k", s.k}, {"lambdaScale", s.lambdaScale}, {"reliabilityThreshold", s.reliabilityThreshold},
                         {"maxPairs", s.maxPairs}, {"seed", s.seed}, {"features", features}};
    classifier["database"] = entries;
  } else {
    json trees = json::array();
    for (const forest::Tree& t : c.forest().trees()) trees.push_back(forest::detail::treeToJson(t));
    json fc = json::array();
    for (int i : c.forestClasses()) fc.push_back(c.classes()[static_cast<size_t>(i)]);
    classifier["forest"] = {{"settings", forestSettingsJson(c.forestSettings())}, {"columns", c.forest().featureCount()},
                            {"classes", fc}, {"trees", trees}};
  }
  const ObjectModelProvenance& p = m.provenance;
  return {{"classes", c.classes()},
          {"descriptors",
           {{"kinds", kinds}, {"settings", descriptorSettingsToJson(c.descriptorSettings())},
            {"codebook", c.codebook().empty() ? json(nullptr) : codebookToJsonValue(c.codebook())}}},
          {"classifier", classifier},
          {"provenance",
           {{"created", p.createdUtc.empty() ? serial::utcNow() : p.createdUtc}, {"software", p.software}, {"sources", serial::asUtf8(p.sources)},
            {"objects", p.objects}, {"instances", p.instances}, {"seed", p.seed}, {"dataDigest", p.dataDigest}, {"note", p.note}}}};
}

int classIndexOf(const std::vector<std::string>& classes, const std::string& name, const std::string& path) {
  for (size_t i = 0; i < classes.size(); ++i)
    if (classes[i] == name) return static_cast<int>(i);
  throw BadInputError(path, "names class '" + name + "', which is not among the model's classes");
}

}  // namespace

std::string objectDataDigest(const ObjectDatabase& db) {
  const cv::Mat f = db.featureMatrix();
  std::uint64_t h = f.empty() ? 0 : serial::xxh3(f.data, f.total() * f.elemSize());
  const std::vector<int> l = db.labels();
  if (!l.empty()) h = serial::xxh3(l.data(), l.size() * sizeof(int), h);
  return serial::hex64(h);
}

void writeObjectModel(const ObjectModel& m, const std::string& path) {
  const json content = contentJson(m);
  serial::writeJsonFile(path, {{"format", kFormat}, {"version", kVersion}, {"digest", serial::contentDigest(content)}, {"content", content}});
}

ObjectModel readObjectModel(const std::string& path) try {
  const json doc = serial::readJsonFile(path);
  serial::checkFormat(doc, kFormat, kVersion, path);
  const json& c = serial::field(doc, "content", path);
  if (serial::stringField(doc, "digest", path) != serial::contentDigest(c))
    throw BadInputError(path, "the model's content does not match its digest: the file is corrupt or was edited");
  try {
    ObjectModel m;
    const auto classes = serial::field(c, "classes", path).get<std::vector<std::string>>();
    const json& d = serial::field(c, "descriptors", path);
    std::vector<DescriptorKind> kinds;
    for (const json& k : serial::field(d, "kinds", path)) kinds.push_back(parseDescriptorKind(k.get<std::string>()));
    if (kinds.empty()) throw BadInputError(path, "the model names no descriptor kinds");
    const DescriptorSettings settings = descriptorSettingsFromJson(serial::field(d, "settings", path), path);
    Codebook codebook;
    const json& cb = serial::field(d, "codebook", path);
    if (!cb.is_null()) codebook = codebookFromJsonValue(cb, path);
    const bool sift = std::find(kinds.begin(), kinds.end(), DescriptorKind::DenseSift) != kinds.end();
    if (sift && codebook.size() != settings.codebookWords)
      throw BadInputError(path, "dense SIFT needs a codebook of " + std::to_string(settings.codebookWords) + " words; the model holds " +
                                    std::to_string(codebook.size()));
    const json& cl = serial::field(c, "classifier", path);
    const ObjectClassifierKind kind = parseObjectClassifierKind(serial::stringField(cl, "kind", path));
    const int trainingEntries = serial::intField(cl, "trainingEntries", path);
    if (kind == ObjectClassifierKind::Knn) {
      const json& kj = serial::field(cl, "knn", path);
      KnnSettings s;
      s.k = serial::intField(kj, "k", path);
      s.lambdaScale = serial::numberField(kj, "lambdaScale", path);
      s.reliabilityThreshold = serial::numberField(kj, "reliabilityThreshold", path);
      s.maxPairs = serial::intField(kj, "maxPairs", path);
      s.seed = serial::field(kj, "seed", path).get<std::uint64_t>();
      std::vector<KnnFeatureStats> stats;
      const json& features = serial::field(kj, "features", path);
      if (features.size() != kinds.size())
        throw BadInputError(path, "the k-NN has statistics for " + std::to_string(features.size()) + " kinds, the model names " +
                                      std::to_string(kinds.size()));
      for (size_t k = 0; k < kinds.size(); ++k) {
        const json& f = features[k];
        if (serial::stringField(f, "kind", path) != descriptorName(kinds[k]))
          throw BadInputError(path, "the k-NN's statistics are not in the order of the descriptor kinds");
        KnnFeatureStats st;
        st.lambda = serial::numberField(f, "lambda", path);
        st.meanSquaredDistance = serial::numberField(f, "meanSquaredDistance", path);
        st.maxSquaredDistance = serial::numberField(f, "maxSquaredDistance", path);
        st.mean = serial::field(f, "mean", path).get<std::vector<float>>();
        st.scale = serial::field(f, "scale", path).get<std::vector<float>>();
        stats.push_back(std::move(st));
      }
      ObjectDatabase db;
      db.classes = classes, db.kinds = kinds, db.settings = settings, db.codebook = codebook;
      for (const json& e : serial::field(cl, "database", path)) {
        ObjectEntry entry;
        entry.classIndex = classIndexOf(classes, serial::stringField(e, "class", path), path);
        entry.instance = serial::stringField(e, "instance", path);
        entry.view = serial::stringField(e, "view", path);
        entry.parts = serial::field(e, "parts", path).get<std::vector<std::vector<float>>>();
        for (bool a : serial::field(e, "available", path).get<std::vector<bool>>()) entry.available.push_back(a ? 1 : 0);
        db.entries.push_back(std::move(entry));
      }
      if (static_cast<int>(db.entries.size()) != trainingEntries)
        throw BadInputError(path, "the database holds " + std::to_string(db.entries.size()) + " entries, trainingEntries says " +
                                      std::to_string(trainingEntries));
      db.validate(path);
      m.classifier = ObjectClassifier::knnFromParts(std::move(db), s, std::move(stats));
    } else {
      const json& fj = serial::field(cl, "forest", path);
      const forest::ForestSettings fs = forestSettingsFrom(serial::field(fj, "settings", path), path);
      std::vector<int> forestClasses;
      for (const json& n : serial::field(fj, "classes", path)) forestClasses.push_back(classIndexOf(classes, n.get<std::string>(), path));
      std::vector<forest::Tree> trees;
      for (const json& t : serial::field(fj, "trees", path)) trees.push_back(forest::detail::treeFromJson(t, path));
      auto rf = forest::RandomForest::fromTrees(static_cast<int>(forestClasses.size()), serial::intField(fj, "columns", path), std::move(trees));
      m.classifier = ObjectClassifier::forestFromParts(classes, kinds, settings, codebook, std::move(rf), fs, std::move(forestClasses),
                                                       trainingEntries);
    }
    const json& p = serial::field(c, "provenance", path);
    m.provenance.createdUtc = serial::stringField(p, "created", path);
    m.provenance.software = serial::stringField(p, "software", path);
    m.provenance.sources = serial::field(p, "sources", path).get<std::vector<std::string>>();
    m.provenance.objects = serial::intField(p, "objects", path);
    m.provenance.instances = serial::intField(p, "instances", path);
    m.provenance.seed = serial::field(p, "seed", path).get<std::uint64_t>();
    m.provenance.dataDigest = serial::stringField(p, "dataDigest", path);
    m.provenance.note = serial::stringField(p, "note", path);
    return m;
  } catch (const InvalidArgumentError& e) {
    throw BadInputError(path, e.what());
  } catch (const json::exception& e) {
    throw BadInputError(path, std::string("a field has the wrong type: ") + e.what());
  }
} catch (const nlohmann::json::exception& e) {
  serial::throwJsonContentError(path, e);
}

}  // namespace tof::objects
