#pragma once
// Painting and training controls: the classes, the tool (brush, eraser, surface fill) and its
// size, how labels and predictions are overlaid, the forest's settings, Train and Live.
#include <QRect>
#include <QWidget>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "core/features/feature_spec.h"
#include "core/forest/forest.h"
#include "core/forest/label_next.h"
#include "core/labels/class_table.h"

class QButtonGroup;
class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QPlainTextEdit;
class QPushButton;
class QSlider;
class QSpinBox;

namespace tof::widgets {

enum class LabelTool { Brush, Eraser, Fill, Polygon };

class LabelPanel : public QWidget {
  Q_OBJECT

 public:
  explicit LabelPanel(QWidget* parent = nullptr);

  void setClasses(const labels::ClassTable& classes);
  /// The class painted, 0 if none is chosen.
  std::uint16_t currentClass() const;
  /// Classes whose labels and predicted pixels the overlay leaves out (unticked in the list).
  const std::set<std::uint16_t>& hiddenClasses() const { return hidden_; }
  void setClassVisible(std::uint16_t id, bool visible);
  /// Chooses the class at list row `row` (keys 1..9).
  void chooseClassRow(int row);
  LabelTool tool() const;
  /// The brush size in its unit (pixels, or centimetres on the surface); [ and ] step it.
  int brushRadius() const;
  void setBrushRadius(int r);
  /// The brush radius in metres when it is measured on the surface, 0 when in pixels.
  double brushRadiusMetres() const;
  double fillToleranceM() const;
  double labelOpacity() const;  ///< 0..1
  /// A class's share of the label opacity (0..1, 1 unless the user lowered it).
  double classOpacity(std::uint16_t id) const;
  /// Chooses the class and sets its share (as the "Chosen class" slider does).
  void setClassOpacity(std::uint16_t id, double opacity);
  bool showPrediction() const;
  bool liveTraining() const;
  features::FeatureSpec featureSpec() const;
  /// Overrides the large-frame geometry (FeatureSpec::largeFrames) in featureSpec(), the panel's
  /// "Large frames" choice included, e.g. for benchmarks; std::nullopt: the panel's choice.
  void setLargeFrames(std::optional<features::LargeFrameGeometry> lf) { largeFrames_ = lf; }
  forest::ForestSettings forestSettings() const;
  /// Puts `features` and `forest` into the forest's controls (a sweep point's "Train With This
  /// Setting"): the preset whose groups and radii they are, or, for radii no preset has, an entry
  /// "from <origin>" that trains exactly `features`. The large-frame choice stays the user's.
  void setTrainingSettings(const features::FeatureSpec& features, const forest::ForestSettings& forest, const QString& origin);
  /// `offerProject`: painting waits for a project; show the button that makes one around the
  /// recording shown (createProjectRequested()). `classesEditable`: the class list and its buttons
  /// stay usable while painting is off (a project without recordings yet).
  void setEnabledForPainting(bool on, const QString& why, bool offerProject = false, bool classesEditable = false);
  void setStatus(const QString& text);
  void setTraining(bool running);
  bool isTraining() const { return training_; }
  /// What a running training is doing now ("Preparing the features of frame 3 (1 of 2)...").
  void setTrainingStep(const QString& what);
  /// A pixel brush sized for a ToF grid of this size (about 1/70 of its shorter side), unless the
  /// user has chosen a size or centimetres already.
  void suggestBrushFor(int width, int height);
  /// The models trained so far, newest last; choosing one asks for it to be restored.
  void setHistory(const QStringList& entries, int current);
  /// "Label next": frames ranked by the forest's uncertainty, most uncertain first, out of
  /// `framesInRecording`; an empty list with a note while nothing is ranked.
  void setLabelNext(const std::vector<forest::FrameUncertainty>& ranked, int framesInRecording, const QString& note = {});
  QListWidget* labelNextList() const { return labelNext_; }
  /// The posterior under the cursor as bars (empty clears them).
  void setHoverPosterior(const std::vector<float>& probabilities, const std::vector<labels::ClassInfo>& classes);
  class PosteriorBars* posteriorBars() const { return posteriorBars_; }
  /// "Explain the pixel under the cursor" is ticked: the decision path is wanted.
  bool explainPixel() const;
  /// The forest's path at the pixel under the cursor, one block per tree (empty clears it).
  void setDecisionPath(const QString& text);
  QPlainTextEdit* decisionPathView() const { return decisionPath_; }

 Q_SIGNALS:
  void toolChanged();
  void displayChanged();
  void trainRequested();
  void liveToggled(bool on);
  /// Class edits asked for through the buttons next to the list (names and colours chosen in
  /// dialogs); the window carries them out, as undoable edits.
  void addClassRequested(const QString& name);
  void renameClassRequested(std::uint16_t id, const QString& name);
  void recolourClassRequested(std::uint16_t id, const QColor& colour);
  /// `into` 0 deletes the class (its pixels become unlabelled).
  void mergeClassRequested(std::uint16_t from, std::uint16_t into);
  /// Move the class to list position `index` (keys 1-9 follow the order; ids and labels stay).
  void moveClassRequested(std::uint16_t id, int index);
  void historyChosen(int index);
  void createProjectRequested();
  /// A "label next" entry was activated: go to the frame, whose most uncertain block is `region`.
  void labelNextChosen(int frame, const QRect& region);
  /// "Explain the pixel under the cursor" was ticked or unticked.
  void explainToggled(bool on);

 private:
  std::optional<features::LargeFrameGeometry> largeFrames_;
  std::optional<features::FeatureSpec> customSpec_;  // the "from <origin>" preset entry's spec
  QPushButton* createProject_ = nullptr;
  QWidget* classButtons_ = nullptr;
  bool training_ = false;
  bool brushChosen_ = false;  // the user set the brush size: suggestBrushFor() leaves it
  QListWidget* classes_ = nullptr;
  labels::ClassTable table_;
  std::set<std::uint16_t> hidden_;
  QButtonGroup* tools_ = nullptr;
  QSpinBox* brush_ = nullptr;
  QComboBox* brushUnit_ = nullptr;
  QDoubleSpinBox* tolerance_ = nullptr;
  QSlider* opacity_ = nullptr;
  QSlider* classOpacity_ = nullptr;
  std::map<std::uint16_t, double> classOpacityById_;
  QCheckBox* prediction_ = nullptr;
  QComboBox* preset_ = nullptr;
  QComboBox* thresholdSearch_ = nullptr;
  QComboBox* largeFrameChoice_ = nullptr;  ///< fast (the default large-frame geometry) or exact
  QSpinBox* bins_ = nullptr;
  QSpinBox *trees_ = nullptr, *depth_ = nullptr, *candidates_ = nullptr, *thresholds_ = nullptr, *pool_ = nullptr,
           *subsampling_ = nullptr, *minLeaf_ = nullptr;
  QDoubleSpinBox* fraction_ = nullptr;
  QPushButton* train_ = nullptr;
  QCheckBox* live_ = nullptr;
  QLabel* status_ = nullptr;
  int statusWidth_ = 0, statusHeight_ = 0;  // the status keeps its tallest height at one width
  void showStatus(const QString& text);
  QComboBox* history_ = nullptr;
  QLabel* labelNextNote_ = nullptr;
  class PosteriorBars* posteriorBars_ = nullptr;
  QCheckBox* explain_ = nullptr;
  QPlainTextEdit* decisionPath_ = nullptr;
  QListWidget* labelNext_ = nullptr;
  QLabel* disabledWhy_ = nullptr;
};

}  // namespace tof::widgets
