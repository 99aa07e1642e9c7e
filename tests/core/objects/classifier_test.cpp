// Whole-object classifiers (core/objects/object_classifier.h), their model file, the descriptor
// tables and cross-validation. Synthetic descriptor vectors made here (no data file), except
// ObjectsClassifierReal, which reads the UW RGB-D Object frames in
// ../shared/data/washington_rgbd_samples/rgbd-uncropped-dataset (skipped when absent).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "core/error/errors.h"
#include "core/serial/atomic_file.h"
#include "core/objects/descriptor_table.h"
#include "core/objects/labelled_views.h"
#include "core/objects/object_crossval.h"
#include "core/objects/object_model_file.h"
#include "tests/support/test_support.h"

namespace tof::objects {
namespace {

using K = DescriptorKind;

/// A histogram of `bins` bins: a bump at `centre` (width 2 bins) plus jitter, summing to 1.
std::vector<float> bump(int bins, double centre, std::mt19937& rng) {
  std::uniform_real_distribution<double> jitter(0, 0.02);
  std::vector<float> h(static_cast<size_t>(bins));
  double sum = 0;
  for (int i = 0; i < bins; ++i) sum += h[static_cast<size_t>(i)] = static_cast<float>(std::exp(-0.5 * std::pow((i - centre) / 2.0, 2)) + jitter(rng));
  for (float& v : h) v = static_cast<float>(v / sum);
  return h;
}

/// Classes a, b, c (HOD bump at bins 8, 20, 32; Hu moments about 1, 2, 3), `instances` instances
/// each, `views` views an instance.
ObjectDatabase syntheticDatabase(int instances = 4, int views = 3, unsigned seed = 7) {
  ObjectDatabase db;
  db.classes = {"a", "b", "c"};
  db.kinds = {K::HistogramOfDepth, K::HuMoments};
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, 0.1);
  const int bins = descriptorLength(K::HistogramOfDepth, db.settings);
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < instances; ++i)
      for (int v = 0; v < views; ++v) {
        ObjectEntry e;
        e.classIndex = c;
        e.instance = db.classes[static_cast<size_t>(c)] + "_" + std::to_string(i + 1);
        e.view = e.instance + "_" + std::to_string(v + 1);
        e.parts.push_back(bump(bins, 8 + 12 * c + 0.5 * i, rng));
        std::vector<float> hu(7);
        for (float& x : hu) x = static_cast<float>(1 + c + noise(rng));
        e.parts.push_back(hu);
        e.available = {1, 1};
        db.entries.push_back(std::move(e));
      }
  return db;
}

std::vector<std::vector<float>> queryNear(const ObjectDatabase& db, int classIndex, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<float> hu(7, static_cast<float>(1 + classIndex));
  return {bump(descriptorLength(K::HistogramOfDepth, db.settings), 8 + 12 * classIndex + 0.7, rng), hu};
}

void expectFinite(const ObjectPrediction& p) {
  EXPECT_TRUE(std::isfinite(p.confidence));
  double sum = 0;
  for (float v : p.posterior) {
    EXPECT_TRUE(std::isfinite(v));
    sum += v;
  }
  EXPECT_NEAR(sum, 1.0, 1e-5);
  for (float r : p.reliability) EXPECT_TRUE(std::isfinite(r));
}

TEST(ClassifierKnn, KnownAnswerOnSyntheticDescriptors) {
  const ObjectDatabase db = syntheticDatabase();
  const ObjectClassifier knn = ObjectClassifier::trainKnn(db, KnnSettings{});
  for (int c = 0; c < 3; ++c) {
    const auto q = queryNear(db, c, 100 + c);
    const ObjectPrediction p = knn.predictParts(q, {1, 1});
    expectFinite(p);
    EXPECT_EQ(p.classIndex, c);
    EXPECT_EQ(p.className, db.classes[static_cast<size_t>(c)]);
    EXPECT_GT(p.confidence, 0.5f);
    EXPECT_TRUE(p.dropped.empty()) << p.note;
    EXPECT_EQ(db.entries[static_cast<size_t>(p.nearest)].classIndex, c);
  }
}

TEST(ClassifierKnn, LambdaIsInverseMeanSquaredDistanceOfTrainingPairs) {
  ObjectDatabase db = syntheticDatabase(1, 2);  // 6 entries: 15 pairs
  KnnSettings s;
  s.lambdaScale = 2.0;
  const ObjectClassifier knn = ObjectClassifier::trainKnn(db, s);
  double sum = 0;
  int pairs = 0;
  for (size_t i = 0; i < db.entries.size(); ++i)
    for (size_t j = i + 1; j < db.entries.size(); ++j) {
      const double d = bhattacharyyaDistance(db.entries[i].parts[0], db.entries[j].parts[0]);
      sum += d * d, ++pairs;
    }
  EXPECT_EQ(pairs, 15);
  EXPECT_NEAR(knn.knnStats()[0].meanSquaredDistance, sum / pairs, 1e-9);
  EXPECT_NEAR(knn.knnStats()[0].lambda, 2.0 / (sum / pairs), 1e-6);
  // Hu (not a histogram): z-scored columns, D^2 the mean squared difference; lambda likewise.
  EXPECT_NEAR(knn.knnStats()[1].lambda * knn.knnStats()[1].meanSquaredDistance, 2.0, 1e-9);
  EXPECT_EQ(knn.knnStats()[1].scale.size(), 7u);
}

TEST(ClassifierKnn, UnreliableFeatureIsDroppedAndReported) {
  const ObjectDatabase db = syntheticDatabase();
  const ObjectClassifier knn = ObjectClassifier::trainKnn(db, KnnSettings{});
  auto q = queryNear(db, 1, 5);
  q[1].assign(7, 500.0f);  // Hu moments far from every entry: best likelihood ~ 0
  const ObjectPrediction p = knn.predictParts(q, {1, 1});
  expectFinite(p);
  ASSERT_EQ(p.dropped.size(), 1u);
  EXPECT_EQ(p.dropped[0], K::HuMoments);
  EXPECT_LT(p.reliability[1], 0.3f);
  EXPECT_GT(p.reliability[0], 0.3f);
  EXPECT_NE(p.note.find("hu"), std::string::npos) << p.note;
  EXPECT_EQ(p.classIndex, 1);  // decided by HOD alone
  // A part without data is dropped and said so.
  const ObjectPrediction p2 = knn.predictParts(queryNear(db, 2, 6), {1, 0});
  ASSERT_EQ(p2.dropped.size(), 1u);
  EXPECT_NE(p2.note.find("lacks"), std::string::npos) << p2.note;
  EXPECT_EQ(p2.classIndex, 2);
  // Every feature unreliable: the most reliable kept, the note says so, still finite.
  KnnSettings strict;
  strict.reliabilityThreshold = 1.0;
  const ObjectPrediction p3 = ObjectClassifier::trainKnn(db, strict).predictParts(queryNear(db, 0, 7), {1, 1});
  expectFinite(p3);
  EXPECT_EQ(p3.used.size(), 1u);
  EXPECT_NE(p3.note.find("every feature failed"), std::string::npos) << p3.note;
}

TEST(ClassifierForest, TabularForestOnConcatenatedDescriptors) {
  const ObjectDatabase db = syntheticDatabase();
  auto fs = defaultObjectForestSettings();
  fs.trees = 30;
  const ObjectClassifier rf = ObjectClassifier::trainForest(db, fs);
  EXPECT_EQ(rf.forest().featureCount(), 41 + 7);
  EXPECT_EQ(rf.forestSettings().candidateFeatures, 7);  // round(sqrt(48))
  for (int c = 0; c < 3; ++c) {
    const ObjectPrediction p = rf.predictParts(queryNear(db, c, 50 + c), {1, 1});
    expectFinite(p);
    EXPECT_EQ(p.classIndex, c);
  }
}

TEST(ClassifierBadInput, EmptyOneClassAndMismatchedDescriptorSet) {
  ObjectDatabase empty = syntheticDatabase();
  empty.entries.clear();
  EXPECT_THROW(ObjectClassifier::trainKnn(empty, {}), InvalidArgumentError);
  EXPECT_THROW(ObjectClassifier::trainForest(empty, defaultObjectForestSettings()), InvalidArgumentError);
  ObjectDatabase one = syntheticDatabase();
  one.entries.erase(std::remove_if(one.entries.begin(), one.entries.end(), [](const ObjectEntry& e) { return e.classIndex != 0; }),
                    one.entries.end());
  try {
    ObjectClassifier::trainKnn(one, {});
    FAIL() << "one class accepted";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("one class"), std::string::npos) << e.what();
  }
  ObjectDatabase nan = syntheticDatabase();
  nan.entries[3].parts[1][2] = NAN;
  EXPECT_THROW(ObjectClassifier::trainKnn(nan, {}), BadInputError);

  const ObjectClassifier knn = ObjectClassifier::trainKnn(syntheticDatabase(), {});
  ObjectDescription d;
  d.kinds = {K::ShapeDistribution};
  d.parts.resize(1);
  d.parts[0].values.assign(static_cast<size_t>(descriptorLength(K::ShapeDistribution, DescriptorSettings{})), 0.0f);
  try {
    knn.predict(d);
    FAIL() << "a descriptor set that does not match the model was accepted";
  } catch (const InvalidArgumentError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("sd"), std::string::npos) << m;
    EXPECT_NE(m.find("hod,hu"), std::string::npos) << m;
  }
  auto q = queryNear(syntheticDatabase(), 0, 1);
  q[0].pop_back();
  EXPECT_THROW(knn.predictParts(q, {1, 1}), InvalidArgumentError);
  q = queryNear(syntheticDatabase(), 0, 1);
  q[1][0] = INFINITY;
  EXPECT_THROW(knn.predictParts(q, {1, 1}), InvalidArgumentError);
}

TEST(ClassifierModelFile, RoundTripDigestAndVersion) {
  test::TempDir dir;
  const ObjectDatabase db = syntheticDatabase();
  auto fs = defaultObjectForestSettings();
  fs.trees = 10;
  for (const bool forest : {false, true}) {
    ObjectModel m;
    m.classifier = forest ? ObjectClassifier::trainForest(db, fs) : ObjectClassifier::trainKnn(db, {});
    m.provenance.sources = {"synthetic vectors"};
    m.provenance.objects = static_cast<int>(db.entries.size());
    m.provenance.instances = db.instanceCount();
    m.provenance.dataDigest = objectDataDigest(db);
    const std::string path = dir.str(forest ? "forest.json" : "knn.json");
    writeObjectModel(m, path);
    const ObjectModel r = readObjectModel(path);
    EXPECT_EQ(r.classifier.kind(), m.classifier.kind());
    EXPECT_EQ(r.classifier.classes(), db.classes);
    EXPECT_EQ(r.classifier.kinds(), db.kinds);
    EXPECT_EQ(r.provenance.dataDigest, m.provenance.dataDigest);
    EXPECT_EQ(r.provenance.instances, 12);
    for (int c = 0; c < 3; ++c) {
      const auto q = queryNear(db, c, 9 + c);
      const auto a = m.classifier.predictParts(q, {1, 1}), b = r.classifier.predictParts(q, {1, 1});
      EXPECT_EQ(a.classIndex, b.classIndex);
      EXPECT_EQ(a.posterior, b.posterior);  // exact: floats round-trip
    }
    // An edit anywhere in the content is refused by the digest.
    std::string text = serial::readFileBytes(path);
    const size_t at = text.find("\"objects\": 36");  // the provenance: valid JSON after the edit
    ASSERT_NE(at, std::string::npos);
    std::string edited = text;
    edited.replace(at, 13, "\"objects\": 35");
    serial::writeFileAtomic(dir.str("edited.json"), edited);
    try {
      readObjectModel(dir.str("edited.json"));
      FAIL() << "an edited model was accepted";
    } catch (const BadInputError& e) {
      EXPECT_NE(std::string(e.what()).find("digest"), std::string::npos) << e.what();
    }
    // A newer version is refused as unsupported.
    std::string newer = text;
    newer.replace(newer.find("\"version\": 1"), 12, "\"version\": 9");
    serial::writeFileAtomic(dir.str("newer.json"), newer);
    EXPECT_THROW(readObjectModel(dir.str("newer.json")), UnsupportedFormatError);
  }
  EXPECT_THROW(readObjectModel(dir.str("missing.json")), FileNotFoundError);
}

TEST(ClassifierCrossval, FoldsNeverSplitAnInstance) {
  const ObjectDatabase db = syntheticDatabase(4, 3);  // 12 instances
  const FoldPlan plan = assignFolds(db, 10, FoldGrouping::Instance, 3);
  EXPECT_EQ(plan.folds, 10);
  EXPECT_FALSE(plan.leaveOneGroupOut);
  std::map<std::string, std::set<int>> foldsOf;
  for (size_t i = 0; i < db.entries.size(); ++i) foldsOf[db.entries[i].instance].insert(plan.foldOf[i]);
  EXPECT_EQ(foldsOf.size(), 12u);
  for (const auto& [inst, folds] : foldsOf) EXPECT_EQ(folds.size(), 1u) << inst;
  std::set<int> used(plan.foldOf.begin(), plan.foldOf.end());
  EXPECT_EQ(used.size(), 10u);
  // Same seed, same folds; another seed, another assignment.
  EXPECT_EQ(assignFolds(db, 10, FoldGrouping::Instance, 3).foldOf, plan.foldOf);
  // Fewer instances than folds: leave-one-instance-out, said so.
  const FoldPlan loo = assignFolds(syntheticDatabase(2, 3), 10, FoldGrouping::Instance, 3);
  EXPECT_TRUE(loo.leaveOneGroupOut);
  EXPECT_EQ(loo.folds, 6);
  EXPECT_NE(loo.note.find("leave-one-instance-out"), std::string::npos) << loo.note;
  EXPECT_THROW(assignFolds(db, 1, FoldGrouping::Instance, 3), InvalidArgumentError);

  CrossvalSettings s;
  s.sets = parseDescriptorSets("HOD=hod;HU=hu;BOTH=hod,hu");
  s.forest.trees = 20;
  int reports = 0;
  JobControl job;
  job.progress = [&](long, long, const std::string&) { ++reports; };
  const CrossvalResult r = crossValidate(db, s, job);
  EXPECT_EQ(reports, 3 * 2 * 10);
  ASSERT_EQ(r.cells.size(), 6u);
  for (const auto& c : r.cells) {
    EXPECT_EQ(c.total, 36);
    EXPECT_TRUE(std::isfinite(c.accuracy));
    EXPECT_GE(c.accuracy, 0.9) << c.set << " " << objectClassifierName(c.classifier);
  }
  EXPECT_NE(formatCrossvalTable(r).find("BOTH"), std::string::npos);
  EXPECT_EQ(crossValidate(db, s).cells[1].correct, r.cells[1].correct);  // deterministic
  CancelToken cancel;
  cancel.cancel();
  JobControl cancelled;
  cancelled.cancel = &cancel;
  EXPECT_THROW(crossValidate(db, s, cancelled), CancelledError);
  s.sets = parseDescriptorSets("SD=sd");
  EXPECT_THROW(crossValidate(db, s), InvalidArgumentError);  // the database holds no sd
}

TEST(ClassifierTables, CsvAndArffParseBack) {
  const ObjectDatabase db = syntheticDatabase(2, 2);  // 12 rows
  const FoldPlan plan = assignFolds(db, 10, FoldGrouping::Instance, 1);
  const std::string csv = descriptorTableCsv(db, plan.foldOf);
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  const size_t columns = static_cast<size_t>(std::count(line.begin(), line.end(), ',')) + 1;
  EXPECT_EQ(columns, 41u + 7u + 4u);
  EXPECT_EQ(line.substr(0, 6), "hod_0,");
  EXPECT_EQ(line.substr(line.size() - 29), "hu_6,instance,view,fold,class");
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(static_cast<size_t>(std::count(line.begin(), line.end(), ',')) + 1, columns);
    std::istringstream cells(line);
    std::string first;
    std::getline(cells, first, ',');
    EXPECT_FLOAT_EQ(std::stof(first), db.entries[static_cast<size_t>(rows - 1)].parts[0][0]);
  }
  EXPECT_EQ(rows, 12);
  const std::string arff = descriptorTableArff(db, plan.foldOf);
  std::istringstream ain(arff);
  int attributes = 0, data = 0;
  bool inData = false;
  std::string lastAttribute;
  while (std::getline(ain, line)) {
    if (line.rfind("@attribute", 0) == 0) ++attributes, lastAttribute = line;
    else if (line == "@data") inData = true;
    else if (inData && !line.empty()) ++data;
  }
  EXPECT_EQ(attributes, 41 + 7 + 3);
  EXPECT_EQ(lastAttribute, "@attribute class {'a','b','c'}");
  EXPECT_EQ(data, 12);
  EXPECT_THROW(descriptorTableCsv(db, {1, 2}), InvalidArgumentError);
}

// Data: ../shared/data/washington_rgbd_samples/rgbd-uncropped-dataset (apple, ball, bowl,
// cell_phone: 11 views of one instance each), so folds by view (10 folds over 11 views).
// Measured (docs/experiments/objects.md, "Classifiers"): k-NN 11/11 on HOD+SD and on SCESH;
// forest 10/11 on HOD+SD and SCESH. Asserted: at least 9 of 11 (two errors of margin).
TEST(ObjectsClassifierReal, UwObjectViewsFoldsByView) {
  std::string root;
  TOF_REQUIRE_SHARED_DATA("washington_rgbd_samples/rgbd-uncropped-dataset", root);
  std::string note;
  const auto views = loadLabelledViews(root, {}, {}, &note);
  ASSERT_EQ(views.size(), 11u) << note;
  const ObjectDatabase db = describeObjects(views, {K::HistogramOfDepth, K::ShapeDistribution, K::ScalableColour, K::ColourLayout,
                                                    K::EdgeHistogram, K::HuMoments, K::ShapeMeasures},
                                            DescriptorSettings{}, nullptr, 1);
  EXPECT_EQ(db.classes, (std::vector<std::string>{"apple", "ball", "bowl", "cell_phone"}));
  EXPECT_EQ(db.instanceCount(), 4);
  // One instance per class: folds by instance would test every class unseen; refused as such.
  const FoldPlan byInstance = assignFolds(db, 10, FoldGrouping::Instance, 1);
  EXPECT_TRUE(byInstance.leaveOneGroupOut);
  CrossvalSettings s;
  s.grouping = FoldGrouping::View;
  s.sets = parseDescriptorSets("3D=hod,sd;SCESH=scd,cld,ehd,hu,shape");
  const CrossvalResult r = crossValidate(db, s);
  EXPECT_EQ(r.plan.folds, 10);
  for (const auto& c : r.cells) {
    EXPECT_EQ(c.total, 11);
    EXPECT_GE(c.correct, 9) << c.set << " " << objectClassifierName(c.classifier) << "\n" << formatCrossvalTable(r);
  }
}

}  // namespace
}  // namespace tof::objects
