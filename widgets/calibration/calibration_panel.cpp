#include "widgets/calibration/calibration_panel.h"

#include <QBarCategoryAxis>
#include <QBarSet>
#include <QChart>
#include <QChartView>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QSpinBox>
#include <QSplitter>
#include <QStackedBarSeries>
#include <QTableWidget>
#include <QValueAxis>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <opencv2/imgproc.hpp>

#include "core/calib/calibration.h"
#include "core/camera/rig.h"
#include "core/calib/depth_check.h"
#include "core/calib/image_sets.h"
#include "core/error/errors.h"
#include "core/imaging/colour_map.h"
#include "core/io/image_io.h"
#include "core/io/recording.h"
#include "widgets/common/chart_reset.h"
#include "widgets/common/core_error_text.h"
#include "widgets/common/image_convert.h"
#include "widgets/common/scrolling.h"
#include "widgets/common/task_runner.h"
#include "widgets/views/frame_image_view.h"
#include "widgets/views/point_cloud_view.h"

namespace tof::widgets {
namespace {

/// The parameter table, whose preferred height shows all its rows (at least the nine of the
/// five-coefficient model): the dock opens tall enough for them where the window has room.
class ParameterTable : public QTableWidget {
 public:
  using QTableWidget::QTableWidget;
  QSize sizeHint() const override {
    QSize size = QTableWidget::sizeHint();
    const int rows = std::max(rowCount(), 9);
    size.setHeight(horizontalHeader()->sizeHint().height() + rows * verticalHeader()->defaultSectionSize() + 2 * frameWidth());
    return size;
  }
};

const calib::IntrinsicsResult& cameraResult(const calib::RigCalibration& r, int camera) {
  return camera == 0 ? r.tof : r.colour[static_cast<size_t>(camera - 1)];
}

const CameraModel& finalCamera(const calib::RigCalibration& r, int camera) {
  return camera == 0 ? r.rig.tof : r.rig.colour[static_cast<size_t>(camera - 1)].camera;
}

}  // namespace

CalibrationPanel::CalibrationPanel(QWidget* parent) : QWidget(parent), tasks_(new TaskRunner(this)) {
  auto* settings = new QGroupBox(tr("Board and model"), this);
  cols_ = new QSpinBox(settings);
  cols_->setObjectName("boardColumns");
  rows_ = new QSpinBox(settings);
  rows_->setObjectName("boardRows");
  cols_->setRange(2, 40);
  rows_->setRange(2, 40);
  cols_->setValue(9);
  rows_->setValue(6);
  cols_->setToolTip(tr("Inner corners along a row of the board"));
  rows_->setToolTip(tr("Inner corners along a column of the board"));
  square_ = new QDoubleSpinBox(settings);
  square_->setObjectName("squareSize");
  square_->setRange(1, 500);
  square_->setValue(40);
  square_->setSuffix(tr(" mm"));
  model_ = new QComboBox(settings);
  model_->addItem(tr("5 coefficients (k1 k2 p1 p2 k3)"));
  model_->addItem(tr("Rational (8 coefficients)"));
  fixPrincipal_ = new QCheckBox(tr("Fix principal point at the image centre"), settings);
  fixAspect_ = new QCheckBox(tr("Fix aspect ratio (fx = fy)"), settings);
  auto* form = new QFormLayout(settings);
  form->addRow(tr("Inner corners"), [&] {
    auto* w = new QWidget(settings);
    auto* h = new QHBoxLayout(w);
    h->setContentsMargins(0, 0, 0, 0);
    h->addWidget(cols_);
    h->addWidget(new QLabel(QStringLiteral("\u00d7"), w));
    h->addWidget(rows_);
    return w;
  }());
  form->addRow(tr("Square"), square_);
  form->addRow(tr("Distortion"), model_);
  form->addRow(fixPrincipal_);
  form->addRow(fixAspect_);
  runButton_ = new QPushButton(tr("Find Boards and Calibrate"), this);
  runButton_->setObjectName("findBoardsButton");
  imagesButton_ = new QPushButton(tr("Calibrate from Images..."), this);
  imagesButton_->setToolTip(tr("Calibrate one camera, or a stereo pair, from image files (select both cameras' files, "
                               "e.g. left*.jpg and right*.jpg, to calibrate the pair)"));
  saveButton_ = new QPushButton(tr("Save Rig..."), this);
  saveButton_->setEnabled(false);
  applyButton_ = new QPushButton(tr("Use for the Project's Recordings"), this);
  applyButton_->setObjectName("applyRig");
  applyButton_->setEnabled(false);
  applyButton_->setToolTip(tr("Replace the calibration of every recording of this rig in the project (same camera sizes) with "
                              "this one; each recording keeps its previous calibration as calibration.previous.json"));
  depthButton_ = new QPushButton(tr("Check ToF Depth"), this);
  depthButton_->setEnabled(false);
  depthButton_->setToolTip(tr("Compare the ToF depths on the boards with the planes the colour camera sees, and fit a correction"));
  exportButton_ = new QPushButton(tr("Export OpenCV and ROS YAML..."), this);
  exportButton_->setEnabled(false);
  exportButton_->setToolTip(tr("One OpenCV FileStorage file and one ROS camera_info file per camera"));
  cancelButton_ = new QPushButton(tr("Cancel"), this);
  cancelButton_->setEnabled(false);
  cancelButton_->setToolTip(tr("Stop the running step; the last result stays"));
  status_ = new QLabel(tr("Choose a checkerboard recording."), this);
  status_->setObjectName("calibrationStatus");
  status_->setWordWrap(true);
  status_->setAlignment(Qt::AlignLeft | Qt::AlignTop);  // right under the buttons, however tall the column
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);

  camera_ = new QComboBox(this);
  camera_->setToolTip(tr("Camera whose results are shown"));
  table_ = new ParameterTable(0, 3, this);
  table_->setHorizontalHeaderLabels({tr("Parameter"), tr("Value"), tr("\u00b1 1 sigma")});
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->verticalHeader()->hide();
  table_->verticalHeader()->setDefaultSectionSize(fontMetrics().height() + 8);  // compact: all nine rows in view
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  auto* coverageBox = new QGroupBox(tr("Coverage"), this);
  auto* coverageLayout = new QFormLayout(coverageBox);
  const QString names[4] = {tr("X"), tr("Y"), tr("Size"), tr("Skew")};
  for (int i = 0; i < 4; ++i) {
    coverage_[i] = new QProgressBar(coverageBox);
    coverage_[i]->setRange(0, 100);
    coverageLayout->addRow(names[i], coverage_[i]);
  }
  coverageBox->setToolTip(tr("How much of each range the views span (as ROS camera_calibration shows it)"));

  chart_ = new QChartView(new QChart(), this);
  chart_->setRenderHint(QPainter::Antialiasing);
  chart_->setMinimumHeight(180);
  chart_->chart()->setMargins(QMargins(4, 2, 4, 2));  // the bars keep their room in a short dock
  // A short title (a long one is elided in a narrow chart or a longer language); how to use
  // the bars is the line under the chart, which wraps.
  chart_->chart()->setTitle(tr("Reprojection error per view"));
  chart_->chart()->legend()->setAlignment(Qt::AlignBottom);
  image_ = new FrameImageView(this);
  image_->setMinimumSize(260, 110);
  rig3d_ = new PointCloudView(this);
  rig3d_->setMinimumSize(260, 110);
  rig3d_->setToolTip(tr("The cameras (ToF orange, colour blue and green) and the board in every view; the shown view in yellow"));

  // The controls scroll when the dock is short (a laptop screen); the chart and the two views
  // beside them shrink instead (the rig view is a GL widget, which must not be scrolled).
  auto* controls = new QWidget;
  auto* left = new QVBoxLayout(controls);
  left->setContentsMargins(0, 0, 0, 0);
  left->addWidget(settings);
  // The buttons two to a row, each pair one step (calibrate two ways; check or stop; save the rig
  // or export it), so that at 1400x860 the summary under them is in view without scrolling.
  // Rows of their own, not a grid: a column of the column as wide as its widest button would
  // widen the panel's minimum.
  const auto row = [&](std::initializer_list<QPushButton*> buttons) {
    auto* h = new QHBoxLayout;
    for (QPushButton* b : buttons) h->addWidget(b, 1);
    left->addLayout(h);
  };
  row({runButton_, imagesButton_});
  row({depthButton_, cancelButton_});
  row({saveButton_, exportButton_});
  row({applyButton_});
  left->addWidget(status_, 1);
  auto* middle = new QVBoxLayout;
  middle->addWidget(camera_);
  middle->addWidget(table_, 1);
  middle->addWidget(coverageBox);
  auto* right = new QVBoxLayout;
  right->addWidget(chart_, 1);
  auto* chartHint = new QLabel(tr("Click a bar to reject the view, or to restore a rejected one."), this);
  chartHint->setObjectName("chartHint");
  chartHint->setWordWrap(true);
  chartHint->setEnabled(false);  // drawn greyed: a hint, not a value
  right->addWidget(chartHint);
  auto* pictures = new QHBoxLayout;
  pictures->addWidget(image_, 1);
  pictures->addWidget(rig3d_, 1);
  right->addLayout(pictures, 1);
  auto* layout = new QHBoxLayout(this);
  layout->addWidget(scrolling(controls, "calibrationControls", 120, this), 2);
  layout->addLayout(middle, 2);
  layout->addLayout(right, 3);

  connect(runButton_, &QPushButton::clicked, this, &CalibrationPanel::run);
  connect(imagesButton_, &QPushButton::clicked, this, [this] {
    const QStringList files = QFileDialog::getOpenFileNames(this, tr("Checkerboard images"), QString(),
                                                            tr("Images (*.png *.jpg *.jpeg *.tif *.tiff *.bmp *.pgm)"));
    if (files.isEmpty()) return;
    const auto cameras = splitByCamera(files);
    setImages(cameras[0], cameras.size() > 1 ? cameras[1] : QStringList());
    run();
  });
  connect(cancelButton_, &QPushButton::clicked, tasks_, &TaskRunner::cancel);
  connect(depthButton_, &QPushButton::clicked, this, &CalibrationPanel::checkDepth);
  connect(exportButton_, &QPushButton::clicked, this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Export Camera YAML Files"));
    if (!dir.isEmpty()) exportYaml(dir);
  });
  connect(tasks_, &TaskRunner::started, this, [this] { cancelButton_->setEnabled(true); });
  connect(tasks_, &TaskRunner::finished, this, [this] { cancelButton_->setEnabled(false); });
  connect(applyButton_, &QPushButton::clicked, this, [this] {
    Rig rig;
    if (calibratedRig(rig)) Q_EMIT applyRigRequested(rig);
  });
  connect(saveButton_, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Save Calibrated Rig"), "rig.json", tr("Rig calibration (*.json)"));
    if (!f.isEmpty()) saveRig(f);
  });
  connect(camera_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { refresh(); });
  connect(tasks_, &TaskRunner::progress, this, [this](long done, long total, const QString& what) {
    status_->setText(QString("%1 (%2 / %3)").arg(what).arg(done).arg(total));
  });
}

CalibrationPanel::~CalibrationPanel() = default;

void CalibrationPanel::setRecording(const QString& folder) {
  recording_ = folder;
  images_.clear();
  reader_.reset();
  detections_.reset();
  result_.reset();
  rejected_.clear();
  status_->setText(tr("Recording: %1").arg(folder));
  saveButton_->setEnabled(false);
  applyButton_->setEnabled(false);
}

void CalibrationPanel::setImages(const QStringList& camera1, const QStringList& camera2) {
  recording_.clear();
  reader_.reset();
  images_.clear();
  for (const QStringList* list : {&camera1, &camera2}) {
    if (list->isEmpty()) continue;
    std::vector<std::string> files;
    for (const QString& f : *list) files.push_back(f.toStdString());
    images_.push_back(std::move(files));
  }
  detections_.reset();
  result_.reset();
  rejected_.clear();
  status_->setText(camera2.isEmpty() ? tr("%n image(s) of one camera", nullptr, static_cast<int>(camera1.size()))
                                     : tr("%n view(s) of a stereo pair", nullptr, static_cast<int>(camera1.size())));
  saveButton_->setEnabled(false);
  applyButton_->setEnabled(false);
}

std::vector<QStringList> CalibrationPanel::splitByCamera(const QStringList& files) {
  std::vector<std::string> paths;
  for (const QString& f : files) paths.push_back(f.toStdString());
  std::vector<QStringList> cameras;
  for (const auto& camera : calib::splitImagesByCamera(paths)) {
    QStringList list;
    for (const std::string& f : camera) list << QString::fromStdString(f);
    cameras.push_back(list);
  }
  return cameras;
}

int CalibrationPanel::shownCamera() const { return std::max(0, camera_->currentIndex()); }
void CalibrationPanel::showCamera(int camera) { camera_->setCurrentIndex(camera); }

void CalibrationPanel::run() {
  if (recording_.isEmpty() && images_.empty()) {
    Q_EMIT calibrated(false, tr("No checkerboard recording or images chosen."));
    return;
  }
  const calib::CheckerboardSpec spec{cols_->value(), rows_->value(), square_->value() / 1000.0};
  const std::string folder = recording_.toStdString();
  const auto images = images_;
  auto detections = std::make_shared<calib::RigDetections>();
  runButton_->setEnabled(false);
  tasks_->run(
      tr("Finding the board"),
      [detections, folder, images, spec](const JobControl& job) {
        *detections = images.empty() ? calib::detectBoards(folder, spec, job) : calib::detectBoardsInImages(images, spec, job);
      },
      [this, detections] {
        detections_ = detections;
        rejected_.assign(detections_->cameras.size(), std::vector<bool>(detections_->viewNames.size(), false));
        camera_->blockSignals(true);
        camera_->clear();
        camera_->addItem(QString::fromStdString(detections_->rig.tof.name()));
        for (const auto& c : detections_->rig.colour) camera_->addItem(QString::fromStdString(c.camera.name()));
        camera_->blockSignals(false);
        calibrate();
      },
      [this](const QString& error) {
        runButton_->setEnabled(true);
        status_->setText(error);
        Q_EMIT calibrated(false, error);
      });
}

void CalibrationPanel::calibrate() {
  if (!detections_) return;
  calib::IntrinsicsOptions opt;
  opt.model = model_->currentIndex() == 1 ? calib::DistortionModel::Rational : calib::DistortionModel::FiveCoefficient;
  opt.fixPrincipalPoint = fixPrincipal_->isChecked();
  opt.fixAspectRatio = fixAspect_->isChecked();
  const calib::CheckerboardSpec spec{cols_->value(), rows_->value(), square_->value() / 1000.0};
  auto detections = detections_;
  auto rejected = rejected_;
  auto result = std::make_shared<calib::RigCalibration>();
  runButton_->setEnabled(false);
  tasks_->run(
      tr("Calibrating"),
      [detections, spec, opt, rejected, result](const JobControl& job) {
        *result = calib::calibrateFromDetections(*detections, spec, opt, rejected, job);
      },
      [this, result] {
        result_ = std::make_unique<calib::RigCalibration>(*result);
        runButton_->setEnabled(true);
        saveButton_->setEnabled(true);
        applyButton_->setEnabled(images_.empty());  // a rig from image files is not a ToF rig's
        exportButton_->setEnabled(true);
        depthButton_->setEnabled(!result_->rig.colour.empty() && images_.empty());  // images carry no ToF depth
        depthCheck_.reset();  // belongs to the previous calibration
        status_->setText(summary());
        refresh();
        Q_EMIT calibrated(true, {});
      },
      [this](const QString& error) {
        // The previous result stays as it was.
        runButton_->setEnabled(true);
        status_->setText(error);
        Q_EMIT calibrated(false, error);
      });
}

void CalibrationPanel::toggleView(int camera, int view) {
  if (!detections_ || camera < 0 || camera >= static_cast<int>(rejected_.size()) || view < 0 ||
      view >= static_cast<int>(rejected_[static_cast<size_t>(camera)].size()))
    return;
  if (tasks_->isBusy()) {
    status_->setText(tr("Still calibrating; click again when it has finished."));
    return;
  }
  auto&& flag = rejected_[static_cast<size_t>(camera)][static_cast<size_t>(view)];
  flag = !flag;
  view_ = view;
  calibrate();
}

QString CalibrationPanel::summary() const {
  if (!result_) return {};
  QString s;
  for (int c = 0; c < static_cast<int>(rejected_.size()); ++c) {
    const auto& r = cameraResult(*result_, c);
    int used = 0;
    for (const auto& v : r.views) used += v.used;
    s += tr("%1: RMS %2 px from %3 views\n").arg(QString::fromStdString(finalCamera(*result_, c).name())).arg(r.rmsError, 0, 'f', 3).arg(used);
  }
  for (size_t c = 0; c < result_->rig.colour.size(); ++c) {
    const Eigen::Vector3d centre = result_->rig.colour[c].colourFromTof.inverse().translation() * 1000;
    // Image mode: the reference is the first list's camera ("left"), not a ToF camera.
    const QString reference = images_.empty() ? tr("the ToF camera") : QString::fromStdString(result_->rig.tof.name());
    s += tr("%1 sits at (%2, %3, %4) mm from %5\n")
             .arg(QString::fromStdString(result_->rig.colour[c].camera.name()))
             .arg(centre.x(), 0, 'f', 1)
             .arg(centre.y(), 0, 'f', 1)
             .arg(centre.z(), 0, 'f', 1)
             .arg(reference);
  }
  if (result_->jointRmsError > 0) s += tr("Joint refinement: RMS %1 px").arg(result_->jointRmsError, 0, 'f', 3);
  return s;
}

void CalibrationPanel::refresh() {
  if (!result_) return;
  const int c = shownCamera();
  const auto& r = cameraResult(*result_, c);
  const CameraModel& cam = finalCamera(*result_, c);
  // Parameters of the final (jointly refined) rig, with the one-camera uncertainties.
  const auto& k = cam.intrinsics();
  const auto& d = cam.distortion().coeffs;
  const QStringList names = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6"};
  const double values[12] = {k.fx, k.fy, k.cx, k.cy, d[0], d[1], d[2], d[3], d[4], d[5], d[6], d[7]};
  const int n = cam.distortion().isRational() ? 12 : 9;
  table_->setRowCount(n);
  for (int i = 0; i < n; ++i) {
    table_->setItem(i, 0, new QTableWidgetItem(names[i]));
    table_->setItem(i, 1, new QTableWidgetItem(QString::number(values[i], 'g', 7)));
    const double sd = i < static_cast<int>(r.stdDeviations.size()) ? r.stdDeviations[static_cast<size_t>(i)] : NAN;
    table_->setItem(i, 2, new QTableWidgetItem(std::isfinite(sd) ? QString::number(sd, 'g', 3) : QString("-")));
  }
  for (int col : {0, 1}) table_->resizeColumnToContents(col);  // the full value, however long
  const double cov[4] = {r.coverage.x, r.coverage.y, r.coverage.size, r.coverage.skew};
  for (int i = 0; i < 4; ++i) coverage_[i]->setValue(static_cast<int>(std::lround(100 * cov[i])));

  // Per-view errors: used views blue, flagged outliers red, views the user rejected grey.
  QChart* chart = chart_->chart();
  clearChart(chart);
  series_ = new QStackedBarSeries(chart);
  auto* used = new QBarSet(tr("used"));
  auto* outlier = new QBarSet(tr("outlier"));
  auto* rejected = new QBarSet(tr("rejected"));
  used->setColor(QColor(60, 120, 220));
  outlier->setColor(QColor(220, 50, 50));
  rejected->setColor(QColor(160, 160, 160));
  QStringList categories;
  for (size_t v = 0; v < r.views.size(); ++v) {
    const auto& view = r.views[v];
    const bool userRejected = rejected_[static_cast<size_t>(c)][v];
    const double e = view.rmsError;
    *used << (view.used && !view.outlier ? e : 0);
    *outlier << (view.outlier ? std::max(e, 0.02) : 0);
    *rejected << (userRejected ? 0.05 : 0);  // a stub so the bar can be clicked to restore it
    categories << QString::number(v);
  }
  series_->append(used);
  series_->append(outlier);
  series_->append(rejected);
  chart->addSeries(series_);
  auto* x = new QBarCategoryAxis(chart);
  x->append(categories);
  auto* y = new QValueAxis(chart);
  y->setTitleText(tr("RMS (px)"));  // short: the chart may be 180 px high; its title says what is plotted
  chart->addAxis(x, Qt::AlignBottom);
  chart->addAxis(y, Qt::AlignLeft);
  series_->attachAxis(x);
  series_->attachAxis(y);
  for (QBarSet* set : series_->barSets())
    connect(set, &QBarSet::clicked, this, [this](int index) { toggleView(shownCamera(), index); });
  showView(view_ >= 0 ? view_ : 0);
}

void CalibrationPanel::drawRig() {
  if (!result_) return;
  std::vector<cv::Vec3f> from, to;
  std::vector<cv::Vec3b> colour;
  auto add = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, cv::Vec3b c) {
    from.emplace_back(static_cast<float>(a.x()), static_cast<float>(a.y()), static_cast<float>(a.z()));
    to.emplace_back(static_cast<float>(b.x()), static_cast<float>(b.y()), static_cast<float>(b.z()));
    colour.push_back(c);
  };
  // Each camera as a frustum 10 cm deep, in the ToF frame.
  auto frustum = [&](const CameraModel& cam, const Eigen::Isometry3d& tofFromCamera, cv::Vec3b c) {
    const Eigen::Vector3d o = tofFromCamera.translation();
    std::vector<Eigen::Vector3d> corners;
    for (const auto& px : {Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(cam.width() - 0.5, -0.5),
                           Eigen::Vector2d(cam.width() - 0.5, cam.height() - 0.5), Eigen::Vector2d(-0.5, cam.height() - 0.5)})
      corners.push_back(tofFromCamera * (cam.ray(px) * 0.1));
    for (size_t i = 0; i < 4; ++i) {
      add(o, corners[i], c);
      add(corners[i], corners[(i + 1) % 4], c);
    }
  };
  frustum(result_->rig.tof, Eigen::Isometry3d::Identity(), cv::Vec3b(0, 140, 255));
  const cv::Vec3b colours[2] = {cv::Vec3b(255, 160, 40), cv::Vec3b(80, 220, 80)};
  for (size_t c = 0; c < result_->rig.colour.size(); ++c)
    frustum(result_->rig.colour[c].camera, result_->rig.colour[c].colourFromTof.inverse(), colours[c % 2]);
  // The board of every view, from the ToF camera's pose estimate or else a colour camera's.
  const int cols = cols_->value(), rows = rows_->value();
  const double sq = square_->value() / 1000.0;
  for (size_t v = 0; v < result_->tof.views.size(); ++v) {
    const Eigen::Isometry3d* pose = nullptr;
    Eigen::Isometry3d fromColour;
    if (result_->tof.views[v].used) {
      pose = &result_->tof.views[v].cameraFromBoard;
    } else {
      for (size_t c = 0; c < result_->colour.size() && !pose; ++c)
        if (result_->colour[c].views[v].used) {
          fromColour = result_->rig.colour[c].colourFromTof.inverse() * result_->colour[c].views[v].cameraFromBoard;
          pose = &fromColour;
        }
    }
    if (!pose) continue;
    const cv::Vec3b c = static_cast<int>(v) == view_ ? cv::Vec3b(0, 230, 255) : cv::Vec3b(170, 170, 170);
    const Eigen::Vector3d q[4] = {*pose * Eigen::Vector3d(0, 0, 0), *pose * Eigen::Vector3d((cols - 1) * sq, 0, 0),
                                  *pose * Eigen::Vector3d((cols - 1) * sq, (rows - 1) * sq, 0), *pose * Eigen::Vector3d(0, (rows - 1) * sq, 0)};
    for (int i = 0; i < 4; ++i) add(q[i], q[(i + 1) % 4], c);
    add(q[0], q[2], c);  // a diagonal, so tilt reads at a glance
  }
  const bool first = !rigShown_;
  rig3d_->setLines(from, to, colour);
  if (first) {
    rig3d_->resetCamera();
    rig3d_->orbit(-35, 30);  // from above and to the side, so depth reads
    rig3d_->fitAll();
    rigShown_ = true;
  }
}

QPoint CalibrationPanel::barPosition(int view) const {
  if (!series_ || !result_) return {};
  const auto& r = cameraResult(*result_, shownCamera());
  const double e = view < static_cast<int>(r.views.size()) ? std::max(r.views[static_cast<size_t>(view)].rmsError, 0.05) : 0.05;
  const QPointF inChart = chart_->chart()->mapToPosition(QPointF(view, 0.5 * e), series_);
  return chart_->mapFromScene(chart_->chart()->mapToScene(inChart));
}

void CalibrationPanel::showView(int view) {
  if (!result_ || (recording_.isEmpty() && images_.empty())) return;
  view_ = view;
  drawRig();
  const int c = shownCamera();
  const auto& dets = c == 0 ? result_->tofDetections : result_->colourDetections[static_cast<size_t>(c - 1)];
  if (view < 0 || view >= static_cast<int>(dets.size())) return;
  try {
    cv::Mat picture;
    if (!images_.empty()) {
      const cv::Mat img = io::readImageChecked(images_[static_cast<size_t>(c)][static_cast<size_t>(view)], {0, 0, -1, "calibration"});
      picture = img.depth() == CV_16U ? imaging::renderGrey(img, imaging::percentileWindow(img)) : img;
      if (picture.channels() == 1) cv::cvtColor(picture, picture, cv::COLOR_GRAY2BGR);
    } else {
      if (!reader_) reader_ = std::make_unique<io::RecordingReader>(recording_.toStdString());  // index read once
      const io::Frame f = reader_->readFrame(view);
      picture = c == 0 ? imaging::renderGrey(f.amplitude, imaging::percentileWindow(f.amplitude)) : f.colour[static_cast<size_t>(c - 1)];
    }
    QImage img = toQImage(picture).convertToFormat(QImage::Format_RGB32);
    // Detected corners, first one larger, rows joined, as OpenCV draws them.
    const auto& det = dets[static_cast<size_t>(view)];
    QPainter p(&img);
    p.setRenderHint(QPainter::Antialiasing);
    const double s = std::max(1.0, img.width() / 300.0);
    for (size_t i = 0; i < det.corners.size(); ++i) {
      const QPointF q(det.corners[i].x + 0.5, det.corners[i].y + 0.5);
      p.setPen(QPen(QColor::fromHsv(static_cast<int>(300 * i / det.corners.size()), 255, 255), 1.2 * s));
      if (i > 0 && i % static_cast<size_t>(cols_->value()) != 0)
        p.drawLine(QPointF(det.corners[i - 1].x + 0.5, det.corners[i - 1].y + 0.5), q);
      p.drawEllipse(q, (i == 0 ? 4 : 2) * s, (i == 0 ? 4 : 2) * s);
    }
    if (!det.found) {
      p.setPen(QColor(255, 80, 80));
      p.drawText(img.rect().adjusted(4, 4, -4, -4), Qt::AlignTop | Qt::TextWordWrap,
                 det.failureText.empty() ? QString::fromStdString(det.failure) : coreText(det.failureText));
    }
    image_->setImage(img);
    image_->setToolTip(tr("View %1").arg(view));
  } catch (const Error& e) {
    status_->setText(coreErrorText(e));
  }
}

void CalibrationPanel::checkDepth() {
  if (!result_ || result_->rig.colour.empty() || tasks_->isBusy()) return;
  const calib::CheckerboardSpec spec{cols_->value(), rows_->value(), square_->value() / 1000.0};
  const std::string folder = recording_.toStdString();
  const Rig rig = result_->rig;
  auto check = std::make_shared<calib::DepthCheckResult>();
  tasks_->run(
      tr("Checking ToF depth"), [folder, rig, spec, check](const JobControl& job) { *check = calib::checkToFDepth(folder, rig, spec, 2, 0, job); },
      [this, check] {
        depthCheck_ = std::make_unique<calib::DepthCheckResult>(*check);
        QString text = tr("ToF depth on the boards (%1 views): mean %2 mm, RMS %3 mm; with the fitted correction %4 mm, RMS %5 mm\n")
                           .arg(check->views)
                           .arg(1000 * check->meanBefore, 0, 'f', 1)
                           .arg(1000 * check->rmsBefore, 0, 'f', 1)
                           .arg(1000 * check->meanAfter, 0, 'f', 1)
                           .arg(1000 * check->rmsAfter, 0, 'f', 1);
        for (const auto& b : check->bins)
          text += tr("  %1 m: %2 mm\n").arg(b.distance, 0, 'f', 2).arg(1000 * b.meanOffset, 0, 'f', 1);
        text += tr("Save Rig stores the correction.");
        status_->setText(text);
        // The per-pixel mean residual, blue short to red long over +-2 cm.
        image_->setImage(toQImage(imaging::renderDepth(check->meanResidual, {-0.02, 0.02}, cv::Vec3b(40, 40, 40))));
        image_->setToolTip(tr("Mean ToF depth minus board plane per pixel: blue reads short, red long (+-2 cm)"));
        Q_EMIT calibrated(true, {});
      },
      [this](const QString& error) {
        status_->setText(error);
        Q_EMIT calibrated(false, error);
      });
}

bool CalibrationPanel::exportYaml(const QString& folder) {
  if (!result_) return false;
  try {
    const int n = calib::exportCameraYaml(result_->rig, folder.toStdString());
    status_->setText(tr("Exported %1 cameras to %2").arg(n).arg(folder));
    return true;
  } catch (const Error& e) {
    status_->setText(coreErrorText(e));
    return false;
  }
}

bool CalibrationPanel::calibratedRig(Rig& out) const {
  if (!result_) return false;
  out = result_->rig;
  if (depthCheck_) out.tofDepthCorrection = depthCheck_->correction;
  return true;
}

bool CalibrationPanel::saveRig(const QString& file) {
  if (!result_) return false;
  try {
    Rig rig;
    calibratedRig(rig);
    writeRig(rig, file.toStdString());
    status_->setText(tr("Saved the rig to %1").arg(file));
    return true;
  } catch (const Error& e) {
    status_->setText(coreErrorText(e));
    return false;
  }
}

}  // namespace tof::widgets
