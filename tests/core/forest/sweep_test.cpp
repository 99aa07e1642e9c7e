// Parameter sweeps (core/forest/sweep) on a small synthetic object-mix recording: each point's
// model is bit for bit the one a separate training with the same settings and seed makes, and its
// figures those of that model on the held-out frames; a cancel after k points keeps k (and k models
// in the project's history, nothing half written); no held-out frames and bad parameters or values
// are refused naming what is wrong.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/features/recording_features.h"
#include "core/forest/model_file.h"
#include "core/forest/sweep.h"
#include "core/io/recording.h"
#include "core/project/project.h"
#include "core/synth/generator.h"
#include "tests/support/test_support.h"

namespace tof::forest {
namespace {

namespace fs = std::filesystem;

class SweepTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<test::TempDir>();
    synth::SynthSettings s;
    s.kind = synth::SceneKind::ObjectMix;
    s.frames = 5;
    s.seed = 4;
    synth::writeSyntheticRecording(s, recording());
    // A project on it whose frames 0 and 1 are painted (with their ground truth): 2-4 are held out.
    project::Project p;
    p.folder = project();
    p.name = "sweep";
    const io::RecordingReader reader(recording());
    p.classes = reader.info().classes;
    p.recordings.push_back({"rec", fs::absolute(recording()).string()});
    project::saveProject(p);
    for (int f : {0, 1}) project::saveLabels(p, "rec", f, reader.readFrame(f).groundTruth);
  }
  static void TearDownTestSuite() { dir_.reset(); }
  static std::string recording() { return dir_->str("rec"); }
  static std::string project() { return dir_->str("project"); }

  static SweepOptions options() {
    SweepOptions o;
    o.base.features = features::presetSpec("texture-depth-0.1");
    o.base.features.poolSize = 120;
    o.base.forest.trees = 2;
    o.base.forest.maxDepth = 6;
    o.base.forest.candidateFeatures = 40;
    return o;
  }
  /// A model file's bytes without what differs from run to run or by caller.
  static std::string bytesOf(const PixelModel& m) {
    Provenance p = m.provenance;
    p.createdUtc.clear();
    p.trainingSeconds = 0;
    p.software.clear();
    p.sources.clear();
    p.heldOut.clear();
    const std::string path = dir_->str("model.tofforest");
    writePixelModel(m, p, path);
    return test::fileBytes(path);
  }

  static std::unique_ptr<test::TempDir> dir_;
};
std::unique_ptr<test::TempDir> SweepTest::dir_;

template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const InvalidArgumentError& e) {
    return e.what();
  }
  return "(no InvalidArgumentError)";
}

TEST(SweepSpec, ParsesNamesValuesAndRanges) {
  const SweepSpec s = SweepSpec::parse({"trees=5,10,20", "max-depth=8,12"});
  ASSERT_EQ(s.axes.size(), 2u);
  EXPECT_EQ(s.axes[0].parameter, "trees");
  EXPECT_EQ(s.axes[0].values, (std::vector<std::string>{"5", "10", "20"}));
  EXPECT_EQ(s.axes[1].parameter, "max-depth");
  EXPECT_EQ(s.pointCount(), 6);
  EXPECT_EQ(s.valueIndices(4), (std::vector<int>{2, 0}));
  EXPECT_EQ(s.describe(4), "trees=20, max-depth=8");
  const TrainingSettings t = s.settingsAt(TrainingSettings{}, 5);
  EXPECT_EQ(t.forest.trees, 20);
  EXPECT_EQ(t.forest.maxDepth, 12);
  EXPECT_EQ(SweepAxis::parse("depth=1-20:5").values, (std::vector<std::string>{"1", "6", "11", "16"}));
  EXPECT_EQ(SweepAxis::parse("trees=1-3").values, (std::vector<std::string>{"1", "2", "3"}));
  const SweepAxis presets = SweepAxis::parse("features=texture-0.1,depth-0.07");
  EXPECT_FALSE(presets.numeric());
  const TrainingSettings d = SweepSpec{{presets}}.settingsAt(TrainingSettings{}, 1);
  EXPECT_FALSE(d.features.uses(features::FeatureKind::Texture));
  EXPECT_TRUE(d.features.uses(features::FeatureKind::Fpfh));
  EXPECT_EQ(SweepSpec::parse({"neighbourhood=exact,integral-image"}).settingsAt(TrainingSettings{}, 1).features.surface.neighbourhood,
            geometry::Neighbourhood::IntegralImage);
}

TEST(SweepSpec, RefusesBadNamesAndValuesNamingTheParameter) {
  EXPECT_NE(errorOf([] { SweepAxis::parse("leaves=1,2"); }).find("no sweep parameter 'leaves'"), std::string::npos);
  EXPECT_NE(errorOf([] { SweepAxis::parse("trees"); }).find("NAME=V1,V2"), std::string::npos);
  EXPECT_NE(errorOf([] { SweepAxis::parse("trees="); }).find("trees has no value"), std::string::npos);
  EXPECT_NE(errorOf([] { SweepAxis::parse("trees=5,ten"); }).find("sweep parameter trees: 'ten' is not a whole number"),
            std::string::npos);
  EXPECT_NE(errorOf([] { SweepAxis::parse("trees=5,5"); }).find("'5' is given twice"), std::string::npos);
  EXPECT_NE(errorOf([] { SweepAxis::parse("neighbourhood=exact,sphere"); }).find("neighbourhood: 'sphere'"), std::string::npos);
  EXPECT_NE(errorOf([] { SweepAxis::parse("features=texture-0.1,nope"); }).find("unknown feature preset 'nope'"), std::string::npos);
  EXPECT_NE(errorOf([] { SweepSpec::parse({"trees=1", "trees=2"}); }).find("trees is given twice"), std::string::npos);
  EXPECT_NE(errorOf([] { SweepSpec::parse({"trees=1", "pool=2", "max-depth=3"}); }).find("one or two parameters"), std::string::npos);
  // Out of range: the parameter, the value and its range are named.
  const std::string trees = errorOf([] { SweepSpec::parse({"trees=5,0"}).validate(TrainingSettings{}); });
  EXPECT_NE(trees.find("sweep parameter trees: value '0' is outside its range 1..1000"), std::string::npos) << trees;
  const std::string depth = errorOf([] { SweepSpec::parse({"trees=5", "max-depth=8,100"}).validate(TrainingSettings{}); });
  EXPECT_NE(depth.find("sweep parameter max-depth: value '100'"), std::string::npos) << depth;
  const std::string fraction = errorOf([] { SweepSpec::parse({"fraction=0.5,1.5"}).validate(TrainingSettings{}); });
  EXPECT_NE(fraction.find("sweep parameter fraction: value '1.5'"), std::string::npos) << fraction;
  const std::string sub = errorOf([] { SweepSpec::parse({"subsampling=2,17"}).validate(TrainingSettings{}); });
  EXPECT_NE(sub.find("sweep parameter subsampling: value '17'"), std::string::npos) << sub;
  // runSweep refuses before reading a frame.
  const std::string run = errorOf([] { runSweep("/no/such/recording", SweepSpec::parse({"min-leaf=0"}), SweepOptions{}); });
  EXPECT_NE(run.find("sweep parameter min-leaf: value '0'"), std::string::npos) << run;
}

TEST_F(SweepTest, PointsAreTheModelsOfSeparateTrainingsBitForBit) {
  SweepOptions o = options();
  o.holdOutEvery = 3;  // frame 2 held out, 0, 1, 3, 4 trained on
  const SweepSpec spec = SweepSpec::parse({"trees=1,3", "pool=80,120"});
  std::vector<int> seen;
  SweepProgress last;
  const SweepResult r = runSweep(recording(), spec, o, {}, [&](const SweepPoint& p, const SweepProgress& progress) {
    seen.push_back(p.index);
    last = progress;
    EXPECT_TRUE(std::isfinite(progress.estimatedTotalSeconds));
    EXPECT_GE(progress.estimatedTotalSeconds, 0);
  });
  EXPECT_FALSE(r.cancelled);
  ASSERT_EQ(r.points.size(), 4u);
  EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3}));  // one preparation: spec order
  EXPECT_EQ(last.done, 4);
  EXPECT_EQ(r.trainingFrames, 4);
  EXPECT_EQ(r.heldOutFrames, 1);

  features::LabelledFrames train = features::prepareLabelled(recording(), {}, o.base.features, o.base.preprocess);
  const features::LabelledFrames held = features::holdOutEveryNth(train, 3);
  for (const SweepPoint& p : r.points) {
    const TrainingSettings s = spec.settingsAt(o.base, p.index);
    const PixelModel alone = trainPixelModel(train.features, train.labels, train.classes, s.features, s.preprocess, s.forest);
    EXPECT_EQ(bytesOf(*p.model), bytesOf(alone)) << spec.describe(p.index);
    const auto m = evaluation::computeMetrics(confusionOn(alone, held.features, held.labels));
    EXPECT_EQ(p.metrics.globalAccuracy, m.globalAccuracy);
    EXPECT_EQ(p.metrics.averageAccuracy, m.averageAccuracy);
    EXPECT_EQ(p.metrics.meanIou, m.meanIou);
    EXPECT_EQ(p.metrics.averageAccuracyNoBackground, m.averageAccuracyNoBackground);
    EXPECT_GT(p.trainSeconds, 0);
    EXPECT_GT(p.predictMsPerFrame, 0);
    EXPECT_EQ(p.model->forestSettings.trees, s.forest.trees);
  }
  // The table: a header and one row per point in spec order.
  const std::string csv = sweepCsv(r);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  EXPECT_EQ(csv.rfind("trees,pool,global_accuracy,class_average_accuracy,", 0), 0u) << csv;
  EXPECT_NE(csv.find("\n3,120,"), std::string::npos) << csv;
}

TEST_F(SweepTest, APreparingParameterPreparesPerValueAndStillEqualsSeparateTraining) {
  SweepOptions o = options();
  o.holdOutEvery = 5;
  const SweepSpec spec = SweepSpec::parse({"trees=1,2", "subsampling=2,3"});  // the second axis prepares: it runs outer
  std::vector<int> seen;
  const SweepResult r = runSweep(recording(), spec, o, {}, [&](const SweepPoint& p, const SweepProgress&) { seen.push_back(p.index); });
  EXPECT_EQ(seen, (std::vector<int>{0, 2, 1, 3}));
  const TrainingSettings s = spec.settingsAt(o.base, 3);
  features::LabelledFrames train = features::prepareLabelled(recording(), {}, s.features, s.preprocess);
  features::holdOutEveryNth(train, 5);
  const PixelModel alone = trainPixelModel(train.features, train.labels, train.classes, s.features, s.preprocess, s.forest);
  const auto order = r.inSpecOrder();
  ASSERT_EQ(order.size(), 4u);
  EXPECT_EQ(bytesOf(*order[3]->model), bytesOf(alone));
}

TEST_F(SweepTest, AProjectHoldsOutItsUnpaintedGroundTruthFramesAndACancelKeepsTheFinishedPoints) {
  SweepOptions o = options();
  o.keepModelsIn = project();
  o.software = "sweep test";
  const SweepSpec spec = SweepSpec::parse({"max-depth=2,4,6,8"});
  const SweepPlan plan = planSweep(project(), spec, o);
  EXPECT_EQ(plan.points, 4);
  EXPECT_EQ(plan.trainingFrames, 2);
  EXPECT_EQ(plan.heldOutFrames, 3);
  EXPECT_EQ(plan.preparations, 1);
  CancelToken cancel;
  JobControl job;
  job.cancel = &cancel;
  long reports = 0;
  job.progress = [&](long done, long total, const std::string&) {
    EXPECT_LE(done, total);
    ++reports;
  };
  const SweepResult r = runSweep(project(), spec, o, job, [&](const SweepPoint&, const SweepProgress& p) {
    if (p.done == 2) cancel.cancel();
  });
  EXPECT_TRUE(r.cancelled);
  ASSERT_EQ(r.points.size(), 2u);
  EXPECT_GT(reports, 0);
  EXPECT_EQ(r.heldOutFrames, 3);
  EXPECT_EQ(r.trainingFrames, 2);
  // Two models in the history, each whole and named by the result; nothing else in models/.
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(fs::path(project()) / "models")) files.push_back(e.path().filename().string());
  ASSERT_EQ(files.size(), 2u);
  for (const SweepPoint& p : r.points) {
    ASSERT_FALSE(p.modelFile.empty());
    const PixelModel back = readPixelModel(p.modelFile);
    EXPECT_EQ(bytesOf(back), bytesOf(*p.model));
    EXPECT_EQ(back.provenance.software, "sweep test");
    EXPECT_EQ(back.provenance.heldOut.at("frames"), 3);
    EXPECT_EQ(back.provenance.heldOut.at("averageAccuracy"), p.metrics.averageAccuracy);
  }
  // The held-out figures are those of the model on frames 2-4 (their ground truth), as Evaluate Models counts them.
  const features::LabelledFrames held = features::prepareHeldOut(features::unpaintedGroundTruthFrames(project()),
                                                                 project::loadProject(project()).classes, o.base.features, o.base.preprocess);
  ASSERT_EQ(held.features.size(), 3u);
  const auto m = evaluation::computeMetrics(confusionOn(*r.points[0].model, held.features, held.labels));
  EXPECT_EQ(r.points[0].metrics.globalAccuracy, m.globalAccuracy);
  EXPECT_EQ(r.points[0].metrics.pixels, m.pixels);
}

TEST_F(SweepTest, NoHeldOutFramesIsAClearErrorBeforeAnyTraining) {
  const SweepSpec spec = SweepSpec::parse({"trees=1,2"});
  const SweepPlan plan = planSweep(recording(), spec, options());
  EXPECT_EQ(plan.heldOutFrames, 0);
  const std::string e = errorOf([&] { runSweep(recording(), spec, options()); });
  EXPECT_NE(e.find("no held-out frames"), std::string::npos) << e;
  EXPECT_NE(e.find("hold out every n-th frame"), std::string::npos) << e;
  EXPECT_NE(e.find("--hold-out-every"), std::string::npos) << e;
  SweepOptions tooMany = options();
  tooMany.holdOutEvery = 6;  // of 5 frames
  const std::string e6 = errorOf([&] { runSweep(recording(), spec, tooMany); });
  EXPECT_NE(e6.find("no held-out frames"), std::string::npos) << e6;
  SweepOptions notProject = options();
  notProject.holdOutEvery = 2;
  notProject.keepModelsIn = recording();
  const std::string e7 = errorOf([&] { runSweep(recording(), spec, notProject); });
  EXPECT_NE(e7.find("is not a project"), std::string::npos) << e7;
}

TEST(SweepEstimate, ScalesTheFirstPointsTime) {
  // 10 s first point of which 4 s preparing: 6 s a further point, 4 s a further preparation.
  EXPECT_DOUBLE_EQ(estimateSweepSeconds(10, 4, 100, 1), 10 + 99 * 6);
  EXPECT_DOUBLE_EQ(estimateSweepSeconds(10, 4, 4, 2), 10 + 3 * 6 + 4);
  EXPECT_DOUBLE_EQ(estimateSweepSeconds(10, 4, 1, 1), 10);
}

}  // namespace
}  // namespace tof::forest
