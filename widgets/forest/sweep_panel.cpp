#include "widgets/forest/sweep_panel.h"

#include <QCategoryAxis>
#include <QChart>
#include <QChartView>
#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLegendMarker>
#include <QLineEdit>
#include <QLineSeries>
#include <QMouseEvent>
#include <QPushButton>
#include <QScrollArea>
#include <QScatterSeries>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "core/evaluation/metrics.h"
#include "core/forest/sweep.h"
#include "widgets/common/chart_reset.h"
#include "widgets/common/scrolling.h"
#include "widgets/forest/sweep_heat_map.h"

namespace tof::widgets {

struct SweepPanel::Points {
  forest::SweepSpec spec;
  std::map<int, forest::SweepPoint> done;  ///< by spec index
  // The charts' series and value axes of this sweep (buildCharts), refilled as points arrive.
  std::vector<QLineSeries*> accuracyLines, trainLines, predictLines;
  QScatterSeries* chosen = nullptr;
  QValueAxis *accuracyY = nullptr, *seconds = nullptr, *ms = nullptr;
};

namespace {

/// Values a first sweep of each parameter usefully tries (the user edits them).
QString suggestedValues(const std::string& parameter) {
  static const std::map<std::string, const char*> values = {
      {"trees", "1,3,5,10,20"},          {"max-depth", "4,6,8,10,14"},     {"fraction", "0.05,0.1,0.25,0.5"},
      {"candidates", "50,100,200,400"},  {"thresholds", "1,3,5,10"},       {"bins", "16,32,64,128"},
      {"min-leaf", "1,5,20,50"},         {"pool", "200,400,800,1600"},     {"subsampling", "1,2,3,4"},
      {"radius", "0.03,0.05,0.07,0.1"},  {"fpfh-radius", "0.04,0.07,0.1"}, {"texture-radius", "0.05,0.1,0.15"},
      {"neighbourhood", "exact,integral-image"}};
  if (parameter == "features") {
    QStringList all;
    for (const auto& n : features::presetNames()) all << QString::fromStdString(n);
    return all.join(',');
  }
  const auto it = values.find(parameter);
  return it == values.end() ? QString() : QString::fromLatin1(it->second);
}

/// Mean IoU over the classes other than background (NaN without one).
double meanIouNoBackground(const forest::SweepPoint& p) {
  const int bg = p.confusion ? p.confusion->background() : -1;
  double sum = 0;
  int n = 0;
  for (int c = 0; c < static_cast<int>(p.metrics.iou.size()); ++c)
    if (c != bg && std::isfinite(p.metrics.iou[static_cast<size_t>(c)])) sum += p.metrics.iou[static_cast<size_t>(c)], ++n;
  return n ? sum / n : NAN;
}

QChartView* makeChart(QWidget* parent, const char* name) {
  auto* view = new QChartView(new QChart(), parent);
  view->setObjectName(name);
  view->setRenderHint(QPainter::Antialiasing);
  view->setMinimumSize(330, 190);
  view->chart()->legend()->setAlignment(Qt::AlignRight);  // a bottom dock is short: beside, not under
  view->chart()->setMargins(QMargins(4, 4, 4, 4));
  return view;
}

}  // namespace

SweepPanel::SweepPanel(QWidget* parent) : QWidget(parent), points_(std::make_unique<Points>()) {
  // The controls in a column on the left, the charts and the table beside them: a bottom dock
  // is wide and short.
  // The controls scroll when the dock is short; the charts (graphics views) stay outside the
  // scroll area, which would draw them twice.
  auto* outer = new QHBoxLayout(this);
  auto* controls = new QWidget(this);
  controls->setObjectName("sweepControls");
  auto* layout = new QVBoxLayout(controls);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* results = new QHBoxLayout();
  controls->setMaximumWidth(450);  // its texts wrap inside the column
  QScrollArea* controlsArea = scrolling(controls, "sweepControlsScroll", 120, this);
  controlsArea->setMaximumWidth(480);
  outer->addWidget(controlsArea);
  outer->addLayout(results, 1);
  auto* form = new QFormLayout();
  for (int a = 0; a < 2; ++a) {
    auto* row = new QWidget(this);
    auto* h = new QHBoxLayout(row);
    h->setContentsMargins(0, 0, 0, 0);
    param_[a] = new QComboBox(row);
    param_[a]->setObjectName(a == 0 ? "sweepParameter" : "sweepParameter2");
    for (const auto& p : forest::sweepParameters()) {
      param_[a]->addItem(QString::fromStdString(p.name), QString::fromStdString(p.name));
      param_[a]->setItemData(param_[a]->count() - 1, QString::fromStdString(p.description + " (" + p.range + ")"), Qt::ToolTipRole);
    }
    values_[a] = new QLineEdit(row);
    values_[a]->setObjectName(a == 0 ? "sweepValues" : "sweepValues2");
    values_[a]->setToolTip(tr("Values separated by commas (5,10,20), or a range of whole numbers: 1-20, or 1-20:5 for every 5th"));
    auto suggest = [this, a] {
      const std::string name = param_[a]->currentData().toString().toStdString();
      values_[a]->setText(suggestedValues(name));
      values_[a]->setPlaceholderText(QString::fromStdString(forest::sweepParameter(name).range));
      param_[a]->setToolTip(param_[a]->currentData(Qt::ToolTipRole).toString());
    };
    connect(param_[a], qOverload<int>(&QComboBox::currentIndexChanged), this, suggest);
    h->addWidget(param_[a]);
    h->addWidget(values_[a], 1);
    if (a == 0) {
      form->addRow(tr("Parameter"), row);
    } else {
      second_ = new QCheckBox(tr("Second parameter"), this);
      second_->setObjectName("sweepSecond");
      second_->setToolTip(tr("Sweep every pair of values of two parameters: drawn as a heat map"));
      form->addRow(second_, row);
      row->setEnabled(false);
      connect(second_, &QCheckBox::toggled, row, &QWidget::setEnabled);
    }
  }
  param_[0]->setCurrentIndex(std::max(0, param_[0]->findData(QString("max-depth"))));
  param_[1]->setCurrentIndex(std::max(0, param_[1]->findData(QString("trees"))));
  for (int a = 0; a < 2; ++a)  // the suggestion for the parameter chosen at start
    values_[a]->setText(suggestedValues(param_[a]->currentData().toString().toStdString()));

  auto* heldRow = new QWidget(this);
  auto* hh = new QHBoxLayout(heldRow);
  hh->setContentsMargins(0, 0, 0, 0);
  heldOut_ = new QComboBox(heldRow);
  heldOut_->setObjectName("sweepHeldOut");
  heldOut_->addItem(tr("ground-truth frames without painted labels"));
  heldOut_->addItem(tr("every n-th labelled frame"));
  heldOut_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);  // the column stays narrow
  heldOut_->setMinimumContentsLength(18);
  heldOut_->setToolTip(tr("The frames each model is evaluated on, never trained on: a project's ground-truth frames that "
                          "nobody painted (as Evaluate Models), or every n-th labelled frame held out of training"));
  every_ = new QSpinBox(heldRow);
  every_->setObjectName("sweepHoldOutEvery");
  every_->setRange(2, 1000);
  every_->setValue(3);
  every_->setPrefix(tr("n = "));
  every_->setEnabled(false);
  connect(heldOut_, qOverload<int>(&QComboBox::currentIndexChanged), every_, [this](int i) { every_->setEnabled(i == 1); });
  hh->addWidget(heldOut_, 1);
  hh->addWidget(every_);
  form->addRow(tr("Evaluated on"), heldRow);
  layout->addLayout(form);

  auto* buttons = new QHBoxLayout();
  run_ = new QPushButton(tr("Run Sweep"), this);
  run_->setObjectName("sweepRun");
  run_->setToolTip(tr("Train one forest per setting in the background, from the Labels panel's settings, each kept in the "
                      "project's model history, and evaluate each on the held-out frames"));
  cancel_ = new QPushButton(tr("Stop"), this);
  cancel_->setObjectName("sweepCancel");
  cancel_->setToolTip(tr("Stop after the setting being trained: the finished ones stay, no half-trained model is kept"));
  cancel_->setEnabled(false);
  holdOut_ = new QPushButton(tr("Hold Out Every 3rd Frame"), this);
  holdOut_->setObjectName("sweepOfferHoldOut");
  holdOut_->hide();
  connect(holdOut_, &QPushButton::clicked, this, [this] {
    setHoldOutEvery(3);
    holdOut_->hide();
    showMessage(tr("Every 3rd labelled frame is held out of training and evaluated on: Run Sweep again."));
  });
  buttons->addWidget(run_);
  buttons->addWidget(cancel_);
  buttons->addWidget(holdOut_);
  buttons->addStretch(1);
  layout->addLayout(buttons);
  connect(run_, &QPushButton::clicked, this, [this] { Q_EMIT runRequested(axes(), holdOutEvery()); });
  connect(cancel_, &QPushButton::clicked, this, [this] {
    cancel_->setEnabled(false);
    setProgress(tr("Stopping after the setting being trained..."));
    Q_EMIT cancelRequested();
  });

  for (QLabel** l : {&plan_, &progress_, &message_}) {
    *l = new QLabel(this);
    (*l)->setWordWrap(true);
    (*l)->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(*l);
  }
  plan_->setObjectName("sweepPlan");
  progress_->setObjectName("sweepProgress");
  message_->setObjectName("sweepMessage");

  auto* show = new QHBoxLayout();
  noBackground_ = new QCheckBox(tr("Without background"), this);
  noBackground_->setObjectName("sweepNoBackground");
  noBackground_->setToolTip(tr("Accuracy and mean IoU over the classes other than background"));
  heatMeasure_ = new QComboBox(this);
  heatMeasure_->setObjectName("sweepHeatMeasure");
  heatMeasure_->addItems({tr("class average"), tr("global accuracy"), tr("mean IoU"), tr("training s"), tr("prediction ms per frame")});
  heatMeasure_->setToolTip(tr("What the heat map of two parameters shows"));
  show->addWidget(noBackground_);
  show->addWidget(new QLabel(tr("Heat map:"), this));
  show->addWidget(heatMeasure_);
  show->addStretch(1);
  layout->addLayout(show);
  connect(noBackground_, &QCheckBox::toggled, this, [this] { redraw(); });
  connect(heatMeasure_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { redraw(); });

  auto* charts = results;
  accuracy_ = makeChart(this, "sweepAccuracyChart");
  time_ = makeChart(this, "sweepTimeChart");
  heat_ = new SweepHeatMap(this);
  heat_->hide();
  charts->addWidget(accuracy_, 1);
  charts->addWidget(heat_, 1);
  charts->addWidget(time_, 1);
  accuracy_->viewport()->installEventFilter(this);
  time_->viewport()->installEventFilter(this);
  connect(heat_, &SweepHeatMap::cellClicked, this, [this](int i) {
    if (points_->done.count(i)) selectPoint(i);
  });

  table_ = new QTableWidget(this);
  table_->setObjectName("sweepTable");
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->verticalHeader()->hide();
  table_->setMinimumHeight(110);
  results->addWidget(table_, 1);
  connect(table_, &QTableWidget::cellClicked, this, [this](int row, int) {
    if (QTableWidgetItem* it = table_->item(row, 0)) selectPoint(it->data(Qt::UserRole).toInt());
  });

  auto* chosen = new QHBoxLayout();
  layout->addWidget(selectedText_ = new QLabel(this));
  selectedText_->setText(tr("Click a point to train with its setting: the Labels panel takes it, and Evaluate Models its model."));
  selectedText_->setObjectName("sweepSelected");
  selectedText_->setWordWrap(true);
  show_ = new QPushButton(tr("Show in Evaluate Models"), this);
  show_->setObjectName("sweepShowModel");
  show_->setToolTip(tr("Evaluate the chosen point's model beside the model shown now"));
  chosen->addWidget(show_);
  chosen->addStretch(1);
  layout->addLayout(chosen);
  layout->addStretch(1);
  connect(show_, &QPushButton::clicked, this, [this] {
    if (selected_ >= 0) Q_EMIT showModelRequested(selected_);
  });
  updateButtons();
  buildCharts();
  redraw();
}

SweepPanel::~SweepPanel() = default;

QStringList SweepPanel::axes() const {
  QStringList out;
  for (int a = 0; a < (second_->isChecked() ? 2 : 1); ++a) out << param_[a]->currentData().toString() + "=" + values_[a]->text();
  return out;
}

void SweepPanel::setAxis(int axis, const QString& parameter, const QString& values) {
  if (axis == 1) {
    second_->setChecked(!parameter.isEmpty());
    if (parameter.isEmpty()) return;
  }
  const int i = param_[axis]->findData(parameter);
  if (i >= 0) param_[axis]->setCurrentIndex(i);
  values_[axis]->setText(values);
}

int SweepPanel::holdOutEvery() const { return heldOut_->currentIndex() == 1 ? every_->value() : 0; }

void SweepPanel::setHoldOutEvery(int n) {
  heldOut_->setCurrentIndex(n > 0 ? 1 : 0);
  if (n > 0) every_->setValue(n);
}

void SweepPanel::start(const forest::SweepSpec& spec, const QString& plan) {
  points_->spec = spec;
  points_->done.clear();
  selected_ = -1;
  running_ = true;
  plan_->setText(plan);
  progress_->clear();
  message_->clear();
  holdOut_->hide();
  const bool two = spec.axes.size() == 2;
  heat_->setVisible(two);
  accuracy_->setVisible(!two);
  if (two) {
    QStringList cols, rows;
    for (const auto& v : spec.axes[0].values) cols << QString::fromStdString(v);
    for (const auto& v : spec.axes[1].values) rows << QString::fromStdString(v);
    heat_->setAxes(QString::fromStdString(spec.axes[0].parameter), cols, QString::fromStdString(spec.axes[1].parameter), rows);
  }
  buildCharts();
  redraw();
}

void SweepPanel::addPoint(const forest::SweepPoint& point) {
  points_->done[point.index] = point;
  redraw();
}

void SweepPanel::setProgress(const QString& text) { progress_->setText(text); }

void SweepPanel::finish(const QString& text) {
  running_ = false;
  progress_->setText(text);
  updateButtons();
}

void SweepPanel::showMessage(const QString& text, bool problem) {
  message_->setStyleSheet(problem ? "color: #b00020;" : QString());
  message_->setText(text);
}

void SweepPanel::offerHoldOut(const QString& why) {
  showMessage(why, true);
  holdOut_->show();
}

int SweepPanel::pointCount() const { return static_cast<int>(points_->done.size()); }

const forest::SweepPoint* SweepPanel::point(int index) const {
  const auto it = points_->done.find(index);
  return it == points_->done.end() ? nullptr : &it->second;
}

QString SweepPanel::describe(int index) const {
  return index >= 0 && index < points_->spec.pointCount() ? QString::fromStdString(points_->spec.describe(index)) : QString();
}

double SweepPanel::measure(const forest::SweepPoint& p) const {
  return noBackground_->isChecked() ? p.metrics.averageAccuracyNoBackground : p.metrics.averageAccuracy;
}

int SweepPanel::bestPoint() const {
  int best = -1;
  double value = -INFINITY;
  for (const auto& [i, p] : points_->done)
    if (std::isfinite(measure(p)) && measure(p) > value) value = measure(p), best = i;
  return best;
}

void SweepPanel::selectPoint(int index) {
  const forest::SweepPoint* p = point(index);
  if (!p) return;
  selected_ = index;
  const auto& m = p->metrics;
  selectedText_->setText(tr("%1: class average %2, global %3, mean IoU %4; trained in %5 s")
                             .arg(QString::fromStdString(points_->spec.describe(index)))
                             .arg(m.averageAccuracy, 0, 'f', 3)
                             .arg(m.globalAccuracy, 0, 'f', 3)
                             .arg(m.meanIou, 0, 'f', 3)
                             .arg(p->trainSeconds, 0, 'f', 2));
  redraw();
  Q_EMIT pointSelected(index);
}

void SweepPanel::updateButtons() {
  run_->setEnabled(!running_);
  cancel_->setEnabled(running_);
  const forest::SweepPoint* p = point(selected_);
  show_->setEnabled(p && !p->modelFile.empty());
  show_->setToolTip(p && p->modelFile.empty() ? tr("Models of a sweep on a recording are not kept: open a project to keep them")
                                              : tr("Evaluate the chosen point's model beside the model shown now"));
}

void SweepPanel::redraw() {
  const bool two = points_->spec.axes.size() == 2;
  if (two) {
    const int k = heatMeasure_->currentIndex();
    std::vector<double> v(static_cast<size_t>(points_->spec.pointCount()), NAN);
    for (const auto& [i, p] : points_->done) {
      const auto& m = p.metrics;
      const bool nb = noBackground_->isChecked();
      v[static_cast<size_t>(i)] = k == 0   ? (nb ? m.averageAccuracyNoBackground : m.averageAccuracy)
                                  : k == 1 ? (nb ? m.globalAccuracyNoBackground : m.globalAccuracy)
                                  : k == 2 ? (nb ? meanIouNoBackground(p) : m.meanIou)
                                  : k == 3 ? p.trainSeconds
                                           : p.predictMsPerFrame;
    }
    heat_->setValues(v, heatMeasure_->currentText() + (k < 3 && noBackground_->isChecked() ? tr(" without background") : QString()),
                     k < 3 ? "%.3f" : "%.2f");
    heat_->setSelected(selected_);
    heat_->setBest(bestPoint());
  }
  drawLines();
  fillTable();
  updateButtons();
}

void SweepPanel::buildCharts() {
  // Axes and series are made once per sweep and then only refilled: Qt Charts can leave a removed
  // axis drawn when axes are replaced while the chart is shown.
  Points& P = *points_;
  QChart* acc = accuracy_->chart();
  QChart* tim = time_->chart();
  clearChart(acc);
  clearChart(tim);
  P.accuracyLines.clear(), P.trainLines.clear(), P.predictLines.clear();
  P.chosen = nullptr, P.accuracyY = P.seconds = P.ms = nullptr;
  acc->setTitle(tr("Accuracy on the held-out frames"));
  tim->setTitle(tr("Time"));
  if (P.spec.axes.empty()) return;
  const bool two = P.spec.axes.size() == 2;
  const auto& axis = P.spec.axes[0];
  const std::vector<double> numbers = axis.numbers();
  auto makeX = [&](QChart* chart) -> QAbstractAxis* {
    if (axis.numeric()) {
      auto* x = new QValueAxis(chart);
      const auto [lo, hi] = std::minmax_element(numbers.begin(), numbers.end());
      const double span = *hi > *lo ? *hi - *lo : 1;
      x->setRange(*lo - 0.05 * span, *hi + 0.05 * span);
      // Ticks at round values from the first one (a 1, 2 or 5 times a power of ten apart).
      const double raw = span / 4, ten = std::pow(10.0, std::floor(std::log10(raw))), f = raw / ten;
      x->setTickType(QValueAxis::TicksDynamic);
      x->setTickAnchor(*lo);
      x->setTickInterval((f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * ten);
      x->setLabelFormat("%g");
      x->setTitleText(QString::fromStdString(axis.parameter));
      chart->addAxis(x, Qt::AlignBottom);
      return x;
    }
    auto* x = new QCategoryAxis(chart);
    for (size_t i = 0; i < axis.values.size(); ++i) x->append(QString::fromStdString(axis.values[i]), static_cast<double>(i) + 0.5);
    x->setLabelsPosition(QCategoryAxis::AxisLabelsPositionCenter);
    x->setRange(-0.5, static_cast<double>(axis.values.size()) - 0.5);
    x->setTitleText(QString::fromStdString(axis.parameter));
    chart->addAxis(x, Qt::AlignBottom);
    return x;
  };
  if (!two) {
    QAbstractAxis* x = makeX(acc);
    P.accuracyY = new QValueAxis(acc);
    P.accuracyY->setRange(0, 1);
    P.accuracyY->setTitleText(tr("accuracy"));
    acc->addAxis(P.accuracyY, Qt::AlignLeft);
    for (const QString& name : {tr("class average"), tr("global"), tr("mean IoU")}) {
      auto* line = new QLineSeries(acc);
      line->setName(name);
      line->setPointsVisible(true);
      acc->addSeries(line);
      line->attachAxis(x);
      line->attachAxis(P.accuracyY);
      P.accuracyLines.push_back(line);
    }
    P.chosen = new QScatterSeries(acc);
    P.chosen->setName(tr("chosen"));
    P.chosen->setMarkerSize(14);
    P.chosen->setColor(Qt::transparent);
    P.chosen->setBorderColor(Qt::black);
    acc->addSeries(P.chosen);
    P.chosen->attachAxis(x);
    P.chosen->attachAxis(P.accuracyY);
    for (QLegendMarker* m : acc->legend()->markers(P.chosen)) m->setVisible(false);
  }
  // Time: training seconds (left) and prediction ms per frame (right), one pair of lines per
  // value of the second parameter when there are two.
  QAbstractAxis* x = makeX(tim);
  P.seconds = new QValueAxis(tim);
  P.seconds->setTitleText(tr("training s"));
  tim->addAxis(P.seconds, Qt::AlignLeft);
  P.ms = new QValueAxis(tim);
  P.ms->setTitleText(tr("prediction ms per frame"));
  tim->addAxis(P.ms, Qt::AlignRight);
  const int groups = two ? static_cast<int>(P.spec.axes[1].values.size()) : 1;
  for (int g = 0; g < groups; ++g) {
    const QString suffix = two ? QString(" (%1=%2)").arg(QString::fromStdString(P.spec.axes[1].parameter),
                                                        QString::fromStdString(P.spec.axes[1].values[static_cast<size_t>(g)]))
                               : QString();
    auto* train = new QLineSeries(tim);
    train->setName(tr("training s") + suffix);
    auto* predict = new QLineSeries(tim);
    predict->setName(tr("prediction ms") + suffix);
    for (auto* line : {train, predict}) {
      line->setPointsVisible(true);
      tim->addSeries(line);
      line->attachAxis(x);
    }
    QPen dashed = predict->pen();  // dashed; for two parameters in its training line's colour (one per value)
    if (two) dashed.setColor(train->color());
    dashed.setStyle(Qt::DashLine);
    predict->setPen(dashed);
    train->attachAxis(P.seconds);
    predict->attachAxis(P.ms);
    P.trainLines.push_back(train);
    P.predictLines.push_back(predict);
  }
  tim->legend()->setAlignment(Qt::AlignTop);  // two value axes take the sides
  tim->legend()->setVisible(!two);             // for two parameters the title says which line is which
  if (two) tim->setTitle(tr("Time, a colour per %1 (solid: training, dashed: prediction)").arg(QString::fromStdString(P.spec.axes[1].parameter)));
}

double SweepPanel::xOf(int index) const {
  const auto& axis = points_->spec.axes[0];
  const int v = points_->spec.valueIndices(index)[0];
  return axis.numeric() ? axis.numbers()[static_cast<size_t>(v)] : static_cast<double>(v);
}

void SweepPanel::drawLines() {
  Points& P = *points_;
  const bool nb = noBackground_->isChecked();
  accuracy_->chart()->setTitle(tr("Accuracy on the held-out frames") + (nb ? tr(" without background") : QString()));
  if (P.spec.axes.empty()) return;
  const bool two = P.spec.axes.size() == 2;
  std::vector<int> order;  // finished points by their parameter value
  for (const auto& [i, p] : P.done) order.push_back(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return xOf(a) < xOf(b); });
  if (!two && P.accuracyLines.size() == 3) {
    const std::function<double(const forest::SweepPoint&)> values[3] = {
        [this](const forest::SweepPoint& p) { return measure(p); },
        [nb](const forest::SweepPoint& p) { return nb ? p.metrics.globalAccuracyNoBackground : p.metrics.globalAccuracy; },
        [nb](const forest::SweepPoint& p) { return nb ? meanIouNoBackground(p) : p.metrics.meanIou; }};
    double lo = 1;
    for (int k = 0; k < 3; ++k) {
      QList<QPointF> pts;
      for (int i : order) {
        const double v = values[k](P.done.at(i));
        if (std::isfinite(v)) pts.append(QPointF(xOf(i), v)), lo = std::min(lo, v);
      }
      P.accuracyLines[static_cast<size_t>(k)]->replace(pts);
    }
    P.accuracyY->setRange(std::max(0.0, std::floor(lo * 10 - 0.5) / 10), 1);  // the points' spread, not a flat line at the top
    QList<QPointF> mark;
    if (P.done.count(selected_)) mark.append(QPointF(xOf(selected_), values[0](P.done.at(selected_))));
    P.chosen->replace(mark);
  }
  double maxS = 0, maxMs = 0;
  for (size_t g = 0; g < P.trainLines.size(); ++g) {
    QList<QPointF> train, predict;
    for (int i : order) {
      if (two && P.spec.valueIndices(i)[1] != static_cast<int>(g)) continue;
      const forest::SweepPoint& p = P.done.at(i);
      train.append(QPointF(xOf(i), p.trainSeconds));
      predict.append(QPointF(xOf(i), p.predictMsPerFrame));
      maxS = std::max(maxS, p.trainSeconds);
      maxMs = std::max(maxMs, p.predictMsPerFrame);
    }
    P.trainLines[g]->replace(train);
    P.predictLines[g]->replace(predict);
  }
  if (P.seconds) {
    P.seconds->setRange(0, std::max(0.1, maxS * 1.1));
    P.ms->setRange(0, std::max(0.1, maxMs * 1.1));
    for (QValueAxis* y : {P.seconds, P.ms}) {
      y->applyNiceNumbers();
      y->setLabelFormat("%g");
    }
  }
}

void SweepPanel::fillTable() {
  const auto& spec = points_->spec;
  QStringList head;
  for (const auto& a : spec.axes) head << QString::fromStdString(a.parameter);
  head << tr("class avg") << tr("global") << tr("class avg w/o bg") << tr("global w/o bg") << tr("mean IoU") << tr("train s")
       << tr("predict ms") << tr("model");
  table_->clear();
  table_->setColumnCount(static_cast<int>(head.size()));
  table_->setHorizontalHeaderLabels(head);
  table_->setRowCount(static_cast<int>(points_->done.size()));
  const int best = bestPoint();
  int row = 0;
  for (const auto& [i, p] : points_->done) {
    int col = 0;
    auto put = [&](const QString& text) {
      auto* item = new QTableWidgetItem(text);
      item->setData(Qt::UserRole, i);
      if (i == best) {
        QFont f = item->font();
        f.setBold(true);
        item->setFont(f);
      }
      table_->setItem(row, col++, item);
    };
    for (const auto& v : p.values) put(QString::fromStdString(v));
    const auto& m = p.metrics;
    for (double v : {m.averageAccuracy, m.globalAccuracy, m.averageAccuracyNoBackground, m.globalAccuracyNoBackground, m.meanIou})
      put(std::isfinite(v) ? QString::number(v, 'f', 3) : QStringLiteral("-"));
    put(QString::number(p.trainSeconds, 'f', 2));
    put(QString::number(p.predictMsPerFrame, 'f', 2));
    put(p.modelFile.empty() ? tr("not kept") : QString::fromStdString(p.modelFile).section('/', -1));
    if (i == selected_) table_->selectRow(row);
    ++row;
  }
  table_->resizeColumnsToContents();
}

int SweepPanel::pointAt(double x) const {
  if (points_->spec.axes.empty()) return -1;
  int best = -1;
  double dist = INFINITY;
  for (const auto& [i, p] : points_->done)
    if (std::abs(xOf(i) - x) < dist) dist = std::abs(xOf(i) - x), best = i;
  return best;
}

QPoint SweepPanel::pointPosition(int index) const {
  const forest::SweepPoint* p = point(index);
  if (!p) return {-1, -1};
  if (points_->spec.axes.size() == 2) return heat_->cellRect(index).center();
  QChart* chart = accuracy_->chart();
  const QList<QAbstractSeries*> series = chart->series();
  if (series.isEmpty()) return {-1, -1};
  const QPointF inChart = chart->mapToPosition(QPointF(xOf(index), measure(*p)), series.front());
  return accuracy_->mapFromScene(chart->mapToScene(inChart));
}

bool SweepPanel::eventFilter(QObject* watched, QEvent* event) {
  // A click in a chart chooses the point whose parameter value is nearest to where it landed
  // (within 20 pixels across): the series' own hit test needs the click on the line itself.
  // With two parameters the heat map chooses (a value across stands for a column of settings).
  if (event->type() == QEvent::MouseButtonPress && points_->spec.axes.size() == 1 &&
      (watched == accuracy_->viewport() || watched == time_->viewport())) {
    auto* view = watched == accuracy_->viewport() ? accuracy_ : time_;
    QChart* chart = view->chart();
    const QList<QAbstractSeries*> series = chart->series();
    if (!series.isEmpty()) {
      const QPointF scene = view->mapToScene(static_cast<QMouseEvent*>(event)->position().toPoint());
      const QPointF value = chart->mapToValue(chart->mapFromScene(scene), series.front());
      const int i = pointAt(value.x());
      if (i >= 0) {
        const QPointF at = chart->mapToPosition(QPointF(xOf(i), value.y()), series.front());
        if (std::abs(at.x() - chart->mapFromScene(scene).x()) <= 20) {
          selectPoint(i);
          return true;
        }
      }
    }
  }
  return QWidget::eventFilter(watched, event);
}

}  // namespace tof::widgets
