#pragma once
// Training and using forests in the workbench: Train and Live mode (retraining after each edit,
// keeping the features of the frames labelled so far), the prediction of the frame shown, the
// project's model history (restore any model kept in models/), ranking the recording's frames
// for "Label next", and evaluating two models of the history on unpainted ground-truth frames.
#include <QObject>
#include <QPoint>
#include <QString>
#include <QStringList>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/forest/model_history.h"

class QTimer;

namespace tof::forest {
class LiveTrainer;
}  // namespace tof::forest

namespace tof::features {
struct FrameFeatures;
}  // namespace tof::features

namespace tof::widgets {
class EvaluationPanel;
class LabelPanel;
class PreprocessPanel;
class TaskScheduler;
}  // namespace tof::widgets

namespace tof::workbench {

struct WorkbenchState;
class FrameDisplay;
class LabellingController;

class TrainingController : public QObject {
  Q_OBJECT

 public:
  struct Parts {
    FrameDisplay* display;
    LabellingController* labelling;
    widgets::LabelPanel* labelPanel;
    widgets::PreprocessPanel* preprocess;
    widgets::TaskScheduler* tasks;  ///< training and prediction in its foreground lane, ranking in its own; models kept by its writing lane
  };
  TrainingController(WorkbenchState& state, Parts parts, std::function<bool()> labellingOpen, QObject* parent);
  ~TrainingController() override;

  /// Trains a forest on every labelled pixel of the recording shown, in the background.
  void train();
  /// A training is running, queued, or about to start (Live mode's debounce).
  bool isTraining() const;
  /// Painted labels changed: Live mode retrains after a moment.
  void labelsEdited();
  /// The Labels panel's Live toggle.
  void liveToggled(bool on);
  /// The frame shown has no prediction of the current model: make one (Labels panel open).
  void frameShown(int index);
  /// Before another recording is shown, or the one shown again with another calibration: ranking
  /// stops, the prediction and the trainer (its reader, frames and feature cache) go.
  void releaseRecording();
  /// The class table changed: a model that knows a class no longer there is dropped.
  void classesChanged();

  /// The open project's models (its session's history, core/session/project_session.h) are the
  /// ones listed (a project was opened); `clearHistory` for a bare recording, which keeps none.
  void loadHistory();
  void clearHistory();
  int historySize() const { return history().size(); }
  QStringList historyLabels() const;
  bool restoreModel(int index);
  /// Models a sweep wrote into the project's models/ folder join the history (with their
  /// training times), after the models listed so far where their names sort; the model shown
  /// stays. Returns how many joined.
  int adoptModels(const std::vector<std::pair<std::string, std::shared_ptr<const forest::PixelModel>>>& models,
                  const std::vector<double>& trainMs);
  /// The history entry of the model file `file`, or -1.
  int historyIndexOf(const std::string& file) const { return history().indexOf(file); }
  /// The history entry of the model shown (trained, restored), or -1.
  int shownHistoryIndex() const { return historyIndex_; }
  /// How long the newest training of this session took (ms), NaN before one.
  double lastTrainingMs() const;
  /// Evaluates history entries `a` and `b` (b < 0: only a) in the background into `panel`.
  void evaluateModels(widgets::EvaluationPanel* panel, int a, int b);
  /// The cursor is over ToF pixel `tofPixel` ((-1, -1): none): the Labels panel shows the path the
  /// pixel takes through each tree of the model shown (forest::decisionPath). The frame shown is
  /// prepared for the model once, in the background (the Explain lane), and kept until the frame,
  /// recording or model changes; the path itself takes microseconds.
  void explainPixel(QPoint tofPixel);

 Q_SIGNALS:
  void trainingFinished(bool ok);
  /// The model shown (WorkbenchState::forest.model) is another one, or none.
  void modelChanged();
  void framesRanked();
  void evaluated(bool ok);
  void message(const QString& text, int timeoutMs);
  void failed(const QString& title, const QString& message);

 private:
  void predictShownFrame();
  /// Keeps the forest's prediction of frame `frame` of recording `recording` and draws it.
  void showPrediction(const forest::PixelPrediction& p, int recording, int frame);
  void rankFramesForLabelling();
  void clearPrediction();
  bool modelFitsClasses(const forest::PixelModel& m, QString* why) const;
  void addToHistory(std::shared_ptr<const forest::PixelModel> model, double ms, bool live);
  void showHistory();
  /// How an entry is listed: time, pixels, classes, training time for models of this session;
  /// the file's name for those found on disk.
  QString labelOf(const forest::ModelHistory::Entry& e) const;

  WorkbenchState& s_;
  FrameDisplay* display_;
  LabellingController* labelling_;
  widgets::LabelPanel* labelPanel_;
  widgets::PreprocessPanel* preprocess_;
  widgets::TaskScheduler* tasks_;
  std::function<bool()> labellingOpen_;
  QTimer* liveTimer_ = nullptr;
  QTimer* rankTimer_ = nullptr;               // "label next" ranks after training has been quiet a moment
  bool pendingTrain_ = false;
  bool liveRun_ = false;  // the training about to start was asked for by Live mode
  std::shared_ptr<forest::LiveTrainer> trainer_;  // frames' features and the feature cache, kept across retrainings
  /// The session's model history (the project's models/ folder); without a project, an empty one.
  forest::ModelHistory& history();
  const forest::ModelHistory& history() const;
  forest::ModelHistory noProject_;  // a bare recording's: empty, never added to
  int historyIndex_ = -1;
  /// The decision path's frame: the frame shown prepared for `explainModel_`.
  void showDecisionPath(QPoint tofPixel);
  std::shared_ptr<const features::FrameFeatures> explainFeatures_;
  std::shared_ptr<const forest::PixelModel> explainModel_;
  int explainRecording_ = -1, explainFrame_ = -1;
  QPoint explainPending_{-1, -1};  // the pixel to explain once the frame is prepared
};

}  // namespace tof::workbench
