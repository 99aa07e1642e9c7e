// Per-cell confusion matrices and k-NN reliabilities of the cross-validation
// (core/objects/object_crossval.h), and the object crops dataset of a recording
// (core/objects/object_crops.h), and the k-NN's kept / dropped descriptors over a recording
// (core/objects/feature_reliability.h). Synthetic object-views recordings made here (no data file).
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <nlohmann/json.hpp>
#include <set>

#include "core/error/errors.h"
#include "core/objects/feature_reliability.h"
#include "core/objects/labelled_views.h"
#include "core/objects/object_crops.h"
#include "core/objects/object_crossval.h"
#include "core/synth/generator.h"
#include "tests/support/test_support.h"

namespace tof::objects {
namespace {

namespace fs = std::filesystem;

std::string viewsRecording(const test::TempDir& tmp, int frames) {
  const std::string folder = tmp.str("views");
  synth::SynthSettings s;
  s.kind = synth::SceneKind::ObjectViews;
  s.frames = frames;
  s.seed = 4;
  synth::writeSyntheticRecording(s, folder);
  return folder;
}

TEST(ObjectsCrossvalConfusion, EachCellsMatrixSumsToItsCountsAndItsDiagonalToItsCorrect) {
  const test::TempDir tmp;
  const auto views = loadLabelledViews(viewsRecording(tmp, 28), {});
  ASSERT_EQ(views.size(), 28u);
  CrossvalSettings s;
  s.folds = 4;
  s.sets = parseDescriptorSets("HOD=hod;SH=hu,shape;3D=hod,sd");
  const CrossvalResult r = crossValidateViews(views, {}, s);
  const size_t n = r.classes.size();
  ASSERT_EQ(n, 7u);
  ASSERT_EQ(r.cells.size(), 6u);
  for (const CrossvalCell& c : r.cells) {
    ASSERT_EQ(c.confusion.size(), n * n) << c.set;
    int sum = 0, diagonal = 0;
    for (size_t t = 0; t < n; ++t) {
      int row = 0;
      for (size_t p = 0; p < n; ++p) row += c.confusionAt(t, p, n);
      EXPECT_LE(row, c.perClassTotal[t]) << c.set << " row " << t;
      sum += row;
      diagonal += c.confusionAt(t, t, n);
      if (c.undecided == 0) {
        EXPECT_EQ(row, c.perClassTotal[t]);
        EXPECT_EQ(c.confusionAt(t, t, n), c.perClassCorrect[t]);
      }
    }
    EXPECT_EQ(sum + c.undecided, c.total) << c.set;
    EXPECT_EQ(diagonal, c.correct) << c.set;
    EXPECT_EQ(c.total, 28);
    if (c.classifier == ObjectClassifierKind::Knn) {
      const size_t kinds = s.sets[c.set == "HOD" ? 0 : c.set == "SH" ? 1 : 2].kinds.size();
      ASSERT_EQ(c.meanReliability.size(), kinds) << c.set;
      for (size_t k = 0; k < kinds; ++k) {
        EXPECT_GE(c.meanReliability[k], 0.0);
        EXPECT_LE(c.meanReliability[k], 1.0);
        EXPECT_EQ(c.keptOfKind(k) + c.droppedPerKind[k], c.total);
      }
    } else {
      EXPECT_TRUE(c.meanReliability.empty()) << "the forest has no reliabilities";
    }
  }
}

TEST(ObjectsCrossvalConfusion, JsonHoldsEachCellsConfusionRecallsAndReliabilities) {
  const test::TempDir tmp;
  const auto views = loadLabelledViews(viewsRecording(tmp, 14), {});
  CrossvalSettings s;
  s.folds = 2;
  s.grouping = FoldGrouping::View;
  s.sets = parseDescriptorSets("HOD=hod;SH=hu,shape");
  const CrossvalResult r = crossValidateViews(views, {}, s);
  const nlohmann::json j = nlohmann::json::parse(crossvalToJson(r));
  const size_t n = r.classes.size();
  ASSERT_EQ(j.at("classes").size(), n);
  ASSERT_EQ(j.at("cells").size(), r.cells.size());
  for (size_t i = 0; i < r.cells.size(); ++i) {
    const CrossvalCell& c = r.cells[i];
    const nlohmann::json& cell = j["cells"][i];
    EXPECT_EQ(cell.at("set").get<std::string>(), c.set);
    const nlohmann::json& m = cell.at("confusion");
    ASSERT_EQ(m.size(), n) << c.set;
    int sum = 0, diagonal = 0;
    for (size_t t = 0; t < n; ++t) {
      ASSERT_EQ(m[t].size(), n);
      for (size_t p = 0; p < n; ++p) {
        EXPECT_EQ(m[t][p].get<int>(), c.confusionAt(t, p, n)) << c.set << " " << t << "," << p;
        sum += m[t][p].get<int>();
      }
      diagonal += m[t][t].get<int>();
      const nlohmann::json& pc = cell.at("per_class")[t];
      EXPECT_EQ(pc.at("class").get<std::string>(), r.classes[t]);
      EXPECT_EQ(pc.at("total").get<int>(), c.perClassTotal[t]);
      EXPECT_EQ(pc.at("correct").get<int>(), c.perClassCorrect[t]);
      if (c.perClassTotal[t] > 0) {
        EXPECT_DOUBLE_EQ(pc.at("recall").get<double>(), double(c.perClassCorrect[t]) / c.perClassTotal[t]);
      } else {
        EXPECT_TRUE(pc.at("recall").is_null());
      }
    }
    EXPECT_EQ(sum + cell.at("undecided").get<int>(), c.total) << c.set;
    EXPECT_EQ(diagonal, cell.at("correct").get<int>()) << c.set;
    const nlohmann::json& rel = cell.at("mean_reliability");
    if (c.classifier == ObjectClassifierKind::Knn) {
      const auto& kinds = r.sets[i / r.classifiers.size()].kinds;
      ASSERT_EQ(rel.size(), kinds.size()) << c.set;
      for (size_t k = 0; k < kinds.size(); ++k) EXPECT_DOUBLE_EQ(rel.at(descriptorName(kinds[k])).get<double>(), c.meanReliability[k]);
    } else {
      EXPECT_TRUE(rel.empty()) << "the forest has no reliabilities";
    }
  }
}

TEST(FeatureReliability, CountsWhatTheKnnKeptAndDroppedOverARecording) {
  const test::TempDir tmp;
  const std::string rec = viewsRecording(tmp, 14);
  const auto views = loadLabelledViews(rec, {});
  // Trained on the first 7 views only, so the others' descriptors are not all near an entry.
  const std::vector<LabelledObject> half(views.begin(), views.begin() + 7);
  KnnSettings ks;
  ks.reliabilityThreshold = 0.6;
  const ObjectClassifier knn = ObjectClassifier::trainKnn(
      describeObjects(half, {DescriptorKind::HistogramOfDepth, DescriptorKind::HuMoments, DescriptorKind::ShapeMeasures}, {}, nullptr, 1), ks);
  const io::RecordingReader reader(rec);
  const FeatureReliability f = featureReliability(knn, reader, {});
  ASSERT_EQ(f.kinds, knn.kinds());
  ASSERT_EQ(f.frames.size(), 14u);
  // The same counts from segmenting and classifying frame by frame.
  std::vector<int> kept(3, 0), dropped(3, 0);
  int predictions = 0;
  for (int i = 0; i < reader.frameCount(); ++i) {
    const FrameObjects fo = segmentObjects(reader.readFrame(i), reader.rig(), {});
    EXPECT_EQ(f.frames[static_cast<size_t>(i)].objects, static_cast<int>(fo.objects.size()));
    std::vector<int> frameDropped(3, 0);
    for (const auto& o : fo.objects) {
      const ObjectPrediction p = knn.classify(o);
      ++predictions;
      for (size_t k = 0; k < 3; ++k) {
        const bool d = std::find(p.dropped.begin(), p.dropped.end(), f.kinds[k]) != p.dropped.end();
        dropped[k] += d, kept[k] += !d, frameDropped[k] += d;
      }
    }
    EXPECT_EQ(f.frames[static_cast<size_t>(i)].dropped, frameDropped) << "frame " << i;
  }
  EXPECT_EQ(f.predictions, predictions);
  EXPECT_EQ(f.kept, kept);
  EXPECT_EQ(f.dropped, dropped);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(f.kept[k] + f.dropped[k], f.predictions);
    EXPECT_GE(f.meanReliability[k], 0.0);
    EXPECT_LE(f.meanReliability[k], 1.0);
  }
  // A forest drops nothing: refused, naming it.
  const ObjectClassifier forest = ObjectClassifier::trainForest(describeObjects(half, {DescriptorKind::HuMoments}, {}, nullptr, 1),
                                                                defaultObjectForestSettings());
  try {
    featureReliability(forest, reader, {});
    FAIL() << "a forest was accepted";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("forest"), std::string::npos) << e.what();
  }
}

TEST(ObjectCrops, OneFolderPerClassMasksTheCropsSizeAndAnIndex) {
  const test::TempDir tmp;
  const io::RecordingReader reader(viewsRecording(tmp, 14));
  const std::string out = tmp.str("crops");
  long reports = 0;
  JobControl job;
  job.progress = [&](long, long, const std::string&) { ++reports; };
  const CropsExportSummary sum = exportObjectCrops(reader, out, {}, job);
  EXPECT_EQ(sum.frames, 14);
  EXPECT_EQ(reports, 14);
  ASSERT_GT(sum.objects, 0);
  ASSERT_EQ(sum.perClass.size(), 1u);
  EXPECT_EQ(sum.perClass.at("object"), sum.objects);
  int crops = 0;
  for (const auto& e : fs::directory_iterator(fs::path(out) / "object")) {
    const std::string name = e.path().filename().string();
    if (name.find("_mask") != std::string::npos) continue;
    ++crops;
    const cv::Mat crop = cv::imread(e.path().string(), cv::IMREAD_UNCHANGED);
    const std::string maskName = name.substr(0, name.size() - 4) + "_mask.png";
    const cv::Mat mask = cv::imread((e.path().parent_path() / maskName).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(crop.empty()) << name;
    ASSERT_FALSE(mask.empty()) << maskName;
    EXPECT_EQ(crop.type(), CV_8UC3);
    EXPECT_EQ(mask.type(), CV_8UC1);
    EXPECT_EQ(crop.size(), mask.size()) << name;
    EXPECT_GT(cv::countNonZero(mask), 0) << maskName;
  }
  EXPECT_EQ(crops, sum.objects);
  const std::string index = test::fileBytes(fs::path(out) / "crops.csv");
  EXPECT_EQ(index.rfind("class,crop,mask,frame,id,", 0), 0u);
  EXPECT_EQ(std::count(index.begin(), index.end(), '\n'), sum.objects + 1);
  // No staging folder is left beside it.
  for (const auto& e : fs::directory_iterator(tmp.path())) EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos);
}

TEST(ObjectCrops, ClassifierNamesTheFolders) {
  const test::TempDir tmp;
  const std::string rec = viewsRecording(tmp, 14);
  const auto views = loadLabelledViews(rec, {});
  const ObjectClassifier knn = ObjectClassifier::trainKnn(
      describeObjects(views, {DescriptorKind::HistogramOfDepth, DescriptorKind::HuMoments, DescriptorKind::ShapeMeasures}, {}, nullptr, 1), {});
  CropsExportOptions o;
  o.classifier = &knn;
  const CropsExportSummary sum = exportObjectCrops(io::RecordingReader(rec), tmp.str("crops"), o);
  EXPECT_GE(sum.perClass.size(), 5u) << "14 frames of 7 categories";
  std::set<std::string> known(knn.classes().begin(), knn.classes().end());
  known.insert("undecided");
  for (const auto& [cls, count] : sum.perClass) {
    EXPECT_TRUE(known.count(cls)) << cls;
    EXPECT_TRUE(fs::is_directory(fs::path(tmp.str("crops")) / cls));
    EXPECT_GT(count, 0);
  }
}

TEST(ObjectCrops, CancelledOrRefusedLeavesNothing) {
  const test::TempDir tmp;
  const io::RecordingReader reader(viewsRecording(tmp, 7));
  CancelToken cancel;
  JobControl job;
  job.cancel = &cancel;
  job.progress = [&](long done, long, const std::string&) {
    if (done == 3) cancel.cancel();
  };
  const std::string out = tmp.str("crops");
  EXPECT_THROW(exportObjectCrops(reader, out, {}, job), CancelledError);
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(tmp.path())) EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos);
  // A folder with something in it is refused, untouched.
  fs::create_directories(out);
  test::fileBytes(reader.folder() + "/recording.json");
  { std::FILE* f = std::fopen((out + "/keep.txt").c_str(), "w"); std::fputs("mine", f); std::fclose(f); }
  try {
    exportObjectCrops(reader, out, {});
    FAIL() << "a non-empty folder was written into";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find(out), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not empty"), std::string::npos) << e.what();
  }
  EXPECT_EQ(test::listFiles(out), std::vector<std::string>{"keep.txt"});
  EXPECT_EQ(classFolderName("a/b:c"), "a_b_c");
  EXPECT_EQ(classFolderName(".."), "_.");
  EXPECT_EQ(classFolderName(""), "_");
}

}  // namespace
}  // namespace tof::objects
