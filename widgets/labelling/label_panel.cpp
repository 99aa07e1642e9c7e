#include "widgets/labelling/label_panel.h"

#include "widgets/labelling/posterior_bars.h"

#include <QButtonGroup>
#include <QCheckBox>
#include <QColorDialog>
#include <QComboBox>
#include <QInputDialog>
#include <QLineEdit>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QSignalBlocker>
#include <QPixmap>
#include <QPlainTextEdit>
#include <QScrollBar>
#include <QFontDatabase>
#include <QPushButton>
#include <QRadioButton>
#include <QSlider>
#include <QSpinBox>
#include <algorithm>
#include <cmath>
#include <QVBoxLayout>

namespace tof::widgets {

LabelPanel::LabelPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  disabledWhy_ = new QLabel(this);
  disabledWhy_->setWordWrap(true);
  disabledWhy_->hide();
  layout->addWidget(disabledWhy_);
  createProject_ = new QPushButton(tr("Create a Project for This Recording"), this);
  createProject_->setObjectName("createProjectForRecording");
  createProject_->setToolTip(tr("Makes a project beside the recording, adds the recording to it and opens it, ready to paint"));
  createProject_->hide();
  layout->addWidget(createProject_);
  connect(createProject_, &QPushButton::clicked, this, &LabelPanel::createProjectRequested);

  classes_ = new QListWidget(this);
  classes_->setObjectName("classList");
  classes_->setToolTip(tr("The class painted (keys 1-9)"));
  classes_->setMaximumHeight(150);
  layout->addWidget(classes_);
  classButtons_ = new QWidget(this);
  auto* classButtons = classButtons_;
  auto* classRow = new QHBoxLayout(classButtons);
  classRow->setContentsMargins(0, 0, 0, 0);
  auto button = [&](const QString& text, const char* name, const QString& tip) {
    auto* b = new QPushButton(text, classButtons);
    b->setObjectName(name);
    b->setToolTip(tip);
    classRow->addWidget(b);
    return b;
  };
  QPushButton* add = button(tr("Add..."), "addClass", tr("A new class"));
  QPushButton* rename = button(tr("Rename..."), "renameClass", tr("Rename the chosen class"));
  QPushButton* colour = button(tr("Colour..."), "recolourClass", tr("Change the chosen class's colour"));
  QPushButton* merge = button(tr("Merge/Delete..."), "mergeClass",
                              tr("Relabel every pixel of the chosen class as another class, or as unlabelled (delete)"));
  QPushButton* up = button(QStringLiteral("\u25b2"), "classUp", tr("Move the chosen class up the list (its id and labels stay)"));
  QPushButton* down = button(QStringLiteral("\u25bc"), "classDown", tr("Move the chosen class down the list"));
  for (QPushButton* b : {up, down}) b->setMaximumWidth(32);
  layout->addWidget(classButtons);
  auto move = [this](int by) {
    const int row = classes_->currentRow(), to = row + by;
    if (row < 0 || to < 0 || to >= classes_->count()) return;
    Q_EMIT moveClassRequested(currentClass(), to);
  };
  connect(up, &QPushButton::clicked, this, [move] { move(-1); });
  connect(down, &QPushButton::clicked, this, [move] { move(1); });
  connect(add, &QPushButton::clicked, this, [this] {
    bool ok = false;
    const QString name = QInputDialog::getText(this, tr("Add Class"), tr("Name:"), QLineEdit::Normal, QString(), &ok).trimmed();
    if (ok && !name.isEmpty()) Q_EMIT addClassRequested(name);
  });
  connect(rename, &QPushButton::clicked, this, [this] {
    const labels::ClassInfo* c = table_.find(currentClass());
    if (!c) return;
    bool ok = false;
    const QString name = QInputDialog::getText(this, tr("Rename Class"), tr("Name:"), QLineEdit::Normal,
                                               QString::fromStdString(c->name), &ok).trimmed();
    if (ok && !name.isEmpty()) Q_EMIT renameClassRequested(c->id, name);
  });
  connect(colour, &QPushButton::clicked, this, [this] {
    const labels::ClassInfo* c = table_.find(currentClass());
    if (!c) return;
    const QColor chosen = QColorDialog::getColor(QColor(c->colour.r, c->colour.g, c->colour.b), this, tr("Class Colour"));
    if (chosen.isValid()) Q_EMIT recolourClassRequested(c->id, chosen);
  });
  connect(merge, &QPushButton::clicked, this, [this] {
    const labels::ClassInfo* c = table_.find(currentClass());
    if (!c) return;
    QStringList targets{tr("(none: delete the class, its pixels become unlabelled)")};
    std::vector<std::uint16_t> ids{0};
    for (const labels::ClassInfo& o : table_.classes())
      if (o.id != c->id) targets << QString::fromStdString(o.name), ids.push_back(o.id);
    bool ok = false;
    const QString into = QInputDialog::getItem(this, tr("Merge or Delete Class"),
                                               tr("Relabel every pixel of '%1' as:").arg(QString::fromStdString(c->name)), targets, 0,
                                               false, &ok);
    if (ok) Q_EMIT mergeClassRequested(c->id, ids[static_cast<size_t>(targets.indexOf(into))]);
  });

  auto* toolBox = new QGroupBox(tr("Tool"), this);
  auto* toolForm = new QFormLayout(toolBox);
  auto* toolRow = new QWidget(toolBox);
  auto* toolLayout = new QHBoxLayout(toolRow);
  toolLayout->setContentsMargins(0, 0, 0, 0);
  tools_ = new QButtonGroup(this);
  struct T {
    LabelTool tool;
    QString text, name, tip;
  };
  for (const T& t : {T{LabelTool::Brush, tr("Brush"), "brushTool", tr("Paint the chosen class (B)")},
                     T{LabelTool::Eraser, tr("Eraser"), "eraserTool", tr("Remove labels (E)")},
                     T{LabelTool::Fill, tr("Surface fill"), "fillTool",
                       tr("Fill the surface under the click with the class, up to depth discontinuities (G)")},
                     T{LabelTool::Polygon, tr("Polygon"), "polygonTool",
                       tr("Click the corners; click the first corner again or press Enter to fill, Esc to cancel (P)")}}) {
    auto* b = new QRadioButton(t.text, toolRow);
    b->setObjectName(t.name);
    b->setToolTip(t.tip);
    tools_->addButton(b, static_cast<int>(t.tool));
    toolLayout->addWidget(b);
  }
  tools_->button(0)->setChecked(true);
  toolForm->addRow(toolRow);
  brush_ = new QSpinBox(toolBox);
  brush_->setObjectName("brushRadius");
  brush_->setRange(0, 40);
  brush_->setValue(2);
  brush_->setSuffix(tr(" px"));
  brush_->setToolTip(tr("Brush radius in ToF pixels ([ and ] change it)"));
  brushUnit_ = new QComboBox(toolBox);
  brushUnit_->setObjectName("brushUnit");
  brushUnit_->addItem(tr("pixels"));
  brushUnit_->addItem(tr("cm on the surface"));
  brushUnit_->setToolTip(tr("Pixels: the same size in the image at any distance. Centimetres: a ball of that radius "
                            "around the point under the brush, the same size in the scene near or far, which "
                            "leaves what lies behind an object's edge alone"));
  connect(brushUnit_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int unit) {
    const QSignalBlocker block(brush_);
    brush_->setRange(unit ? 1 : 0, unit ? 50 : 40);
    brush_->setValue(unit ? 3 : 2);
    brush_->setSuffix(unit ? tr(" cm") : tr(" px"));
    brush_->setToolTip(unit ? tr("Brush radius in centimetres on the surface ([ and ] change it)")
                            : tr("Brush radius in ToF pixels ([ and ] change it)"));
    Q_EMIT toolChanged();
  });
  auto* brushRow = new QWidget(toolBox);
  auto* brushLayout = new QHBoxLayout(brushRow);
  brushLayout->setContentsMargins(0, 0, 0, 0);
  brushLayout->addWidget(brush_, 1);
  brushLayout->addWidget(brushUnit_);
  toolForm->addRow(tr("Brush radius"), brushRow);
  tolerance_ = new QDoubleSpinBox(toolBox);
  tolerance_->setObjectName("fillTolerance");
  tolerance_->setRange(1, 200);
  tolerance_->setValue(15);
  tolerance_->setSuffix(tr(" mm"));
  tolerance_->setToolTip(tr("The fill continues to a neighbour whose 3D point is closer than this"));
  toolForm->addRow(tr("Fill tolerance"), tolerance_);
  opacity_ = new QSlider(Qt::Horizontal, toolBox);
  opacity_->setObjectName("labelOpacity");
  opacity_->setRange(0, 100);
  opacity_->setValue(70);
  toolForm->addRow(tr("Label opacity"), opacity_);
  classOpacity_ = new QSlider(Qt::Horizontal, toolBox);
  classOpacity_->setObjectName("classOpacity");
  classOpacity_->setRange(0, 100);
  classOpacity_->setValue(100);
  classOpacity_->setToolTip(tr("How strongly the chosen class is drawn, as a share of the label opacity (a large "
                               "background class can be drawn faintly while small objects stand out)"));
  toolForm->addRow(tr("Chosen class"), classOpacity_);
  prediction_ = new QCheckBox(tr("Show the forest's prediction"), toolBox);
  prediction_->setObjectName("showPrediction");
  prediction_->setChecked(true);
  toolForm->addRow(prediction_);
  layout->addWidget(toolBox);

  auto* forestBox = new QGroupBox(tr("Forest"), this);
  auto* form = new QFormLayout(forestBox);
  preset_ = new QComboBox(forestBox);
  preset_->setObjectName("featurePreset");
  for (const auto& n : features::presetNames()) preset_->addItem(QString::fromStdString(n));
  preset_->setCurrentText("texture-depth-0.1");
  preset_->setToolTip(tr("Which features the trees may use: colour texture on the surface plane (radius in m), the "
                         "unnormalised image patch, shape (curvature, moment invariants, FPFH)"));
  form->addRow(tr("Features"), preset_);
  auto spin = [&](const char* name, int lo, int hi, int value, const QString& label, const QString& tip) {
    auto* s = new QSpinBox(forestBox);
    s->setObjectName(name);
    s->setRange(lo, hi);
    s->setValue(value);
    s->setToolTip(tip);
    form->addRow(label, s);
    return s;
  };
  trees_ = spin("forestTrees", 1, 100, 5, tr("Trees"), tr("More trees: smoother posteriors, slower (the seed: 5)"));
  depth_ = spin("forestDepth", 1, 30, 10, tr("Maximum depth"), tr("Deeper trees fit finer detail and overfit sooner (the seed: 10)"));
  fraction_ = new QDoubleSpinBox(forestBox);
  fraction_->setObjectName("forestFraction");
  fraction_->setRange(0.01, 1);
  fraction_->setSingleStep(0.05);
  fraction_->setValue(0.25);
  fraction_->setToolTip(tr("Fraction of the labelled pixels each tree is trained on (the seed: 0.25)"));
  form->addRow(tr("Pixels per tree"), fraction_);
  candidates_ = spin("forestCandidates", 1, 5000, 400, tr("Functions per node"),
                     tr("Random node functions tried at each split (the seed: 400)"));
  thresholdSearch_ = new QComboBox(forestBox);
  thresholdSearch_->setObjectName("forestThresholdSearch");
  thresholdSearch_->addItem(tr("random (the seed's)"), static_cast<int>(forest::ThresholdSearch::Random));
  thresholdSearch_->addItem(tr("histogram (every bin edge)"), static_cast<int>(forest::ThresholdSearch::Histogram));
  thresholdSearch_->setToolTip(tr("Random: a few random thresholds per function (the seed). Histogram: each function's "
                                  "values binned at their quantiles and every bin edge scored, as XGBoost and LightGBM do; "
                                  "more accurate on some data, about twice the training time (docs/forest.md)"));
  form->addRow(tr("Thresholds"), thresholdSearch_);
  thresholds_ = spin("forestThresholds", 1, 100, 5, tr("Thresholds per function"), tr("Random thresholds tried per function (the seed: 5)"));
  bins_ = spin("forestBins", 2, 256, 64, tr("Histogram bins"), tr("Quantile bins per function for the histogram search (2..256)"));
  const auto showSearch = [this] {
    const bool histogram = thresholdSearch_->currentData().toInt() == static_cast<int>(forest::ThresholdSearch::Histogram);
    if (auto* rows = qobject_cast<QFormLayout*>(thresholds_->parentWidget()->layout())) {
      rows->setRowVisible(thresholds_, !histogram);
      rows->setRowVisible(bins_, histogram);
    }
  };
  connect(thresholdSearch_, qOverload<int>(&QComboBox::currentIndexChanged), this, showSearch);
  showSearch();
  pool_ = spin("forestPool", 1, 20000, 800, tr("Function pool"),
               tr("Node functions drawn once and evaluated for every labelled pixel; each node tries some of them"));
  minLeaf_ = spin("forestMinLeaf", 1, 1000, 1, tr("Pixels per leaf"), tr("A split leaving fewer pixels on a side is not made"));
  subsampling_ = spin("forestSubsampling", 1, 8, 2, tr("Subsampling"), tr("Classify every n-th pixel in each direction (the seed: 2)"));
  largeFrameChoice_ = new QComboBox(forestBox);
  largeFrameChoice_->setObjectName("forestLargeFrames");
  largeFrameChoice_->addItem(tr("fast (surface and FPFH on 1 cm lattices)"), true);
  largeFrameChoice_->addItem(tr("exact (every pixel; seconds a frame)"), false);
  largeFrameChoice_->setToolTip(tr("How frames of more than 50,000 pixels (Kinect, RealSense, Azure Kinect) evaluate "
                                   "their geometry: fast keeps the real-frame accuracy within 0.01 at about a tenth of "
                                   "the time; exact is how models before 2026-12-16 did it (docs/forest.md)"));
  form->addRow(tr("Large frames"), largeFrameChoice_);
  layout->addWidget(forestBox);

  auto* trainRow = new QWidget(this);
  auto* trainLayout = new QHBoxLayout(trainRow);
  trainLayout->setContentsMargins(0, 0, 0, 0);
  train_ = new QPushButton(tr("Train"), trainRow);
  train_->setObjectName("trainButton");
  train_->setToolTip(tr("Train a forest on every labelled pixel of this recording and predict the frame shown (T)"));
  live_ = new QCheckBox(tr("Live"), trainRow);
  live_->setObjectName("liveTraining");
  live_->setToolTip(tr("Retrain after every stroke, in the background"));
  trainLayout->addWidget(train_, 1);
  trainLayout->addWidget(live_);
  layout->addWidget(trainRow);
  status_ = new QLabel(this);
  status_->setObjectName("trainStatus");
  status_->setWordWrap(true);
  status_->setAlignment(Qt::AlignLeft | Qt::AlignTop);  // a short text at the top of the room a long one took
  layout->addWidget(status_);
  auto* historyRow = new QWidget(this);
  auto* historyLayout = new QHBoxLayout(historyRow);
  historyLayout->setContentsMargins(0, 0, 0, 0);
  historyLayout->addWidget(new QLabel(tr("Model"), historyRow));
  history_ = new QComboBox(historyRow);
  history_->setObjectName("modelHistory");
  history_->setToolTip(tr("Every model trained in this project, kept in its models folder: choose one to show its prediction again"));
  historyLayout->addWidget(history_, 1);
  layout->addWidget(historyRow);
  connect(history_, qOverload<int>(&QComboBox::activated), this, &LabelPanel::historyChosen);
  posteriorBars_ = new PosteriorBars(this);
  posteriorBars_->setObjectName("posteriorBars");
  layout->addWidget(posteriorBars_);
  // Why the forest says what it says at the cursor: each tree's node functions on the pixel's path.
  explain_ = new QCheckBox(tr("Explain the pixel under the cursor"), this);
  explain_->setObjectName("explainPixel");
  explain_->setChecked(true);
  explain_->setToolTip(tr("Show, for the pixel under the cursor, the node functions each tree tested, their values and "
                          "thresholds, and the leaf it ended in"));
  layout->addWidget(explain_);
  decisionPath_ = new QPlainTextEdit(this);
  decisionPath_->setObjectName("decisionPath");
  decisionPath_->setReadOnly(true);
  decisionPath_->setLineWrapMode(QPlainTextEdit::NoWrap);
  decisionPath_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  decisionPath_->setPlaceholderText(tr("Hover over the 2D view with a forest's prediction shown."));
  decisionPath_->setFixedHeight(8 * decisionPath_->fontMetrics().lineSpacing() + 12);
  layout->addWidget(decisionPath_);
  connect(explain_, &QCheckBox::toggled, this, [this](bool on) {
    decisionPath_->setVisible(on);
    if (!on) decisionPath_->clear();
    Q_EMIT explainToggled(on);
  });
  labelNextNote_ = new QLabel(tr("Label next: trained forests rank the recording's frames here, most uncertain first."), this);
  labelNextNote_->setWordWrap(true);
  layout->addWidget(labelNextNote_);
  labelNext_ = new QListWidget(this);
  labelNext_->setObjectName("labelNext");
  labelNext_->setToolTip(tr("Frames where the forest is least sure (mean entropy of its posterior): painting there teaches it "
                            "most. Double-click or Enter goes to the frame."));
  labelNext_->setMinimumHeight(90);
  layout->addWidget(labelNext_, 1);
  connect(labelNext_, &QListWidget::itemActivated, this, [this](QListWidgetItem* item) {
    Q_EMIT labelNextChosen(item->data(Qt::UserRole).toInt(), item->data(Qt::UserRole + 1).toRect());
  });

  connect(tools_, &QButtonGroup::idClicked, this, &LabelPanel::toolChanged);
  connect(classes_, &QListWidget::currentRowChanged, this, &LabelPanel::displayChanged);  // the class probability map follows
  connect(classes_, &QListWidget::itemChanged, this, [this](QListWidgetItem* item) {
    const auto id = static_cast<std::uint16_t>(item->data(Qt::UserRole).toInt());
    const bool hide = item->checkState() != Qt::Checked;
    if (hide == (hidden_.count(id) > 0)) return;
    if (hide)
      hidden_.insert(id);
    else
      hidden_.erase(id);
    Q_EMIT displayChanged();
  });
  connect(opacity_, &QSlider::valueChanged, this, &LabelPanel::displayChanged);
  connect(classOpacity_, &QSlider::valueChanged, this, [this](int percent) {
    if (const std::uint16_t id = currentClass()) {
      if (percent == 100)
        classOpacityById_.erase(id);
      else
        classOpacityById_[id] = percent / 100.0;
      Q_EMIT displayChanged();
    }
  });
  connect(classes_, &QListWidget::currentRowChanged, this, [this] {
    const QSignalBlocker block(classOpacity_);  // showing the chosen class's value is no change
    classOpacity_->setValue(static_cast<int>(std::lround(100 * classOpacity(currentClass()))));
  });
  connect(prediction_, &QCheckBox::toggled, this, &LabelPanel::displayChanged);
  connect(brush_, qOverload<int>(&QSpinBox::valueChanged), this, &LabelPanel::toolChanged);
  connect(brush_, qOverload<int>(&QSpinBox::valueChanged), this, [this] { brushChosen_ = true; });
  connect(train_, &QPushButton::clicked, this, &LabelPanel::trainRequested);
  connect(live_, &QCheckBox::toggled, this, &LabelPanel::liveToggled);
}

void LabelPanel::setClasses(const labels::ClassTable& classes) {
  table_ = classes;
  const std::uint16_t keep = currentClass();
  const QSignalBlocker block(classes_);  // rebuilding the list is no visibility change
  classes_->clear();
  int row = 0;
  for (const labels::ClassInfo& c : classes.classes()) {
    QPixmap swatch(14, 14);
    swatch.fill(QColor(c.colour.r, c.colour.g, c.colour.b));
    auto* item = new QListWidgetItem(QIcon(swatch), QString("%1  %2").arg(++row).arg(QString::fromStdString(c.name)), classes_);
    item->setData(Qt::UserRole, c.id);
    item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
    item->setCheckState(hidden_.count(c.id) ? Qt::Unchecked : Qt::Checked);
    item->setToolTip(tr("Untick to hide this class's labels and predicted pixels in the overlay"));
  }
  for (int i = 0; i < classes_->count(); ++i)
    if (classes_->item(i)->data(Qt::UserRole).toInt() == keep) classes_->setCurrentRow(i);
  if (classes_->currentRow() < 0 && classes_->count() > 0) classes_->setCurrentRow(0);
}

void LabelPanel::setClassVisible(std::uint16_t id, bool visible) {
  for (int i = 0; i < classes_->count(); ++i)
    if (classes_->item(i)->data(Qt::UserRole).toInt() == id) classes_->item(i)->setCheckState(visible ? Qt::Checked : Qt::Unchecked);
}

std::uint16_t LabelPanel::currentClass() const {
  const QListWidgetItem* item = classes_->currentItem();
  return item ? static_cast<std::uint16_t>(item->data(Qt::UserRole).toInt()) : 0;
}

void LabelPanel::chooseClassRow(int row) {
  if (row >= 0 && row < classes_->count()) classes_->setCurrentRow(row);
}

LabelTool LabelPanel::tool() const { return static_cast<LabelTool>(tools_->checkedId()); }
int LabelPanel::brushRadius() const { return brush_->value(); }
void LabelPanel::setBrushRadius(int r) { brush_->setValue(r); }
double LabelPanel::brushRadiusMetres() const { return brushUnit_->currentIndex() == 1 ? brush_->value() / 100.0 : 0.0; }
double LabelPanel::fillToleranceM() const { return tolerance_->value() / 1000.0; }
double LabelPanel::labelOpacity() const { return opacity_->value() / 100.0; }
double LabelPanel::classOpacity(std::uint16_t id) const {
  const auto it = classOpacityById_.find(id);
  return it == classOpacityById_.end() ? 1.0 : it->second;
}
void LabelPanel::setClassOpacity(std::uint16_t id, double opacity) {
  for (int i = 0; i < classes_->count(); ++i)
    if (classes_->item(i)->data(Qt::UserRole).toInt() == id) classes_->setCurrentRow(i);
  if (currentClass() == id) classOpacity_->setValue(static_cast<int>(std::lround(100 * std::clamp(opacity, 0.0, 1.0))));
}
bool LabelPanel::showPrediction() const { return prediction_->isChecked(); }
bool LabelPanel::liveTraining() const { return live_->isChecked(); }

features::FeatureSpec LabelPanel::featureSpec() const {
  features::FeatureSpec s = customSpec_ && preset_->currentData().toString() == "custom"
                                ? *customSpec_
                                : features::presetSpec(preset_->currentText().toStdString());
  s.poolSize = pool_->value();
  s.subsampling = subsampling_->value();
  if (!largeFrameChoice_->currentData().toBool()) s.largeFrames = features::largeFramesFromParts("off");
  if (largeFrames_) s.largeFrames = *largeFrames_;
  return s;
}

forest::ForestSettings LabelPanel::forestSettings() const {
  forest::ForestSettings f;
  f.trees = trees_->value();
  f.maxDepth = depth_->value();
  f.sampleFraction = fraction_->value();
  f.candidateFeatures = candidates_->value();
  f.thresholds = thresholds_->value();
  f.thresholdSearch = static_cast<forest::ThresholdSearch>(thresholdSearch_->currentData().toInt());
  f.histogramBins = bins_->value();
  f.minSamplesLeaf = minLeaf_->value();
  return f;
}

namespace {

bool sameFeatures(const features::FeatureSpec& a, const features::FeatureSpec& b) {
  if (a.groups.size() != b.groups.size() || a.surface.radius != b.surface.radius ||
      a.surface.neighbourhood != b.surface.neighbourhood || a.fpfhRadius != b.fpfhRadius || a.seed != b.seed ||
      a.textureCamera != b.textureCamera)
    return false;
  for (size_t i = 0; i < a.groups.size(); ++i)
    if (a.groups[i].kind != b.groups[i].kind || a.groups[i].radius != b.groups[i].radius || a.groups[i].share != b.groups[i].share)
      return false;
  return true;
}

void setSpin(QSpinBox* s, int v) {
  if (v > s->maximum()) s->setMaximum(v);  // a sweep may go past the panel's usual range
  s->setValue(v);
}

}  // namespace

void LabelPanel::setTrainingSettings(const features::FeatureSpec& spec, const forest::ForestSettings& f, const QString& origin) {
  const int custom = preset_->findData(QString("custom"));
  int chosen = -1;
  for (int i = 0; i < preset_->count() && chosen < 0; ++i)
    if (i != custom && sameFeatures(features::presetSpec(preset_->itemText(i).toStdString()), spec)) chosen = i;
  if (chosen >= 0) {
    preset_->setCurrentIndex(chosen);
  } else {
    customSpec_ = spec;
    const QString name = tr("from %1").arg(origin);
    if (custom >= 0)
      preset_->setItemText(custom, name);
    else
      preset_->addItem(name, QString("custom"));
    preset_->setCurrentIndex(preset_->findData(QString("custom")));
    preset_->setItemData(preset_->currentIndex(), QString::fromStdString(spec.describe()), Qt::ToolTipRole);
  }
  setSpin(pool_, spec.poolSize);
  setSpin(subsampling_, spec.subsampling);
  setSpin(trees_, f.trees);
  setSpin(depth_, f.maxDepth);
  fraction_->setValue(f.sampleFraction);
  setSpin(candidates_, f.candidateFeatures);
  setSpin(thresholds_, f.thresholds);
  setSpin(bins_, f.histogramBins);
  setSpin(minLeaf_, f.minSamplesLeaf);
  thresholdSearch_->setCurrentIndex(std::max(0, thresholdSearch_->findData(static_cast<int>(f.thresholdSearch))));
}

bool LabelPanel::explainPixel() const { return explain_->isChecked(); }

void LabelPanel::setDecisionPath(const QString& text) {
  if (decisionPath_->toPlainText() == text) return;
  const int scroll = decisionPath_->verticalScrollBar()->value();  // a user reading tree 4 stays there as the cursor moves
  decisionPath_->setPlainText(text);
  decisionPath_->verticalScrollBar()->setValue(scroll);
}

void LabelPanel::setEnabledForPainting(bool on, const QString& why, bool offerProject, bool classesEditable) {
  for (QWidget* w : findChildren<QWidget*>()) {  // "label next" stays usable for moving around
    if (w == disabledWhy_ || w == createProject_ || w == labelNext_ || labelNext_->isAncestorOf(w)) continue;
    const bool classWidget = w == classes_ || w == classButtons_ || classButtons_->isAncestorOf(w);
    w->setEnabled(on || (classesEditable && classWidget));
  }
  disabledWhy_->setText(why);
  disabledWhy_->setVisible(!on);
  createProject_->setVisible(!on && offerProject);
}

void LabelPanel::setStatus(const QString& text) { showStatus(text); }

void LabelPanel::showStatus(const QString& text) {
  status_->setText(text);
  // The label keeps the tallest height its texts needed at this width: Live mode's status goes
  // from a training's short steps to a long result twice a stroke, and each change of height
  // moved everything below it, repainting the whole panel (at 640x480 the panel's repaints were
  // most of the GUI thread's longest stalls). Now only the label repaints.
  const int w = status_->width();
  if (w <= 0 || !status_->isVisible()) return;
  const int h = status_->heightForWidth(w);
  if (w != statusWidth_ || h > statusHeight_) {
    statusWidth_ = w, statusHeight_ = h;
    status_->setMinimumHeight(h);
  }
}

void LabelPanel::setHistory(const QStringList& entries, int current) {
  const QSignalBlocker block(history_);
  history_->clear();
  history_->addItems(entries);
  history_->setCurrentIndex(current);
}

void LabelPanel::setLabelNext(const std::vector<forest::FrameUncertainty>& ranked, int framesInRecording, const QString& note) {
  labelNext_->clear();
  for (const auto& u : ranked) {
    auto* item = new QListWidgetItem(tr("Frame %1   %2 bits   %3 % unsure").arg(u.frame, 5).arg(u.meanEntropyBits, 0, 'f', 3)
                                         .arg(100 * u.unsureFraction, 0, 'f', 1));
    const QRect region(u.worstRegion.x, u.worstRegion.y, u.worstRegion.width, u.worstRegion.height);
    item->setData(Qt::UserRole, u.frame);
    item->setData(Qt::UserRole + 1, region);
    item->setToolTip(tr("Most uncertain around pixels %1..%2, %3..%4 (%5 bits)")
                         .arg(region.left()).arg(region.right()).arg(region.top()).arg(region.bottom())
                         .arg(u.worstRegionBits, 0, 'f', 3));
    labelNext_->addItem(item);
  }
  if (!note.isEmpty())
    labelNextNote_->setText(note);
  else if (!ranked.empty())
    labelNextNote_->setText(tr("Label next: %1 of %2 frames ranked, most uncertain first").arg(ranked.size()).arg(framesInRecording));
}

void LabelPanel::setHoverPosterior(const std::vector<float>& probabilities, const std::vector<labels::ClassInfo>& classes) {
  posteriorBars_->setPosterior(probabilities, classes);
}

void LabelPanel::setTraining(bool running) {
  training_ = running;
  train_->setText(running ? tr("Training...") : tr("Train"));
}

void LabelPanel::setTrainingStep(const QString& what) {
  if (training_) showStatus(what);
}

void LabelPanel::suggestBrushFor(int width, int height) {
  if (brushChosen_ || brushUnit_->currentIndex() != 0) return;  // the user's choice stays
  // About 1/70 of the shorter side: 2 px on the SR4000's 176x144, 7 px on 640x480, 10 on 1280x720,
  // so that a stroke is as wide against the frame whatever the sensor.
  const int radius = std::clamp(static_cast<int>(std::lround(std::min(width, height) / 70.0)), 2, brush_->maximum());
  {
    const QSignalBlocker block(brush_);
    brush_->setValue(radius);
  }
  Q_EMIT toolChanged();
}

}  // namespace tof::widgets
