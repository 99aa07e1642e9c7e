#include "widgets/objects/objects_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLineEdit>
#include <QPixmap>
#include <QKeyEvent>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <iterator>

namespace tof::widgets {
namespace {

using objects::ComponentMethod;
using objects::PlaneMethod;

QDoubleSpinBox* centimetres(QWidget* parent, const char* name, double lo, double hi, double step, const QString& tip) {
  auto* b = new QDoubleSpinBox(parent);
  b->setObjectName(name);
  b->setRange(lo, hi);
  b->setDecimals(1);
  b->setSingleStep(step);
  b->setSuffix(ObjectsPanel::tr(" cm"));
  b->setToolTip(tip);
  b->setKeyboardTracking(false);  // one recognition per value typed, not per digit
  return b;
}

}  // namespace

QColor objectColour(std::uint16_t classId, int objectId) {
  // Tableau 10: told apart at a glance, none of them the depth map's blues or the label overlay's greys.
  static const QColor palette[] = {{78, 121, 167}, {242, 142, 43}, {225, 87, 89}, {118, 183, 178}, {89, 161, 79},
                                   {237, 201, 72}, {176, 122, 161}, {255, 157, 167}, {156, 117, 95}, {186, 176, 172}};
  const int n = static_cast<int>(std::size(palette));
  const int k = classId > 0 ? (classId - 1) % n : (std::max(1, objectId) - 1) % n;
  return palette[k];
}

QString objectCaption(int objectId, const QString& className, double confidence) {
  if (className.isEmpty()) return ObjectsPanel::tr("object %1").arg(objectId);
  return QString("%1 %2 %").arg(className).arg(100 * confidence, 0, 'f', 0);
}

ObjectsPanel::ObjectsPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);

  auto* segmentation = new QGroupBox(tr("Segmentation"), this);
  auto* form = new QFormLayout(segmentation);
  components_ = new QComboBox(segmentation);
  components_->setObjectName("objectsComponents");
  components_->addItem(tr("Table plane grid (seed 001)"), static_cast<int>(ComponentMethod::PlaneGrid));
  components_->addItem(tr("Connected depth pixels"), static_cast<int>(ComponentMethod::OrganizedComponents));
  components_->addItem(tr("Closest point and tray (seed 002)"), static_cast<int>(ComponentMethod::ClosestPoint));
  components_->setToolTip(tr("How the points above the table become objects: connected cells of a grid on the table plane, "
                             "depth pixels whose 3D points are close, or the nearest depth with a tray distance behind it "
                             "(watershed on depth)"));
  form->addRow(tr("Objects by"), components_);
  plane_ = new QComboBox(segmentation);
  plane_->setObjectName("objectsPlane");
  plane_->addItem(tr("RANSAC"), static_cast<int>(PlaneMethod::Ransac));
  plane_->addItem(tr("3D randomized Hough (seed 001)"), static_cast<int>(PlaneMethod::Rhough));
  plane_->addItem(tr("PCL's RANSAC"), static_cast<int>(PlaneMethod::PclRansac));
  plane_->setToolTip(tr("How the table plane is found"));
  form->addRow(tr("Table plane"), plane_);
  bandMin_ = centimetres(segmentation, "objectsBandMin", 0.1, 20, 0.2, tr("Points lower than this above the table belong to it"));
  bandMax_ = centimetres(segmentation, "objectsBandMax", 1, 200, 1, tr("Points higher than this above the table are not objects on it"));
  auto* band = new QWidget(segmentation);
  auto* bandRow = new QHBoxLayout(band);
  bandRow->setContentsMargins(0, 0, 0, 0);
  bandRow->addWidget(bandMin_, 1);
  bandRow->addWidget(new QLabel(tr("to"), band));
  bandRow->addWidget(bandMax_, 1);
  form->addRow(tr("Height above table"), band);
  tray_ = centimetres(segmentation, "objectsTray", 1, 200, 1,
                      tr("Closest point: depths farther than this behind the nearest point are background"));
  form->addRow(tr("Tray distance"), tray_);
  toleranceLabel_ = new QLabel(tr("Cluster tolerance"), segmentation);
  tolerance_ = centimetres(segmentation, "objectsTolerance", 0.2, 20, 0.1,
                           tr("Points closer than this belong to one object: the table grid's cell, or the largest step "
                              "between neighbouring depth pixels"));
  form->addRow(toleranceLabel_, tolerance_);
  maxSize_ = centimetres(segmentation, "objectsMaxSize", 0, 500, 5,
                         tr("Larger things (the wall behind the table, a window sill) are not objects; 0: no limit"));
  maxSize_->setSpecialValueText(tr("no limit"));
  form->addRow(tr("Largest object"), maxSize_);
  minPoints_ = new QSpinBox(segmentation);
  minPoints_->setObjectName("objectsMinPoints");
  minPoints_->setRange(1, 100000);
  minPoints_->setSuffix(tr(" points"));
  minPoints_->setToolTip(tr("Smaller clusters are dropped as noise"));
  minPoints_->setKeyboardTracking(false);
  form->addRow(tr("Smallest object"), minPoints_);
  layout->addWidget(segmentation);

  auto* modelBox = new QGroupBox(tr("Object model"), this);
  auto* modelLayout = new QVBoxLayout(modelBox);
  model_ = new QLabel(modelBox);
  model_->setObjectName("objectsModel");
  model_->setWordWrap(true);
  modelLayout->addWidget(model_);
  auto* buttons = new QHBoxLayout;
  loadModel_ = new QPushButton(tr("Load Model..."), modelBox);
  loadModel_->setObjectName("objectsLoadModel");
  loadModel_->setToolTip(tr("A model from tofcli objects train: its classes name the objects found"));
  clearModel_ = new QPushButton(tr("Clear"), modelBox);
  clearModel_->setObjectName("objectsClearModel");
  buttons->addWidget(loadModel_);
  buttons->addWidget(clearModel_);
  saveModel_ = new QPushButton(tr("Save Model..."), modelBox);
  saveModel_->setObjectName("objectsSaveModel");
  saveModel_->setToolTip(tr("The model in use (loaded, or learnt from the views collected) as a file for tofcli objects predict and track"));
  buttons->addWidget(saveModel_);
  buttons->addStretch(1);
  modelLayout->addLayout(buttons);
  layout->addWidget(modelBox);

  table_ = new QTableWidget(0, 5, this);
  table_->setObjectName("objectsTable");
  table_->setHorizontalHeaderLabels({tr("#"), tr("Class"), tr("Confidence"), tr("Size"), tr("Points")});
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setSectionResizeMode(1, QHeaderView::Stretch);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setMinimumHeight(120);
  layout->addWidget(table_);
  summary_ = new QLabel(this);
  summary_->setObjectName("objectsSummary");
  summary_->setWordWrap(true);
  summary_->setMinimumHeight(2 * summary_->fontMetrics().lineSpacing());
  layout->addWidget(summary_);

  auto* trackBox = new QGroupBox(tr("Tracking"), this);
  auto* trackLayout = new QVBoxLayout(trackBox);
  auto* trackButtons = new QHBoxLayout;
  track_ = new QPushButton(tr("Track Recording"), trackBox);
  track_->setObjectName("objectsTrack");
  track_->setToolTip(tr("Follow every object found in the first frame through the whole recording (CamShift on colour and "
                        "depth), finding lost ones again by segmentation and the model"));
  exportTracks_ = new QPushButton(tr("Export Tracks..."), trackBox);
  exportTracks_->setObjectName("objectsExportTracks");
  exportTracks_->setToolTip(tr("Each track's box, class and 3D pose per frame as CSV or JSON"));
  trackButtons->addWidget(track_);
  trackButtons->addWidget(exportTracks_);
  trackButtons->addStretch(1);
  trackLayout->addLayout(trackButtons);
  showTracks_ = new QCheckBox(tr("Show the tracks on the views and the timeline"), trackBox);
  showTracks_->setObjectName("objectsShowTracks");
  showTracks_->setChecked(true);
  trackLayout->addWidget(showTracks_);
  tracking_ = new QLabel(trackBox);
  tracking_->setObjectName("objectsTracking");
  tracking_->setWordWrap(true);
  trackLayout->addWidget(tracking_);
  layout->addWidget(trackBox);

  auto* learnBox = new QGroupBox(tr("Learning"), this);
  auto* learnLayout = new QVBoxLayout(learnBox);
  auto* learnRow = new QHBoxLayout;
  learnClass_ = new QComboBox(learnBox);
  learnClass_->setObjectName("objectsLearnClass");
  learnClass_->setEditable(true);
  learnClass_->setInsertPolicy(QComboBox::NoInsert);
  learnClass_->lineEdit()->setPlaceholderText(tr("object name"));
  learnClass_->setToolTip(tr("What the object is called: a new name, or one the model knows"));
  learn_ = new QPushButton(tr("Learn"), learnBox);
  learn_->setObjectName("objectsLearn");
  learn_->setCheckable(true);
  learn_->setToolTip(tr("Click the object in the 2D view once; its views are then collected as you step through the frames "
                        "(following it, or by its motion when it is held up), and the model learns after each"));
  learnRow->addWidget(learnClass_, 1);
  learnRow->addWidget(learn_);
  learnLayout->addLayout(learnRow);
  learning_ = new QLabel(learnBox);
  learning_->setObjectName("objectsLearning");
  learning_->setWordWrap(true);
  learnLayout->addWidget(learning_);
  views_ = new QListWidget(learnBox);
  views_->setObjectName("objectsViews");
  views_->setViewMode(QListView::IconMode);
  views_->setIconSize(QSize(56, 56));
  views_->setResizeMode(QListView::Adjust);
  views_->setMovement(QListView::Static);
  views_->setMinimumHeight(80);
  views_->setMaximumHeight(150);
  views_->setSelectionMode(QAbstractItemView::SingleSelection);
  views_->setToolTip(tr("The views collected; select one and press Delete (or Reject) to leave it out"));
  learnLayout->addWidget(views_);
  reject_ = new QPushButton(tr("Reject View"), learnBox);
  reject_->setObjectName("objectsRejectView");
  learnLayout->addWidget(reject_, 0, Qt::AlignLeft);
  layout->addWidget(learnBox);
  layout->addStretch(1);
  setLearningText(tr("Name an object, press Learn and click it in the 2D view."));
  connect(learn_, &QPushButton::toggled, this, &ObjectsPanel::learnToggled);
  connect(saveModel_, &QPushButton::clicked, this, &ObjectsPanel::saveModelRequested);
  auto reject = [this] {
    if (views_->currentRow() >= 0) Q_EMIT rejectViewRequested(views_->currentRow());
  };
  connect(reject_, &QPushButton::clicked, this, reject);
  views_->installEventFilter(this);
  rejectOnDelete_ = reject;
  setTracking(tr("Not tracked yet."), false);
  connect(track_, &QPushButton::clicked, this, [this] {
    if (trackingBusy_)
      Q_EMIT cancelTrackingRequested();
    else
      Q_EMIT trackRequested();
  });
  connect(exportTracks_, &QPushButton::clicked, this, &ObjectsPanel::exportTracksRequested);
  connect(showTracks_, &QCheckBox::toggled, this, &ObjectsPanel::showTracksChanged);

  setSettings(objects::SegmentationSettings{});
  setModel({}, {});
  for (QComboBox* c : {components_, plane_})
    connect(c, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
      updateEnabled();
      Q_EMIT settingsChanged();
    });
  // The tolerance box edits the grid's cell or the neighbour distance, whichever method is
  // chosen; the other keeps its value for when its method is chosen again.
  connect(tolerance_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this](double cm) {
    if (static_cast<ComponentMethod>(components_->currentData().toInt()) == ComponentMethod::OrganizedComponents)
      base_.neighbourDistance = cm / 100.0;
    else
      base_.cellSize = cm / 100.0;
  });
  for (QDoubleSpinBox* b : {bandMin_, bandMax_, tray_, tolerance_, maxSize_})
    connect(b, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &ObjectsPanel::settingsChanged);
  connect(minPoints_, qOverload<int>(&QSpinBox::valueChanged), this, &ObjectsPanel::settingsChanged);
  connect(loadModel_, &QPushButton::clicked, this, &ObjectsPanel::loadModelRequested);
  connect(clearModel_, &QPushButton::clicked, this, &ObjectsPanel::clearModelRequested);
}

objects::SegmentationSettings ObjectsPanel::settings() const {
  objects::SegmentationSettings s = base_;
  s.components = static_cast<ComponentMethod>(components_->currentData().toInt());
  s.plane = static_cast<PlaneMethod>(plane_->currentData().toInt());
  s.bandMin = bandMin_->value() / 100.0;
  s.bandMax = std::max(bandMax_->value(), bandMin_->value() + 0.1) / 100.0;
  s.trayDistance = tray_->value() / 100.0;
  if (s.components == ComponentMethod::OrganizedComponents)
    s.neighbourDistance = tolerance_->value() / 100.0;
  else
    s.cellSize = tolerance_->value() / 100.0;
  s.maxObjectSize = maxSize_->value() / 100.0;
  s.minPoints = minPoints_->value();
  return s;
}

void ObjectsPanel::setSettings(const objects::SegmentationSettings& s) {
  base_ = s;
  const QSignalBlocker b1(components_), b2(plane_), b3(bandMin_), b4(bandMax_), b5(tray_), b6(tolerance_), b7(maxSize_), b8(minPoints_);
  components_->setCurrentIndex(components_->findData(static_cast<int>(s.components)));
  plane_->setCurrentIndex(plane_->findData(static_cast<int>(s.plane)));
  bandMin_->setValue(100 * s.bandMin);
  bandMax_->setValue(100 * s.bandMax);
  tray_->setValue(100 * s.trayDistance);
  tolerance_->setValue(100 * (s.components == ComponentMethod::OrganizedComponents ? s.neighbourDistance : s.cellSize));
  maxSize_->setValue(100 * s.maxObjectSize);
  minPoints_->setValue(s.minPoints);
  updateEnabled();
}

void ObjectsPanel::updateEnabled() {
  const auto method = static_cast<ComponentMethod>(components_->currentData().toInt());
  const bool closest = method == ComponentMethod::ClosestPoint;
  // The closest-point method needs no table plane, and the plane methods no tray.
  plane_->setEnabled(!closest);
  bandMin_->setEnabled(!closest);
  bandMax_->setEnabled(!closest);
  tray_->setEnabled(closest);
  tolerance_->setEnabled(!closest);
  toleranceLabel_->setEnabled(!closest);
  const QSignalBlocker block(tolerance_);
  tolerance_->setValue(100 * (method == ComponentMethod::OrganizedComponents ? base_.neighbourDistance : base_.cellSize));
}

void ObjectsPanel::setModel(const QString& name, const QString& description) {
  model_->setText(name.isEmpty() ? tr("No model: the objects are found, not named. Load one made by tofcli objects train.")
                                 : QString("<b>%1</b><br>%2").arg(name.toHtmlEscaped(), description.toHtmlEscaped()));
  clearModel_->setEnabled(!name.isEmpty());
}

void ObjectsPanel::showObjects(const std::vector<Row>& rows, const QString& summary) {
  table_->setRowCount(static_cast<int>(rows.size()));
  for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
    const Row& o = rows[static_cast<size_t>(r)];
    auto* id = new QTableWidgetItem(QString::number(o.id));
    id->setData(Qt::DecorationRole, o.colour);
    QString name = o.className.isEmpty() ? tr("object") : o.className;
    QStringList notes;
    if (o.merged) notes << tr("maybe several touching");
    if (o.touchesBorder) notes << tr("cut by the image border");
    auto* cls = new QTableWidgetItem(notes.isEmpty() ? name : QString("%1 (%2)").arg(name, notes.join(", ")));
    if (!notes.isEmpty()) cls->setToolTip(notes.join("\n"));
    auto* conf = new QTableWidgetItem(o.className.isEmpty() ? QString() : QString("%1 %").arg(100 * o.confidence, 0, 'f', 0));
    auto* size = new QTableWidgetItem(tr("%1 cm").arg(100 * o.sizeMetres, 0, 'f', 1));
    auto* points = new QTableWidgetItem(QString::number(o.points));
    for (QTableWidgetItem* i : {id, conf, size, points}) i->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    table_->setItem(r, 0, id);
    table_->setItem(r, 1, cls);
    table_->setItem(r, 2, conf);
    table_->setItem(r, 3, size);
    table_->setItem(r, 4, points);
  }
  lastSummary_ = summary;
  summary_->setText(summary);
}

void ObjectsPanel::showMessage(const QString& text) {
  table_->setRowCount(0);
  lastSummary_ = text;
  summary_->setText(text);
}

void ObjectsPanel::setBusy(bool busy) { summary_->setText(busy ? tr("Finding objects...") : lastSummary_); }

void ObjectsPanel::setTracking(const QString& text, bool haveTracks) {
  tracking_->setText(text);
  exportTracks_->setEnabled(haveTracks);
  showTracks_->setEnabled(haveTracks);
}

void ObjectsPanel::setTrackingBusy(bool busy) {
  trackingBusy_ = busy;
  track_->setText(busy ? tr("Stop Tracking") : tr("Track Recording"));
}

bool ObjectsPanel::showTracks() const { return showTracks_->isChecked() && showTracks_->isEnabled(); }

QString ObjectsPanel::trackingText() const { return tracking_->text(); }

QString ObjectsPanel::learnClass() const { return learnClass_->currentText().trimmed(); }

void ObjectsPanel::setKnownClasses(const QStringList& known) {
  const QString typed = learnClass_->currentText();
  const QSignalBlocker block(learnClass_);
  learnClass_->clear();
  learnClass_->addItems(known);
  learnClass_->setEditText(typed);
}

bool ObjectsPanel::isLearning() const { return learn_->isChecked(); }

void ObjectsPanel::setLearning(bool on) {
  const QSignalBlocker block(learn_);
  learn_->setChecked(on);
}

void ObjectsPanel::setLearningText(const QString& text) { learning_->setText(text); }

QString ObjectsPanel::learningText() const { return learning_->text(); }

void ObjectsPanel::setViews(const QVector<QImage>& thumbnails, const QStringList& tips) {
  views_->clear();
  for (int i = 0; i < thumbnails.size(); ++i) {
    auto* item = new QListWidgetItem(QIcon(QPixmap::fromImage(thumbnails[i])), QString::number(i + 1), views_);
    if (i < tips.size()) item->setToolTip(tips[i]);
  }
  if (views_->count() > 0) views_->scrollToBottom();
  reject_->setEnabled(views_->count() > 0);
}

int ObjectsPanel::viewCount() const { return views_->count(); }

bool ObjectsPanel::eventFilter(QObject* watched, QEvent* event) {
  if (watched == views_ && event->type() == QEvent::KeyPress) {
    const auto* k = static_cast<QKeyEvent*>(event);
    if (k->key() == Qt::Key_Delete || k->key() == Qt::Key_Backspace) {
      rejectOnDelete_();
      return true;
    }
  }
  return QWidget::eventFilter(watched, event);
}

int ObjectsPanel::rowCount() const { return table_->rowCount(); }

QString ObjectsPanel::summary() const { return summary_->text(); }

}  // namespace tof::widgets
