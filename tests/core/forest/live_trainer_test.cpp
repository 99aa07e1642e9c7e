// The workbench's retraining (forest::LiveTrainer) on a synthetic object-mix recording with
// ground truth: a frame is prepared once however often it is trained on, the model is the one
// tofcli trains on the same labels (prepareLabelled, no cache), Live mode's budget thins, and a
// cancel in preparation or in the forest leaves a trainer that trains as a fresh one does; the
// recording is opened once across retrainings, and a replaced calibration needs a new trainer.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <memory>
#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/features/recording_features.h"
#include "core/forest/live_trainer.h"
#include "core/forest/model_file.h"
#include "core/forest/training_budget.h"
#include "core/io/recording.h"
#include "core/synth/generator.h"
#include "tests/support/test_support.h"

namespace tof::forest {
namespace {

class LiveTrainerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<test::TempDir>();
    synth::SynthSettings s;
    s.kind = synth::SceneKind::ObjectMix;
    s.frames = 5;
    s.seed = 4;
    synth::writeSyntheticRecording(s, folder());
  }
  static void TearDownTestSuite() { dir_.reset(); }
  static std::string folder() { return dir_->str("rec"); }

  static features::FeatureSpec spec() {
    features::FeatureSpec s = features::presetSpec("texture-depth-0.1");
    s.poolSize = 300;
    return s;
  }
  static ForestSettings forest() {
    ForestSettings f;
    f.trees = 3;
    f.maxDepth = 8;
    f.candidateFeatures = 100;
    return f;
  }
  /// The ground truth of `frames` as painted labels.
  static std::map<int, cv::Mat> truth(const std::vector<int>& frames) {
    const io::RecordingReader reader(folder());
    std::map<int, cv::Mat> out;
    for (int f : frames) out[f] = reader.readFrame(f).groundTruth;
    return out;
  }
  static labels::ClassTable classes() { return io::RecordingReader(folder()).info().classes; }
  LiveTraining train(LiveTrainer& t, const std::vector<int>& frames, int shown = 4, bool live = false, long budget = 10000,
                     const JobControl& job = {}) {
    return t.train(truth(frames), classes(), forest(), shown, live, budget, job);
  }
  /// A model file's bytes without what differs from run to run (time, duration) or by caller
  /// (software, sources).
  std::string bytesOf(PixelModel m) {
    m.provenance.createdUtc.clear();
    m.provenance.trainingSeconds = 0;
    m.provenance.software.clear();
    m.provenance.sources.clear();
    const std::string path = dir_->str("model.tofforest");
    writePixelModel(m, path);
    return test::fileBytes(path);
  }

  static std::unique_ptr<test::TempDir> dir_;
};
std::unique_ptr<test::TempDir> LiveTrainerTest::dir_;

TEST_F(LiveTrainerTest, AddingAFramePreparesOnlyThatFrame) {
  LiveTrainer t(folder(), spec(), preprocess::PreprocessSettings{});
  const LiveTraining first = train(t, {0, 1});
  EXPECT_EQ(first.preparedFrames, 2);
  const size_t cached = t.cachedPixels();
  EXPECT_GT(cached, 0u);
  const LiveTraining second = train(t, {0, 1, 3});
  EXPECT_EQ(second.preparedFrames, 1);
  EXPECT_EQ(t.framesPrepared(), 3);
  EXPECT_EQ(t.frameOrder(), (std::vector<int>{0, 1, 3}));
  EXPECT_GT(t.cachedPixels(), cached);  // frame 3's pixels joined those kept
  EXPECT_EQ(second.model->provenance.trainingFrames, 3);
  // Frame 1's labels erased, frame 2 painted first, then 0: only 2 is new; 1 keeps its place.
  std::map<int, cv::Mat> labels = truth({0, 2, 3});
  labels[1] = cv::Mat::zeros(labels[0].size(), CV_16UC1);  // an image without labels is no labelled frame
  const LiveTraining third = t.train(labels, classes(), forest(), 4, false, 10000);
  EXPECT_EQ(third.preparedFrames, 1);
  EXPECT_EQ(t.frameOrder(), (std::vector<int>{0, 1, 3, 2}));
  // The shown frame (unlabelled here) is predicted, as it would be from its own preparation.
  const io::RecordingReader reader(folder());
  const PixelPrediction expected = predictFrame(*third.model, features::prepareFrame(reader.readFrame(4), reader.rig(), spec(), {}));
  ASSERT_FALSE(third.prediction.label.empty());
  EXPECT_EQ(cv::countNonZero(third.prediction.label != expected.label), 0);
  EXPECT_GT(third.ms, 0);
  EXPECT_EQ(t.framesPrepared(), 4);  // the shown frame's features are not kept
}

TEST_F(LiveTrainerTest, ModelIsTofcliTrainsOnTheSameLabelsAndRetrainingRepeatsIt) {
  // tofcli train on a recording: prepareLabelled (its ground truth), trainPixelModel, no cache.
  const features::LabelledFrames data = features::prepareLabelled(folder(), {0, 1, 3}, spec(), preprocess::PreprocessSettings{});
  const std::string cli = bytesOf(trainPixelModel(data.features, data.labels, data.classes, spec(), preprocess::PreprocessSettings{}, forest()));

  LiveTrainer incremental(folder(), spec(), preprocess::PreprocessSettings{});
  train(incremental, {0, 1});
  const LiveTraining a = train(incremental, {0, 1, 3});  // features of 0 and 1 from the cache
  const LiveTraining b = train(incremental, {0, 1, 3});  // every row from the cache
  LiveTrainer fresh(folder(), spec(), preprocess::PreprocessSettings{});
  const LiveTraining c = train(fresh, {0, 1, 3});
  EXPECT_EQ(bytesOf(*a.model), cli);
  EXPECT_EQ(bytesOf(*b.model), cli);
  EXPECT_EQ(bytesOf(*c.model), cli);
}

TEST_F(LiveTrainerTest, LiveModeThinsToItsBudgetAndTrainDoesNot) {
  LiveTrainer t(folder(), spec(), preprocess::PreprocessSettings{});
  const LiveTraining all = train(t, {0, 1}, 4, false, 1500);
  EXPECT_EQ(all.labelledOnGrid, 0);
  const LiveTraining roomy = train(t, {0, 1}, 4, true, 1000000);
  EXPECT_EQ(roomy.labelledOnGrid, 0);  // within the budget nothing is thinned
  EXPECT_EQ(bytesOf(*roomy.model), bytesOf(*all.model));

  const LiveTraining live = train(t, {0, 1}, 4, true, 1500);
  const std::map<int, cv::Mat> labels = truth({0, 1});
  const ThinnedLabels thin = thinLabelsToBudget({labels.at(0), labels.at(1)}, spec().subsampling, 1500);
  ASSERT_LT(thin.after, thin.before);
  EXPECT_EQ(live.labelledOnGrid, thin.before);
  EXPECT_GT(all.model->provenance.trainingPixels, 1500);
  EXPECT_LE(live.model->provenance.trainingPixels, thin.after);
  EXPECT_LT(live.model->provenance.trainingPixels, all.model->provenance.trainingPixels);
  EXPECT_EQ(live.model->classCount(), all.model->classCount());  // every class keeps examples
}

TEST_F(LiveTrainerTest, CancelInPreparationOrInTheForestLeavesItUsable) {
  LiveTrainer reference(folder(), spec(), preprocess::PreprocessSettings{});
  const std::string expected = bytesOf(*train(reference, {0, 1, 3}).model);
  LiveTrainingMessages messages;
  messages.training = "growing";
  LiveTrainer t(folder(), spec(), preprocess::PreprocessSettings{});
  {  // cancelled as the second of three frames is about to be prepared
    CancelToken cancel;
    int reports = 0;
    const JobControl job{[&](long, long, const std::string& what) {
                           if (what.find("preparing") == 0 && ++reports == 2) cancel.cancel();
                         },
                         &cancel};
    EXPECT_THROW(t.train(truth({0, 1, 3}), classes(), forest(), 4, false, 10000, job, messages), CancelledError);
    EXPECT_EQ(t.frameOrder(), std::vector<int>{0});
  }
  {  // cancelled while the forest grows
    CancelToken cancel;
    const JobControl job{[&](long, long, const std::string& what) {
                           if (what == "growing") cancel.cancel();
                         },
                         &cancel};
    EXPECT_THROW(t.train(truth({0, 1, 3}), classes(), forest(), 4, false, 10000, job, messages), CancelledError);
    EXPECT_EQ(t.frameOrder(), (std::vector<int>{0, 1, 3}));
  }
  const LiveTraining after = train(t, {0, 1, 3});
  EXPECT_EQ(after.preparedFrames, 0);
  EXPECT_EQ(bytesOf(*after.model), expected);
}

TEST_F(LiveTrainerTest, ServesOnlyItsRecordingRigSpecAndPreprocessing) {
  LiveTrainer t(folder(), spec(), preprocess::PreprocessSettings{});
  const Rig rig = io::RecordingReader(folder()).rig();
  EXPECT_TRUE(t.serves(folder(), rig, spec(), preprocess::PreprocessSettings{}));
  EXPECT_FALSE(t.serves(folder() + "-other", rig, spec(), preprocess::PreprocessSettings{}));
  features::FeatureSpec other = spec();
  other.poolSize = 301;
  EXPECT_FALSE(t.serves(folder(), rig, other, preprocess::PreprocessSettings{}));
  preprocess::PreprocessSettings pre;
  pre.minAmplitude = 700;
  EXPECT_FALSE(t.serves(folder(), rig, spec(), pre));
  Rig moved = rig;
  moved.tofDepthCorrection = {0.01};
  EXPECT_TRUE(t.serves(folder(), moved, spec(), preprocess::PreprocessSettings{}));  // nothing read yet: any rig
  train(t, {0});
  EXPECT_TRUE(t.serves(folder(), rig, spec(), preprocess::PreprocessSettings{}));
  EXPECT_FALSE(t.serves(folder(), moved, spec(), preprocess::PreprocessSettings{}));  // its frames were prepared with `rig`
}

TEST_F(LiveTrainerTest, TheRecordingIsOpenedOnceAcrossRetrainings) {
  int opened = 0;
  LiveTrainer t(folder(), spec(), preprocess::PreprocessSettings{}, [&opened](const std::string& f) {
    ++opened;
    return std::make_unique<io::RecordingReader>(f);
  });
  EXPECT_EQ(opened, 0);  // made on the GUI thread: reads nothing
  train(t, {0, 1});
  train(t, {0, 1, 3}, 2);  // a new frame, another shown frame (prepared for the prediction only)
  train(t, {0, 1, 3}, 4, true, 1500);
  EXPECT_EQ(opened, 1);
}

TEST_F(LiveTrainerTest, ARigReplacedSinceNeedsANewTrainerWhichPreparesWithIt) {
  // A copy of the recording whose calibration is replaced, as the workbench's Use for Project does.
  const std::string copy = dir_->str("recalibrated");
  std::filesystem::copy(folder(), copy, std::filesystem::copy_options::recursive);
  int opened = 0;
  const LiveTrainer::ReaderFactory counting = [&opened](const std::string& f) {
    ++opened;
    return std::make_unique<io::RecordingReader>(f);
  };
  LiveTrainer before(copy, spec(), preprocess::PreprocessSettings{}, counting);
  const LiveTraining old = before.train(truth({0, 1}), classes(), forest(), 4, false, 10000);
  const Rig rig = io::RecordingReader(copy).rig();
  const Intrinsics& k = rig.tof.intrinsics();
  Rig recalibrated = rig;
  recalibrated.tof = CameraModel(rig.tof.name(), rig.tof.width(), rig.tof.height(), {k.fx * 1.25, k.fy * 1.25, k.cx, k.cy},
                                 rig.tof.distortion());
  io::applyRigToRecording(recalibrated, copy);

  const io::RecordingReader shown(copy);  // the recording as the caller shows it now
  ASSERT_TRUE(shown.rig() != rig);
  EXPECT_FALSE(before.serves(copy, shown.rig(), spec(), preprocess::PreprocessSettings{}));
  LiveTrainer after(copy, spec(), preprocess::PreprocessSettings{}, counting);
  const LiveTraining rebuilt = after.train(truth({0, 1}), classes(), forest(), 4, false, 10000);
  EXPECT_EQ(opened, 2);
  EXPECT_EQ(rebuilt.preparedFrames, 2);
  EXPECT_TRUE(after.serves(copy, shown.rig(), spec(), preprocess::PreprocessSettings{}));
  // The model tofcli trains on the recalibrated recording, not the one of the old rig.
  const features::LabelledFrames data = features::prepareLabelled(copy, {0, 1}, spec(), preprocess::PreprocessSettings{});
  const std::string cli = bytesOf(trainPixelModel(data.features, data.labels, data.classes, spec(), preprocess::PreprocessSettings{}, forest()));
  EXPECT_EQ(bytesOf(*rebuilt.model), cli);
  EXPECT_NE(bytesOf(*old.model), cli);
}

}  // namespace
}  // namespace tof::forest
