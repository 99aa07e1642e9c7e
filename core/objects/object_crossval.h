#pragma once
// k-fold cross-validation of the object classifiers over descriptor sets x classifiers
// (issue 20, item 5; the third seed's Table 2). Folds are by group: by object instance (views of
// one object never sit on both sides), for data with one instance per class by view, or for
// views taken from a video (UW RGB-D Scenes) by frame range: contiguous blocks of frames, so
// near-identical neighbouring frames do not sit on both sides.
#include <cstdint>
#include <string>
#include <vector>

#include "core/objects/object_classifier.h"

namespace tof::objects {

enum class FoldGrouping { Instance, View, FrameRange };
std::string foldGroupingName(FoldGrouping g);            ///< "instance", "view", "frame-range"
FoldGrouping parseFoldGrouping(const std::string& s);     ///< InvalidArgumentError naming the choices

struct FoldPlan {
  std::vector<int> foldOf;  ///< per database entry, 0..folds-1
  int folds = 0;            ///< the folds made (fewer than asked: one per group)
  int groups = 0;
  bool leaveOneGroupOut = false;
  std::string note;         ///< e.g. "4 instances < 10 folds: leave-one-instance-out"
};

/// Groups (instance or view) are shuffled with `seed`, stably ordered by class, and dealt to the
/// folds in turn, so each fold draws on every class and no group is split. Fewer groups than
/// `folds`: one fold per group (leave-one-group-out), and the note says so. InvalidArgumentError
/// for folds < 2 or fewer than two groups.
/// FrameRange: each sequence's distinct frames, in order, cut into `folds` contiguous blocks of
/// (nearly) equal frame counts, block b in fold b (not shuffled; groups = blocks). Every entry needs
/// a frame index (InvalidArgumentError naming the first view without one).
FoldPlan assignFolds(const ObjectDatabase& database, int folds, FoldGrouping grouping, std::uint64_t seed);

struct DescriptorSet {
  std::string name;
  std::vector<DescriptorKind> kinds;
};
/// "SH=hu,shape;SCD=scd" -> two sets (a bare "hod,sd" is one set named "hod+sd").
std::vector<DescriptorSet> parseDescriptorSets(const std::string& text);
/// Seed 001's (HOD, SD, 3D = HOD+SD, 2D = HS+DSIFT, ALL001) and seed 002's Table 2 rows
/// (SH, EHD, SCD, SESH, CLD58, SCESH).
std::vector<DescriptorSet> defaultDescriptorSets();

struct CrossvalSettings {
  int folds = 10;
  FoldGrouping grouping = FoldGrouping::Instance;
  /// FrameRange only: training leaves out the views of the test block's sequence within this
  /// many frames of the block (0: the frames next to the block train).
  int frameGap = 0;
  std::uint64_t seed = 1;
  std::vector<DescriptorSet> sets = defaultDescriptorSets();
  std::vector<ObjectClassifierKind> classifiers = {ObjectClassifierKind::Knn, ObjectClassifierKind::Forest};
  KnnSettings knn;
  forest::ForestSettings forest = defaultObjectForestSettings();
};

struct CrossvalCell {
  std::string set;
  ObjectClassifierKind classifier = ObjectClassifierKind::Knn;
  int correct = 0, total = 0;
  double accuracy = 0;       ///< correct / total
  double classAverage = 0;   ///< mean over classes of per-class recall
  std::vector<int> droppedPerKind;  ///< k-NN: queries that dropped each kind of the set
  double seconds = 0;

  std::vector<int> perClassCorrect, perClassTotal;  ///< test views per class index

  /// One test view of class `classIndex`, right or not, and the kinds the k-NN dropped for it
  /// (counted in droppedPerKind by their place in `setKinds`).
  void add(int classIndex, bool ok, const std::vector<DescriptorKind>& dropped, const std::vector<DescriptorKind>& setKinds);
  /// accuracy and classAverage from the views added (classes without test views left out of the
  /// average).
  void score();

  /// Confusion of the test views: classes x classes, row-major, row = true class, column =
  /// predicted class (CrossvalResult::classes' order). A view the classifier could not decide
  /// (classIndex -1) is counted in `undecided` only, so each row sums to perClassTotal less the
  /// row's undecided views.
  std::vector<int> confusion;
  int undecided = 0;
  /// k-NN: per kind of the set, the mean reliability R_f (ObjectPrediction::reliability) over the
  /// test views; empty for the forest.
  std::vector<double> meanReliability;
  int confusionAt(size_t truth, size_t predicted, size_t classes) const {
    return confusion.empty() ? 0 : confusion[truth * classes + predicted];
  }
  /// add() of a test view of class `truth` predicted as `p`, with its confusion and reliability
  /// (what the cross-validation calls for every test view).
  void addPrediction(int truth, const ObjectPrediction& p, const std::vector<DescriptorKind>& setKinds, size_t classes);
  /// Views the k-NN kept kind k of the set for: total - droppedPerKind[k].
  int keptOfKind(size_t k) const { return total - (k < droppedPerKind.size() ? droppedPerKind[k] : 0); }

 private:
  std::vector<double> reliabilitySum_;
};

struct CrossvalResult {
  FoldPlan plan;
  std::vector<std::string> notes;  ///< e.g. how the dense SIFT codebook was trained
  std::vector<std::string> classes;
  int objects = 0, instances = 0;
  std::vector<DescriptorSet> sets;
  std::vector<ObjectClassifierKind> classifiers;
  std::vector<CrossvalCell> cells;  ///< set-major: cells[s * classifiers + c]
  const CrossvalCell& cell(size_t set, size_t classifier) const { return cells[set * classifiers.size() + classifier]; }
};

/// Every set x classifier over the same folds. `database` must hold every kind of every set
/// (InvalidArgumentError naming what is missing). Each fold trains on the other folds; a
/// training side with one class is an InvalidArgumentError naming the fold. Deterministic for a
/// seed. Progress per (set, classifier, fold); cancellable between folds.
/// Dense SIFT parts are used as the database holds them (one codebook for every fold).
CrossvalResult crossValidate(const ObjectDatabase& database, const CrossvalSettings& settings, const JobControl& job = {});

/// The same from the labelled views themselves, with no codebook leakage: every kind of the sets
/// but dense SIFT is described once; when a set holds dense SIFT, each fold trains its own codebook
/// (descriptorSettings.codebookWords words, fewer when the training side has fewer descriptors;
/// seed settings.seed) on the dense SIFT descriptors of that fold's training views only and
/// quantises every view with it, as a model trained on those views would. `note` gets what
/// describeObjects says. Progress per view, then per fold's codebook, then per (set, classifier, fold).
CrossvalResult crossValidateViews(const std::vector<LabelledObject>& views, const DescriptorSettings& descriptorSettings,
                                  const CrossvalSettings& settings, const JobControl& job = {}, std::string* note = nullptr);

/// What crossValidateViews() trains on: for each fold of `plan`, `base` (the views described
/// without dense SIFT, in the views' order) with a dense SIFT part added, quantised on a codebook
/// trained on the dense SIFT descriptors of trainingRows(base, plan, fold, settings) only.
std::vector<ObjectDatabase> denseSiftFoldDatabases(const std::vector<LabelledObject>& views, const ObjectDatabase& base, const FoldPlan& plan,
                                                   const DescriptorSettings& descriptorSettings, const CrossvalSettings& settings,
                                                   const JobControl& job = {});

/// The kinds the sets use, each once, in allDescriptorKinds() order.
std::vector<DescriptorKind> kindsOfSets(const std::vector<DescriptorSet>& sets);

/// Rows of `database` that train fold `fold` of `plan`: the other folds' rows, less (for frame
/// ranges with settings.frameGap > 0) those within frameGap frames of the fold's block.
std::vector<int> trainingRows(const ObjectDatabase& database, const FoldPlan& plan, int fold, const CrossvalSettings& settings);

/// The result as the third seed's Table 2: rows the descriptor sets, columns the classifiers,
/// accuracy in percent; then the fold plan and notes.
std::string formatCrossvalTable(const CrossvalResult& result);
/// The result as JSON text: the folds; per cell its counts, accuracies, the k-NN's drops and mean
/// reliability per kind, the per-class recall and the confusion matrix ("confusion": a row per
/// true class, a column per predicted class, in "classes" order; "undecided" views in no cell).
std::string crossvalToJson(const CrossvalResult& result);
/// One line per cell: set,kinds,classifier,correct,total,accuracy,class_average.
std::string crossvalToCsv(const CrossvalResult& result);

}  // namespace tof::objects
