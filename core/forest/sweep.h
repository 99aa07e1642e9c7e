#pragma once
// Parameter sweeps (issue 26 item 1): one forest trained per setting of one or two parameters,
// each evaluated on frames it was not trained on, with its training and prediction time.
//
// Training data is built the one way `tofcli train` and the workbench build it
// (features::prepareLabelled: a recording's ground truth, a project's painted labels; then
// forest::trainPixelModel), so a sweep point's model is bit for bit the model `tofcli train`
// makes with the same settings and seed. Held out: a project's ground-truth frames that nobody
// painted (features::unpaintedGroundTruthFrames, as Tools > Evaluate Models chooses them), or with
// holdOutEvery n every n-th labelled frame (features::holdOutEveryNth, as `tofcli train
// --holdout-every`). Frames are prepared once per distinct preparation (a sweep of forest settings,
// pool size or selection radius prepares them once; preset, subsampling, surface radius or
// neighbourhood once per value), and points needing the same preparation run one after another.
//
// For a background job (the workbench's Foreground lane): runSweep takes a JobControl (progress
// over the whole sweep, cancellation checked inside each training) and calls `onPoint` on the
// worker thread as each point finishes. A cancel returns the points finished so far (result
// `cancelled`); a model is written to the project's history only after its training finished,
// atomically. planSweep checks the spec and counts the frames without reading any, so a caller
// can say "no held-out frames" and offer holdOutEvery before starting.
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/evaluation/metrics.h"
#include "core/forest/model_file.h"
#include "core/forest/pixel_forest.h"
#include "core/task/progress.h"

namespace tof::forest {

/// A parameter a sweep can vary: its name (as `tofcli sweep --param NAME=...` writes it), what it
/// sets, its range in words, whether its values are numbers (else names: a preset, a
/// neighbourhood) and whether it changes how frames are prepared (then they are prepared again).
struct SweepParameterInfo {
  std::string name;         ///< "trees"
  std::string description;  ///< "trees of the forest"
  std::string range;        ///< "1..1000"
  bool numeric = true;
  bool preparesFrames = false;
};
/// Every parameter: trees, max-depth, fraction, candidates, thresholds, bins, min-leaf, pool,
/// subsampling, features (a preset), radius (surface), fpfh-radius, texture-radius, neighbourhood.
const std::vector<SweepParameterInfo>& sweepParameters();
/// The parameter named `name` (aliases: "depth" for max-depth, "preset" for features, "pixels-per-tree"
/// for fraction); InvalidArgumentError listing the names otherwise.
const SweepParameterInfo& sweepParameter(const std::string& name);

/// One swept parameter and its values, in the order given.
struct SweepAxis {
  std::string parameter;            ///< canonical name (sweepParameters())
  std::vector<std::string> values;  ///< as written: "5", "0.25", "texture-0.1", "integral-image"
  /// "trees=5,10,20" (also ranges of integers: "trees=1-20" or "trees=1-20:5", step 5). Throws
  /// InvalidArgumentError naming the parameter for an unknown name, no value, a value given twice,
  /// or a value that is not of the parameter's kind or outside its range.
  static SweepAxis parse(const std::string& text);
  /// The values as numbers (NaN for names).
  std::vector<double> numbers() const;
  bool numeric() const;
};

struct SweepSpec {
  std::vector<SweepAxis> axes;  ///< one or two

  /// From "NAME=V1,V2,..." texts, one per axis (one or two). Throws InvalidArgumentError naming
  /// the parameter (SweepAxis::parse), for the same parameter twice, or for 0 or more than 2 axes.
  static SweepSpec parse(const std::vector<std::string>& axes);
  /// Every value applied to `base` is valid (features, preprocessing and forest validate()):
  /// InvalidArgumentError "sweep parameter NAME: value 'V' ..." naming the parameter otherwise.
  void validate(const TrainingSettings& base) const;
  int pointCount() const;
  /// Value indices of point `index` (row-major: the first axis outer).
  std::vector<int> valueIndices(int index) const;
  /// `base` with point `index`'s values applied (not validated; validate() checks every point).
  TrainingSettings settingsAt(const TrainingSettings& base, int index) const;
  /// "trees=10, max-depth=8" for point `index`.
  std::string describe(int index) const;
};

/// Applies one value of a parameter to settings (InvalidArgumentError naming the parameter for a
/// value that is not of its kind, e.g. "ten" for trees); range checks are validate()'s.
void applySweepValue(TrainingSettings& settings, const std::string& parameter, const std::string& value);

struct SweepOptions {
  TrainingSettings base;        ///< every point starts from these (e.g. the panel's settings)
  std::vector<int> frames;      ///< frames of each recording to use (empty: all)
  /// > 0: every n-th labelled frame is held out (and not trained on); 0: a project's unpainted
  /// ground-truth frames (a recording has none: runSweep refuses, saying to hold out every n-th).
  int holdOutEvery = 0;
  /// A project folder: each model is added to its models/ history (forest::ModelHistory, written
  /// atomically after its training). Empty: models are only returned.
  std::string keepModelsIn;
  std::string software;         ///< provenance.software of the models ("tofcli sweep 1.2")
};

/// What a sweep will train and evaluate on, found without reading a frame.
struct SweepPlan {
  int points = 0;
  int trainingFrames = 0;    ///< labelled frames (before holding out)
  int heldOutFrames = 0;     ///< 0: nothing to evaluate on (say so; offer holdOutEvery)
  std::string heldOutRule;   ///< "every 3rd labelled frame", "ground-truth frames without painted labels"
  int preparations = 0;      ///< distinct frame preparations the points need
};
/// Validates the spec against options.base (InvalidArgumentError naming the parameter) and counts
/// the frames. Throws what reading the input's manifests throws.
SweepPlan planSweep(const std::string& input, const SweepSpec& spec, const SweepOptions& options);

/// One finished setting.
struct SweepPoint {
  int index = 0;                   ///< in spec order (SweepSpec::valueIndices)
  std::vector<std::string> values; ///< per axis
  TrainingSettings settings;
  evaluation::Metrics metrics;     ///< on the held-out frames (global, class average, with and without background, IoU)
  std::shared_ptr<const evaluation::ConfusionMatrix> confusion;
  double trainSeconds = 0;         ///< trainPixelModel: node functions at the training pixels and the forest
  double predictMsPerFrame = 0;    ///< the forest on a prepared held-out frame (no preparation)
  double prepareMsPerFrame = 0;    ///< preparing one frame for these settings (measured once per preparation)
  long trainingPixels = 0;
  int nodeFunctions = 0;           ///< used by the trees
  std::shared_ptr<const PixelModel> model;
  std::string modelFile;           ///< in the project's models/ when kept
};

struct SweepProgress {
  int done = 0, total = 0;         ///< points
  double elapsedSeconds = 0;
  /// From the first point's time: the whole sweep's (NaN before the first point has finished).
  double estimatedTotalSeconds = NAN;
  double estimatedRemainingSeconds = NAN;
};

/// Called on the sweep's thread as each point finishes (not at all for a point cut by a cancel).
using SweepCallback = std::function<void(const SweepPoint& point, const SweepProgress& progress)>;

struct SweepResult {
  SweepSpec spec;
  std::vector<SweepPoint> points;  ///< finished, in the order they finished
  bool cancelled = false;          ///< cancelled through the JobControl: `points` are those finished before
  int trainingFrames = 0, heldOutFrames = 0;
  std::string heldOutRule;
  std::vector<std::string> trainingSources, heldOutSources;
  double seconds = 0;
  /// The points in spec order (index), for tables.
  std::vector<const SweepPoint*> inSpecOrder() const;
};

/// Trains and evaluates every point of `spec` on `input` (a recording: its ground truth; a
/// project: its painted labels). Throws before training anything: InvalidArgumentError naming the
/// parameter for a bad value, for no labelled frames, for no held-out frames ("hold out every n-th
/// frame"), for keepModelsIn that is not a project; then what preparation and training throw. A
/// cancel (CancelledError from the JobControl) ends the sweep with `cancelled` and the finished
/// points; no model of an unfinished point is written.
SweepResult runSweep(const std::string& input, const SweepSpec& spec, const SweepOptions& options, const JobControl& job = {},
                     const SweepCallback& onPoint = {});

/// The estimate runSweep reports: after `first` (a finished point that took `firstSeconds` in all,
/// of which `firstPrepareSeconds` preparing frames), `points` points needing `preparations`
/// preparations take about this long.
double estimateSweepSeconds(double firstSeconds, double firstPrepareSeconds, int points, int preparations);

/// The table: one row per point in spec order; columns: the parameters, global, class-average,
/// global and class-average without background, mean IoU, training s, prediction and preparation
/// ms per frame, training pixels, node functions, model file.
std::string sweepCsv(const SweepResult& result);
/// The same as JSON (format "tofworkbench.sweep", version 1), with the frames and rule.
std::string sweepJson(const SweepResult& result);

}  // namespace tof::forest
