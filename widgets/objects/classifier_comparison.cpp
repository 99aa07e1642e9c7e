// TBB before any Qt header (its profiling.h has a member named `emit`): object_crossval.h
// reaches the forest, which does not include TBB today, but keep the order the rule asks.
#include "core/objects/feature_reliability.h"
#include "core/objects/labelled_views.h"
#include "core/objects/object_model_file.h"
#include "core/objects/object_crossval.h"

#include "widgets/common/chart_reset.h"
#include "widgets/objects/classifier_comparison.h"

#include <QBarCategoryAxis>
#include <QBarSet>
#include <QChart>
#include <QChartView>
#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollBar>
#include <QSpinBox>
#include <QSplitter>
#include <QStackedBarSeries>
#include <QTableWidget>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error/errors.h"
#include "widgets/common/task_runner.h"

namespace tof::widgets {

namespace ob = tof::objects;

namespace {

QString percent(double f) { return QString::number(100 * f, 'f', 1); }

/// Columns of equal width over the table when every one's content fits so, else each as wide as
/// its content (a narrow table scrolls rather than cutting "computer mouse").
void fitColumns(QTableWidget* t) {
  QHeaderView* h = t->horizontalHeader();
  h->setSectionResizeMode(QHeaderView::Interactive);
  t->resizeColumnsToContents();
  const int n = t->columnCount();
  if (n == 0) return;
  int widest = 0;
  for (int c = 0; c < n; ++c) widest = std::max(widest, t->columnWidth(c));
  // The room beside the row names (their header is sized for the new names only later).
  const int room = t->width() - 2 * t->frameWidth() - t->verticalHeader()->sizeHint().width() - t->verticalScrollBar()->sizeHint().width();
  if (widest * n <= room) {
    h->setSectionResizeMode(QHeaderView::Stretch);
    return;
  }
  int total = 0;
  for (int c = 0; c < n; ++c) total += t->columnWidth(c);
  if (total < room)  // the room left shared out
    for (int c = 0; c < n; ++c) t->setColumnWidth(c, t->columnWidth(c) + (room - total) / n);
}

}  // namespace

ClassifierComparison::ClassifierComparison(QWidget* parent) : QDialog(parent) {
  setObjectName("classifierComparison");
  setWindowTitle(tr("Compare Object Classifiers"));
  runner_ = new TaskRunner(this);

  source_ = new QLineEdit(this);
  source_->setObjectName("comparisonSource");
  source_->setPlaceholderText(tr("A synthetic object-views recording or a UW RGB-D Object folder"));
  source_->setToolTip(tr("Labelled object views: a UW RGB-D Object folder (root, category or instance), a synthetic object-views or "
                         "tabletop-objects recording, or a UW RGB-D Scenes folder (objects found by segmentation)"));
  browse_ = new QPushButton(tr("Browse..."), this);
  objects_ = new QComboBox(this);
  objects_->setObjectName("comparisonObjects");
  objects_->addItem(tr("Truth masks"), QStringLiteral("truth"));
  objects_->addItem(tr("Segmented objects"), QStringLiteral("segment"));
  objects_->setToolTip(tr("Each view's object: its truth mask, or what segmentation finds on it"));
  grouping_ = new QComboBox(this);
  grouping_->setObjectName("comparisonGrouping");
  grouping_->addItem(tr("by instance"), QStringLiteral("instance"));
  grouping_->addItem(tr("by view"), QStringLiteral("view"));
  grouping_->addItem(tr("by frame range"), QStringLiteral("frame-range"));
  grouping_->setToolTip(tr("Instance: views of one object never on both sides; view: one instance per class; frame range: "
                           "contiguous frame blocks of a video"));
  folds_ = new QSpinBox(this);
  folds_->setObjectName("comparisonFolds");
  folds_->setRange(2, 100);
  folds_->setValue(10);
  sets_ = new QListWidget(this);
  sets_->setObjectName("comparisonSets");
  for (const ob::DescriptorSet& s : ob::defaultDescriptorSets()) {
    auto* item = new QListWidgetItem(QStringLiteral("%1  (%2)").arg(QString::fromStdString(s.name), QString::fromStdString(ob::descriptorNames(s.kinds))),
                                     sets_);
    item->setData(Qt::UserRole, QString::fromStdString(s.name));
    item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
    item->setCheckState(Qt::Checked);
  }
  sets_->setMaximumHeight(150);
  knn_ = new QCheckBox(tr("k-NN (seed 001)"), this);
  knn_->setObjectName("comparisonKnn");
  knn_->setChecked(true);
  forest_ = new QCheckBox(tr("Random forest"), this);
  forest_->setObjectName("comparisonForest");
  forest_->setChecked(true);
  run_ = new QPushButton(tr("Run"), this);
  run_->setObjectName("comparisonRun");
  run_->setDefault(true);
  progress_ = new QProgressBar(this);
  progress_->setObjectName("comparisonProgress");
  progress_->setVisible(false);
  status_ = new QLabel(tr("Choose labelled views and press Run."), this);
  status_->setObjectName("comparisonStatus");
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);

  table_ = new QTableWidget(0, 0, this);
  table_->setObjectName("comparisonTable");
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setToolTip(tr("Accuracy (class average) in %; click a cell for its confusion matrix"));
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  cellTitle_ = new QLabel(this);
  cellTitle_->setObjectName("comparisonCellTitle");
  cellTitle_->setWordWrap(true);
  confusion_ = new QTableWidget(this);
  confusion_->setObjectName("comparisonConfusion");
  confusion_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  confusion_->setToolTip(tr("Confusion matrix: rows are the true class, columns the predicted one, in % of the row"));
  confusion_->horizontalHeader()->setMinimumSectionSize(52);
  chart_ = new QChartView(new QChart(), this);
  chart_->setObjectName("comparisonReliability");
  chart_->setRenderHint(QPainter::Antialiasing);
  chart_->setMinimumHeight(200);
  chart_->chart()->setTitle(tr("Descriptors kept and dropped by the k-NN"));
  chart_->chart()->legend()->setAlignment(Qt::AlignBottom);

  model_ = new QLineEdit(this);
  model_->setObjectName("comparisonModel");
  model_->setPlaceholderText(tr("A k-NN object model (tofcli objects train); empty: one learnt from the views above"));
  recording_ = new QLineEdit(this);
  recording_->setObjectName("comparisonRecording");
  recording_->setPlaceholderText(tr("A recording whose objects it classifies"));
  reliabilityRun_ = new QPushButton(tr("Reliability over Recording"), this);
  reliabilityRun_->setObjectName("comparisonReliabilityRun");
  reliabilityRun_->setToolTip(tr("Segment every frame of the recording, classify its objects with the k-NN model (without one: "
                                 "a k-NN learnt from the views above on the set of the cell shown) and count the descriptors it "
                                 "kept and dropped"));

  auto* sourceRow = new QHBoxLayout;
  sourceRow->addWidget(source_, 1);
  sourceRow->addWidget(browse_);
  auto* classifiers = new QHBoxLayout;
  classifiers->addWidget(knn_);
  classifiers->addWidget(forest_);
  classifiers->addStretch(1);
  auto* foldRow = new QHBoxLayout;
  foldRow->addWidget(folds_);
  foldRow->addWidget(grouping_, 1);
  auto* form = new QFormLayout;
  form->addRow(tr("Views"), sourceRow);
  form->addRow(tr("Objects"), objects_);
  form->addRow(tr("Folds"), foldRow);
  form->addRow(tr("Descriptor sets"), sets_);
  form->addRow(tr("Classifiers"), classifiers);
  auto* runRow = new QHBoxLayout;
  runRow->addWidget(run_);
  runRow->addWidget(progress_, 1);

  auto* left = new QWidget(this);
  auto* leftLayout = new QVBoxLayout(left);
  leftLayout->setContentsMargins(0, 0, 0, 0);
  leftLayout->addLayout(form);
  leftLayout->addLayout(runRow);
  leftLayout->addWidget(status_);
  leftLayout->addWidget(table_, 1);
  auto* right = new QWidget(this);
  auto* rightLayout = new QVBoxLayout(right);
  rightLayout->setContentsMargins(0, 0, 0, 0);
  rightLayout->addWidget(cellTitle_);
  rightLayout->addWidget(confusion_, 3);
  rightLayout->addWidget(chart_, 2);
  auto* reliabilityForm = new QFormLayout;
  reliabilityForm->addRow(tr("Model"), model_);
  reliabilityForm->addRow(tr("Recording"), recording_);
  reliabilityForm->addRow(QString(), reliabilityRun_);
  rightLayout->addLayout(reliabilityForm);
  auto* split = new QSplitter(Qt::Horizontal, this);
  split->addWidget(left);
  split->addWidget(right);
  split->setStretchFactor(0, 2);
  split->setStretchFactor(1, 3);
  split->setSizes({480, 800});
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(split);
  resize(1280, 760);
  clearCell(tr("Run the comparison, then click a cell."));

  connect(browse_, &QPushButton::clicked, this, &ClassifierComparison::browse);
  connect(run_, &QPushButton::clicked, this, [this] {
    if (isRunning())
      cancel();
    else
      run();
  });
  connect(table_, &QTableWidget::cellClicked, this, &ClassifierComparison::showCell);
  connect(reliabilityRun_, &QPushButton::clicked, this, [this] {
    if (isRunning())
      cancel();
    else
      runReliability();
  });
  connect(runner_, &TaskRunner::progress, this, [this](long done, long total, const QString& what) {
    progress_->setRange(0, static_cast<int>(std::max(1L, total)));
    progress_->setValue(static_cast<int>(std::min(done, total)));
    status_->setText(what);
  });
}

ClassifierComparison::~ClassifierComparison() = default;

void ClassifierComparison::setSource(const QString& folder) { source_->setText(folder); }
QString ClassifierComparison::source() const { return source_->text().trimmed(); }
void ClassifierComparison::setFolds(int folds) { folds_->setValue(folds); }

void ClassifierComparison::setCheckedSets(const QStringList& names) {
  for (int i = 0; i < sets_->count(); ++i) {
    QListWidgetItem* item = sets_->item(i);
    item->setCheckState(names.contains(item->data(Qt::UserRole).toString()) ? Qt::Checked : Qt::Unchecked);
  }
}

void ClassifierComparison::setClassifiers(bool knn, bool forest) {
  knn_->setChecked(knn);
  forest_->setChecked(forest);
}

ob::CrossvalSettings ClassifierComparison::crossvalSettings() const {
  ob::CrossvalSettings s;
  s.folds = folds_->value();
  s.grouping = ob::parseFoldGrouping(grouping_->currentData().toString().toStdString());
  const auto all = ob::defaultDescriptorSets();
  s.sets.clear();
  for (int i = 0; i < sets_->count() && i < static_cast<int>(all.size()); ++i)
    if (sets_->item(i)->checkState() == Qt::Checked) s.sets.push_back(all[static_cast<size_t>(i)]);
  s.classifiers.clear();
  if (knn_->isChecked()) s.classifiers.push_back(ob::ObjectClassifierKind::Knn);
  if (forest_->isChecked()) s.classifiers.push_back(ob::ObjectClassifierKind::Forest);
  return s;
}

ob::LabelledViewsOptions ClassifierComparison::viewsOptions() const {
  ob::LabelledViewsOptions o;
  o.objects = ob::parseViewObjects(objects_->currentData().toString().toStdString());
  return o;
}

void ClassifierComparison::browse() {
  const QString d = QFileDialog::getExistingDirectory(this, tr("Labelled Object Views"), source());
  if (!d.isEmpty()) setSource(d);
}

bool ClassifierComparison::isRunning() const { return runner_->isBusy(); }
void ClassifierComparison::cancel() { runner_->cancel(); }
QString ClassifierComparison::statusText() const { return status_->text(); }

void ClassifierComparison::setRunning(bool running) {
  run_->setText(running ? tr("Stop") : tr("Run"));
  progress_->setVisible(running);
  if (running) progress_->setRange(0, 0);
  reliabilityRun_->setText(running ? tr("Stop") : tr("Reliability over Recording"));
  for (QWidget* w : std::initializer_list<QWidget*>{source_, browse_, objects_, grouping_, folds_, sets_, knn_, forest_, model_, recording_})
    w->setEnabled(!running);
}

bool ClassifierComparison::run() {
  if (isRunning()) return false;
  const QString folder = source();
  const ob::CrossvalSettings settings = crossvalSettings();
  QString refuse;
  if (folder.isEmpty())
    refuse = tr("Choose the labelled views first.");
  else if (settings.sets.empty())
    refuse = tr("Check at least one descriptor set.");
  else if (settings.classifiers.empty())
    refuse = tr("Check at least one classifier.");
  if (!refuse.isEmpty()) {
    status_->setText(refuse);
    return false;
  }
  const ob::LabelledViewsOptions options = viewsOptions();
  const std::string input = folder.toStdString();
  auto out = std::make_shared<std::shared_ptr<ob::CrossvalResult>>();
  auto views = std::make_shared<size_t>(0);
  auto seconds = std::make_shared<double>(0);
  auto note = std::make_shared<std::string>();
  setRunning(true);
  status_->setText(tr("Reading the views of %1").arg(folder));
  runner_->run(
      tr("Comparing object classifiers"),
      [input, options, settings, out, views, seconds, note](const JobControl& job) {
        const auto t0 = std::chrono::steady_clock::now();
        std::string loadNote, describeNote;
        const auto labelled = ob::loadLabelledViews(input, options, job, &loadNote);
        if (labelled.empty()) throw BadInputError(input, "no labelled object view found");
        *views = labelled.size();
        *out = std::make_shared<ob::CrossvalResult>(ob::crossValidateViews(labelled, ob::DescriptorSettings{}, settings, job, &describeNote));
        *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        *note = loadNote + (loadNote.empty() || describeNote.empty() ? "" : "; ") + describeNote;
      },
      [this, out, views, seconds, note, folder](const TaskResult& r) {
        setRunning(false);
        if (!r.ok()) {
          status_->setText(r.status == TaskResult::Status::Cancelled ? tr("Stopped: the table shown is the previous one.")
                                                                     : tr("Comparison failed: %1").arg(r.message));
          Q_EMIT finished(false, r.message);
          return;
        }
        result_ = *out;
        showResult();
        QString text = tr("%n view(s) of %1 in %2 s", nullptr, static_cast<int>(*views)).arg(QFileInfo(folder).fileName()).arg(*seconds, 0, 'f', 1);
        text += QStringLiteral(" · ") + tr("%1 folds over %2 groups").arg(result_->plan.folds).arg(result_->plan.groups);
        if (!result_->plan.note.empty()) text += QStringLiteral(" (") + QString::fromStdString(result_->plan.note) + QStringLiteral(")");
        for (const auto& n : result_->notes) text += QStringLiteral("\n") + QString::fromStdString(n);
        if (!note->empty()) text += QStringLiteral("\n") + QString::fromStdString(*note);
        status_->setText(text);
        status_->setToolTip(folder);
        Q_EMIT finished(true, text);
      });
  return true;
}

void ClassifierComparison::showResult() {
  const ob::CrossvalResult& r = *result_;
  table_->clear();
  table_->setRowCount(static_cast<int>(r.sets.size()));
  table_->setColumnCount(static_cast<int>(r.classifiers.size()));
  QStringList columns, rows;
  for (auto c : r.classifiers) columns << (c == ob::ObjectClassifierKind::Knn ? tr("k-NN") : tr("Forest"));
  for (const auto& s : r.sets) rows << QString::fromStdString(s.name);
  table_->setHorizontalHeaderLabels(columns);
  table_->setVerticalHeaderLabels(rows);
  for (size_t si = 0; si < r.sets.size(); ++si) {
    table_->verticalHeaderItem(static_cast<int>(si))->setToolTip(QString::fromStdString(ob::descriptorNames(r.sets[si].kinds)));
    for (size_t ci = 0; ci < r.classifiers.size(); ++ci) {
      const ob::CrossvalCell& c = r.cell(si, ci);
      auto* item = new QTableWidgetItem(QStringLiteral("%1  (%2)").arg(percent(c.accuracy), percent(c.classAverage)));
      item->setData(kAccuracyRole, c.accuracy);
      item->setData(kClassAverageRole, c.classAverage);
      item->setTextAlignment(Qt::AlignCenter);
      item->setToolTip(tr("%1 of %2 views right; class average %3 %; %4 s").arg(c.correct).arg(c.total).arg(percent(c.classAverage)).arg(c.seconds, 0, 'f', 2));
      item->setBackground(QColor::fromHsvF(0.33 * std::clamp(c.accuracy, 0.0, 1.0), 0.35, 1.0));
      table_->setItem(static_cast<int>(si), static_cast<int>(ci), item);
    }
  }
  // The best cell first: where a user looks next.
  size_t best = 0;
  for (size_t i = 1; i < r.cells.size(); ++i)
    if (r.cells[i].accuracy > r.cells[best].accuracy) best = i;
  if (r.cells.empty()) {
    clearCell(tr("No cell."));
  } else {
    const int s = static_cast<int>(best / r.classifiers.size()), c = static_cast<int>(best % r.classifiers.size());
    table_->setCurrentCell(s, c);
    showCell(s, c);
  }
}

void ClassifierComparison::clearCell(const QString& why) {
  shownSet_ = shownClassifier_ = -1;
  cellTitle_->setText(why);
  confusion_->clear();
  confusion_->setRowCount(0);
  confusion_->setColumnCount(0);
  QChart* chart = chart_->chart();
  clearChart(chart);
}

void ClassifierComparison::showCell(int set, int classifier) {
  if (!result_ || set < 0 || classifier < 0 || set >= static_cast<int>(result_->sets.size()) ||
      classifier >= static_cast<int>(result_->classifiers.size()))
    return;
  const ob::CrossvalResult& r = *result_;
  const ob::CrossvalCell& cell = r.cell(static_cast<size_t>(set), static_cast<size_t>(classifier));
  const ob::DescriptorSet& ds = r.sets[static_cast<size_t>(set)];
  const bool knn = cell.classifier == ob::ObjectClassifierKind::Knn;
  shownSet_ = set;
  shownClassifier_ = classifier;
  QString title = tr("%1 with the %2: %3 % right (%4 of %5), class average %6 %")
                      .arg(QString::fromStdString(ds.name), knn ? tr("k-NN") : tr("forest"), percent(cell.accuracy))
                      .arg(cell.correct)
                      .arg(cell.total)
                      .arg(percent(cell.classAverage));
  if (cell.undecided) title += QStringLiteral("; ") + tr("%n view(s) undecided", nullptr, cell.undecided);
  cellTitle_->setText(title);

  // Confusion as the evaluation panel draws it: % of the row, green diagonal, red elsewhere.
  const int n = static_cast<int>(r.classes.size());
  confusion_->clear();
  confusion_->setRowCount(n);
  confusion_->setColumnCount(n);
  QStringList names;
  for (const auto& c : r.classes) names << QString::fromStdString(c);
  confusion_->setHorizontalHeaderLabels(names);
  confusion_->setVerticalHeaderLabels(names);
  for (int t = 0; t < n; ++t) {
    long row = 0;
    for (int p = 0; p < n; ++p) row += cell.confusionAt(static_cast<size_t>(t), static_cast<size_t>(p), static_cast<size_t>(n));
    for (int p = 0; p < n; ++p) {
      const int count = cell.confusionAt(static_cast<size_t>(t), static_cast<size_t>(p), static_cast<size_t>(n));
      const double f = row ? static_cast<double>(count) / static_cast<double>(row) : NAN;
      auto* item = new QTableWidgetItem(std::isfinite(f) ? QString::number(100 * f, 'f', 1) : QStringLiteral("-"));
      item->setData(Qt::UserRole, count);
      item->setTextAlignment(Qt::AlignCenter);
      item->setToolTip(tr("%n view(s)", nullptr, count));
      if (std::isfinite(f)) item->setBackground(QColor::fromHsvF(t == p ? 0.33 : 0.0, std::min(1.0, f), 1.0));
      confusion_->setItem(t, p, item);
    }
  }
  fitColumns(confusion_);

  // Kept and dropped per descriptor of the set (the k-NN's reliability test).
  if (!knn) {
    showBars(tr("The forest uses every descriptor: nothing is dropped"), {}, {}, {}, {}, 0);
    return;
  }
  std::vector<QString> kinds;
  std::vector<int> kept, dropped;
  for (size_t k = 0; k < ds.kinds.size(); ++k) {
    kinds.push_back(QString::fromStdString(ob::descriptorName(ds.kinds[k])));
    kept.push_back(cell.keptOfKind(k));
    dropped.push_back(k < cell.droppedPerKind.size() ? cell.droppedPerKind[k] : 0);
  }
  showBars(tr("Descriptors the k-NN kept and dropped over %n test view(s)", nullptr, cell.total), kinds, kept, dropped, cell.meanReliability,
           cell.total);
}

void ClassifierComparison::showBars(const QString& title, const std::vector<QString>& kinds, const std::vector<int>& kept,
                                    const std::vector<int>& dropped, const std::vector<double>& meanReliability, int total) {
  QChart* chart = chart_->chart();
  clearChart(chart);
  chart->setTitle(title);
  if (kinds.empty()) return;
  auto* series = new QStackedBarSeries(chart);
  series->setObjectName("reliabilitySeries");
  auto* keptSet = new QBarSet(tr("kept"));
  auto* droppedSet = new QBarSet(tr("dropped"));
  keptSet->setColor(QColor(60, 120, 220));
  droppedSet->setColor(QColor(220, 50, 50));
  QStringList categories;
  for (size_t k = 0; k < kinds.size(); ++k) {
    *keptSet << kept[k];
    *droppedSet << dropped[k];
    QString label = kinds[k];
    if (k < meanReliability.size()) label += QStringLiteral(" (R %1)").arg(meanReliability[k], 0, 'f', 2);
    categories << label;
  }
  series->append(keptSet);
  series->append(droppedSet);
  chart->addSeries(series);
  auto* x = new QBarCategoryAxis(chart);
  x->append(categories);
  auto* y = new QValueAxis(chart);
  y->setRange(0, std::max(1, total));
  y->setLabelFormat(QStringLiteral("%d"));
  y->setTitleText(tr("objects"));
  chart->addAxis(x, Qt::AlignBottom);
  chart->addAxis(y, Qt::AlignLeft);
  series->attachAxis(x);
  series->attachAxis(y);
}

void ClassifierComparison::setReliabilityInputs(const QString& model, const QString& recording) {
  model_->setText(model);
  recording_->setText(recording);
}

bool ClassifierComparison::runReliability() {
  if (isRunning()) return false;
  const QString model = model_->text().trimmed(), recording = recording_->text().trimmed();
  if (recording.isEmpty()) {
    status_->setText(tr("Choose a recording for the reliability."));
    return false;
  }
  // Without a model file: a k-NN learnt here from every view of the source, on the descriptor
  // set of the cell shown (else the first set checked), with the comparison's k-NN settings.
  const ob::CrossvalSettings cv = crossvalSettings();
  ob::DescriptorSet set;
  if (model.isEmpty()) {
    if (result_ && shownSet_ >= 0 && shownSet_ < static_cast<int>(result_->sets.size()))
      set = result_->sets[static_cast<size_t>(shownSet_)];
    else if (!cv.sets.empty())
      set = cv.sets.front();
    if (source().isEmpty() || set.kinds.empty()) {
      status_->setText(tr("Choose a k-NN object model, or views and a descriptor set above to learn one from, and a recording."));
      return false;
    }
  }
  const std::string modelFile = model.toStdString(), folder = recording.toStdString(), views = source().toStdString();
  const ob::LabelledViewsOptions options = viewsOptions();
  const ob::KnnSettings knn = cv.knn;
  const std::uint64_t seed = cv.seed;
  auto out = std::make_shared<std::shared_ptr<ob::FeatureReliability>>();
  auto learnt = std::make_shared<int>(0);
  setRunning(true);
  status_->setText(model.isEmpty() ? tr("Learning a k-NN on %1 from the views of %2").arg(QString::fromStdString(set.name), source())
                                   : tr("Classifying the objects of %1").arg(QFileInfo(recording).fileName()));
  runner_->run(
      tr("Reliability over a recording"),
      [modelFile, folder, views, options, set, knn, seed, out, learnt](const JobControl& job) {
        auto learn = [&] {
          const auto labelled = ob::loadLabelledViews(views, options, job);
          *learnt = static_cast<int>(labelled.size());
          return ob::ObjectClassifier::trainKnn(ob::describeObjects(labelled, set.kinds, {}, nullptr, seed, job), knn);
        };
        const ob::ObjectClassifier classifier = modelFile.empty() ? learn() : ob::readObjectModel(modelFile).classifier;
        const io::RecordingReader reader(folder);
        *out = std::make_shared<ob::FeatureReliability>(ob::featureReliability(classifier, reader, ob::SegmentationSettings{}, job));
      },
      [this, out, recording, learnt, set](const TaskResult& r) {
        setRunning(false);
        if (!r.ok()) {
          status_->setText(r.status == TaskResult::Status::Cancelled ? tr("Stopped.") : tr("Reliability failed: %1").arg(r.message));
          Q_EMIT reliabilityFinished(false, r.message);
          return;
        }
        reliability_ = *out;
        const ob::FeatureReliability& f = *reliability_;
        std::vector<QString> kinds;
        for (auto k : f.kinds) kinds.push_back(QString::fromStdString(ob::descriptorName(k)));
        const QString name = QFileInfo(recording).fileName();
        showBars(tr("Descriptors the k-NN kept and dropped over %n object(s) of %1", nullptr, f.predictions).arg(name), kinds, f.kept,
                 f.dropped, f.meanReliability, f.predictions);
        shownSet_ = shownClassifier_ = -1;
        table_->clearSelection();
        // Where: per frame, how many of its objects dropped each descriptor (red by the share).
        confusion_->clear();
        confusion_->setRowCount(static_cast<int>(f.frames.size()));
        confusion_->setColumnCount(static_cast<int>(f.kinds.size()) + 1);
        QStringList columns{tr("objects")};
        for (const QString& k : kinds) columns << tr("%1 dropped").arg(k);
        confusion_->setHorizontalHeaderLabels(columns);
        QStringList rows;
        for (size_t i = 0; i < f.frames.size(); ++i) {
          const auto& fr = f.frames[i];
          rows << tr("frame %1").arg(fr.index);
          auto* objects = new QTableWidgetItem(QString::number(fr.objects));
          objects->setTextAlignment(Qt::AlignCenter);
          confusion_->setItem(static_cast<int>(i), 0, objects);
          for (size_t k = 0; k < fr.dropped.size(); ++k) {
            auto* item = new QTableWidgetItem(QString::number(fr.dropped[k]));
            item->setData(Qt::UserRole, fr.dropped[k]);
            item->setTextAlignment(Qt::AlignCenter);
            if (fr.objects > 0 && fr.dropped[k] > 0)
              item->setBackground(QColor::fromHsvF(0.0, std::min(1.0, static_cast<double>(fr.dropped[k]) / fr.objects), 1.0));
            confusion_->setItem(static_cast<int>(i), static_cast<int>(k) + 1, item);
          }
        }
        confusion_->setVerticalHeaderLabels(rows);
        fitColumns(confusion_);
        cellTitle_->setText(tr("Reliability over %1: %2 frame(s), %n object(s)", nullptr, f.predictions)
                                .arg(name)
                                .arg(static_cast<int>(f.frames.size())));
        QString text = cellTitle_->text();
        if (*learnt > 0)
          text += tr("; k-NN on %1 learnt from %n view(s) of the source", nullptr, *learnt).arg(QString::fromStdString(set.name));
        if (!f.note.empty()) text += QStringLiteral("; ") + QString::fromStdString(f.note);
        status_->setText(text);
        Q_EMIT reliabilityFinished(true, text);
      });
  return true;
}

}  // namespace tof::widgets
