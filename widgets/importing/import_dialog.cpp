#include "widgets/importing/import_dialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFontDatabase>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QVBoxLayout>
#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "core/error/errors.h"
#include "core/imaging/colour_map.h"
#include "core/importers/detail/file_layout.h"
#include "core/importers/import_plan.h"
#include "widgets/common/core_error_text.h"
#include "widgets/common/image_convert.h"
#include "widgets/common/task_runner.h"

namespace tof::widgets {
namespace {

constexpr int kPreviewWidth = 220;  // both previews fit beside the report

QString fromStd(const std::string& s) { return QString::fromStdString(s); }

}  // namespace

/// How a 16-bit depth image encodes metres (DepthConvention::describe, translated).
QString ImportDialog::depthCodingText(const importers::DepthConvention& c) {
  switch (c.coding) {
    case importers::DepthCoding::SunBitRotated: return tr("SUN RGB-D millimetres, bits rotated by 3");
    case importers::DepthCoding::NyuDisparity: return tr("NYU raw Kinect disparity, metres = 351.3 / (1092.5 - value)");
    case importers::DepthCoding::Linear: break;
  }
  if (std::abs(c.metresPerUnit - 0.001) < 1e-12) return tr("millimetres");
  if (std::abs(c.metresPerUnit - 0.0002) < 1e-12) return tr("1/5000 m (TUM)");
  std::ostringstream s;
  s << c.metresPerUnit;
  return tr("%1 m per unit").arg(fromStd(s.str()));
}

/// The plan for people (describePlan's lines, as tofcli import prints them), in the user's
/// language: the labels and fixed words here, core's texts through coreText.
QString ImportDialog::planSummary(const importers::ImportPlan& plan) {
  QStringList labels, values;
  auto row = [&](const QString& label, const QString& value) {
    labels << label;
    values << value;
  };
  const CameraModel& t = plan.info.rig.tof;
  auto num = [](double v) { return QString::number(v, 'f', 2); };
  row(tr("format:"), QString("%1 (%2)").arg(fromStd(plan.format), coreText(Text(plan.formatDescription))));
  row(tr("source:"), fromStd(plan.source));
  row(tr("frames:"), QString::number(plan.frames.size()));
  QString depth = QString("%1x%2").arg(t.width()).arg(t.height());
  if (!plan.frames.empty() && plan.frames.front().cloud.empty()) {
    // Float images (OpenEXR always, TIFF and .npy when float) hold metres; the convention is for integer ones.
    const std::string ext = importers::extensionOf(plan.frames.front().depth);
    if (ext == ".exr")
      depth += tr(", metres (OpenEXR float)");
    else if (ext == ".tiff" || ext == ".tif" || ext == ".npy")
      depth += tr(", %1 if integer, metres if float").arg(depthCodingText(plan.depth));
    else
      depth += ", " + depthCodingText(plan.depth);
  }
  row(tr("depth:"), depth);
  row(tr("intrinsics:"), tr("fx %1  fy %2  cx %3  cy %4")
                             .arg(num(t.intrinsics().fx), num(t.intrinsics().fy), num(t.intrinsics().cx), num(t.intrinsics().cy)) +
                             (t.distortion().isZero() ? QString() : tr("  (with distortion)")));
  row({}, plan.intrinsicsFrom.empty() ? fromStd(plan.intrinsicsSource) : coreText(plan.intrinsicsFrom));
  if (plan.radialDistance) row({}, tr("distances along each pixel's ray, converted to z"));
  row(tr("amplitude:"), (plan.info.hasAmplitude ? tr("yes") : tr("none")) + (plan.info.hasConfidence ? tr(", confidence: yes") : QString()));
  if (plan.info.rig.colour.empty()) {
    row(tr("colour:"), tr("none"));
  } else {
    const auto& c = plan.info.rig.colour[0];
    row(tr("colour:"), QString("%1x%2, fx %3, ").arg(c.camera.width()).arg(c.camera.height()).arg(num(c.camera.intrinsics().fx)) +
                           (plan.colourRegisteredToDepth ? tr("registered to depth") : tr("own camera, pose from the calibration")));
  }
  if (plan.info.hasGroundTruth) {
    QString classes;
    for (const auto& c : plan.info.classes.classes()) classes += QString("%1 %2  ").arg(c.id).arg(fromStd(c.name));
    row(tr("labels:"), classes);
  }
  if (plan.frames.size() > 1)
    row(tr("duration:"), tr("%1 s").arg(num((plan.frames.back().tofTimestampNs - plan.frames.front().tofTimestampNs) / 1e9)));
  for (size_t i = 0; i < plan.notes.size(); ++i)
    row(tr("note:"), i < plan.noteTexts.size() ? coreText(plan.noteTexts[i]) : fromStd(plan.notes[i]));
  // One column for the values, as wide as the longest label (13 characters in English, as tofcli prints it).
  int width = 13;
  for (const QString& l : labels) width = std::max(width, static_cast<int>(l.size()) + 1);
  QString out;
  for (int i = 0; i < labels.size(); ++i) out += labels[i].leftJustified(width) + values[i] + "\n";
  return out;
}

namespace {

QPixmap preview(const cv::Mat& bgr, int width) {
  if (bgr.empty()) return {};
  cv::Mat small;
  const double s = static_cast<double>(width) / bgr.cols;
  cv::resize(bgr, small, cv::Size(width, std::max(1, static_cast<int>(bgr.rows * s))), 0, 0, cv::INTER_AREA);
  return QPixmap::fromImage(toQImage(small));
}

}  // namespace

ImportDialog::ImportDialog(const QString& defaultTargetFolder, bool canAddToProject, QWidget* parent)
    : QDialog(parent), tasks_(new TaskRunner(this)), defaultTarget_(defaultTargetFolder) {
  setWindowTitle(tr("Import Recording"));
  setObjectName("importDialog");
  auto* layout = new QVBoxLayout(this);

  auto* sourceRow = new QHBoxLayout;
  source_ = new QLineEdit(this);
  source_->setObjectName("importSource");
  source_->setPlaceholderText(tr("Folder of a recording (TUM, image folders, Azure Kinect, NYU, SUN, ...), a PCD file or an Azure Kinect .mkv"));
  auto* browse = new QPushButton(tr("Folder..."), this);
  auto* browseFile = new QPushButton(tr("File..."), this);
  sourceRow->addWidget(new QLabel(tr("Source"), this));
  sourceRow->addWidget(source_, 1);
  sourceRow->addWidget(browse);
  sourceRow->addWidget(browseFile);
  layout->addLayout(sourceRow);

  auto* options = new QGroupBox(tr("How to read it (leave empty to detect)"), this);
  auto* form = new QFormLayout(options);
  format_ = new QComboBox(options);
  format_->setObjectName("importFormat");
  format_->addItem(tr("Detect automatically"), "auto");
  for (const auto& f : importers::importFormats()) {
    format_->addItem(fromStd(f.id), fromStd(f.id));
    format_->setItemData(format_->count() - 1, fromStd(f.description), Qt::ToolTipRole);
  }
  form->addRow(tr("Format"), format_);
  auto pattern = [&](const QString& label, const QString& tip) {
    auto* e = new QLineEdit(options);
    e->setToolTip(tip);
    e->setPlaceholderText(tr("detected"));
    form->addRow(label, e);
    return e;
  };
  depthPattern_ = pattern(tr("Depth files"), tr("A file pattern; '*' marks the part that names the frame, e.g. depth/*.png or *_depth.png"));
  colourPattern_ = pattern(tr("Colour files"), tr("e.g. rgb/*.png or *_color.jpg"));
  amplitudePattern_ = pattern(tr("Amplitude / IR files"), tr("e.g. ir/*.png"));
  confidencePattern_ = pattern(tr("Confidence files"), tr("e.g. confidence/*.png, for ToF cameras that write one"));
  labelPattern_ = pattern(tr("Label images"), tr("Palette PNG or 8/16-bit class indices, e.g. labels/*.png"));
  classFile_ = pattern(tr("Class names"), tr("JSON {\"255\": \"apple\"} or lines \"255 apple\"; a name 'unlabelled' maps to no label"));
  intrinsicsFile_ = pattern(tr("Intrinsics file"), tr("Open3D JSON, Azure Kinect calibration.json, PCL grabber XML, a 3x3 K matrix or a ToF Workbench calibration"));
  intrinsics_ = pattern(tr("fx, fy, cx, cy"), tr("The depth camera's intrinsics in pixels, overriding everything else"));
  intrinsics_->setObjectName("importIntrinsics");
  depthScale_ = new QDoubleSpinBox(options);
  depthScale_->setDecimals(7);
  depthScale_->setRange(0, 10);
  depthScale_->setSingleStep(0.0001);
  depthScale_->setSpecialValueText(tr("format's own"));
  depthScale_->setToolTip(tr("Metres per unit of a 16-bit depth image (0.001 for millimetres, 0.0002 for TUM)"));
  form->addRow(tr("Depth scale (m per unit)"), depthScale_);
  maxGapMs_ = new QDoubleSpinBox(options);
  maxGapMs_->setRange(0, 1000);
  maxGapMs_->setValue(20);
  maxGapMs_->setSuffix(tr(" ms"));
  maxGapMs_->setToolTip(tr("TUM: the largest time between a depth and a colour image that still pairs them"));
  form->addRow(tr("Largest time gap"), maxGapMs_);
  fps_ = new QDoubleSpinBox(options);
  fps_->setRange(0.1, 1000);
  fps_->setValue(30);
  fps_->setToolTip(tr("Frame rate for the timestamps of sources that have none"));
  form->addRow(tr("Frames per second"), fps_);
  byIndex_ = new QCheckBox(tr("Pair streams by position, not by name"), options);
  form->addRow(QString(), byIndex_);
  radial_ = new QCheckBox(tr("Depth is distance along each pixel's ray (SwissRanger, pmd), not z"), options);
  form->addRow(QString(), radial_);
  layout->addWidget(options);

  auto* found = new QHBoxLayout;
  report_ = new QPlainTextEdit(this);
  report_->setObjectName("importReport");
  report_->setReadOnly(true);
  report_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));  // the plan's columns line up
  report_->setMinimumWidth(460);
  report_->setPlaceholderText(tr("Choose a source: what is found appears here before anything is written."));
  found->addWidget(report_, 1);
  auto* previews = new QVBoxLayout;
  depthPreview_ = new QLabel(this);
  depthPreview_->setObjectName("importDepthPreview");
  colourPreview_ = new QLabel(this);
  colourPreview_->setObjectName("importColourPreview");
  for (QLabel* l : {depthPreview_, colourPreview_}) {
    l->setAlignment(Qt::AlignTop | Qt::AlignHCenter);
    l->setMinimumWidth(kPreviewWidth);
    previews->addWidget(l);
  }
  previews->addStretch();
  found->addLayout(previews);
  layout->addLayout(found, 1);

  auto* targetRow = new QHBoxLayout;
  target_ = new QLineEdit(this);
  target_->setObjectName("importTarget");
  auto* browseTarget = new QPushButton(tr("..."), this);
  targetRow->addWidget(new QLabel(tr("Write to"), this));
  targetRow->addWidget(target_, 1);
  targetRow->addWidget(browseTarget);
  layout->addLayout(targetRow);
  addToProject_ = new QCheckBox(tr("Add to the open project"), this);
  addToProject_->setChecked(canAddToProject);
  addToProject_->setVisible(canAddToProject);
  layout->addWidget(addToProject_);

  progress_ = new QProgressBar(this);
  progress_->hide();
  layout->addWidget(progress_);
  auto* buttons = new QDialogButtonBox(this);
  inspectButton_ = buttons->addButton(tr("Inspect"), QDialogButtonBox::ActionRole);
  importButton_ = buttons->addButton(tr("Import"), QDialogButtonBox::AcceptRole);
  importButton_->setObjectName("importButton");
  importButton_->setEnabled(false);
  cancelButton_ = buttons->addButton(QDialogButtonBox::Cancel);
  layout->addWidget(buttons);

  connect(browse, &QPushButton::clicked, this, [this] {
    const QString d = QFileDialog::getExistingDirectory(this, tr("Recording folder to import"), source());
    if (!d.isEmpty()) setSource(d);
  });
  connect(browseFile, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Recording file to import"), source(),
                                                   tr("Recordings (*.mkv *.pcd);;Azure Kinect recordings (*.mkv);;PCD clouds (*.pcd)"));
    if (!f.isEmpty()) setSource(f);
  });
  connect(browseTarget, &QPushButton::clicked, this, [this] {
    const QString d = QFileDialog::getSaveFileName(this, tr("New recording folder"), target());
    if (!d.isEmpty()) setTarget(d);
  });
  connect(target_, &QLineEdit::textEdited, this, [this] { targetEdited_ = true; });
  connect(source_, &QLineEdit::editingFinished, this, &ImportDialog::inspect);
  connect(inspectButton_, &QPushButton::clicked, this, &ImportDialog::inspect);
  connect(importButton_, &QPushButton::clicked, this, &ImportDialog::startImport);
  connect(cancelButton_, &QPushButton::clicked, this, [this] {
    if (tasks_->isBusy())
      tasks_->cancel();  // the import stops at its next frame and leaves nothing behind
    else
      reject();
  });
  connect(tasks_, &TaskRunner::progress, this, [this](long done, long total, const QString&) {
    progress_->setRange(0, static_cast<int>(total));
    progress_->setValue(static_cast<int>(done));
  });
  // Any change of how to read the source invalidates what was inspected.
  for (QLineEdit* e : {depthPattern_, colourPattern_, amplitudePattern_, confidencePattern_, labelPattern_, classFile_,
                       intrinsicsFile_, intrinsics_})
    connect(e, &QLineEdit::editingFinished, this, &ImportDialog::inspect);
  for (QCheckBox* b : {byIndex_, radial_}) connect(b, &QCheckBox::toggled, this, &ImportDialog::inspect);
  connect(format_, qOverload<int>(&QComboBox::currentIndexChanged), this, &ImportDialog::inspect);
  resize(900, 720);
}

ImportDialog::~ImportDialog() = default;

void ImportDialog::setSource(const QString& path) {
  source_->setText(path);
  inspect();
}
QString ImportDialog::source() const { return source_->text().trimmed(); }
void ImportDialog::setTarget(const QString& folder) {
  target_->setText(folder);
  targetEdited_ = true;
}
QString ImportDialog::target() const { return target_->text().trimmed(); }
bool ImportDialog::addToProject() const { return addToProject_->isVisible() && addToProject_->isChecked(); }
QString ImportDialog::planText() const { return plan_ ? report_->toPlainText() : QString(); }

importers::ImportOptions ImportDialog::options() const {
  importers::ImportOptions o;
  o.format = format_->currentData().toString().toStdString();
  o.depthPattern = depthPattern_->text().trimmed().toStdString();
  o.colourPattern = colourPattern_->text().trimmed().toStdString();
  o.amplitudePattern = amplitudePattern_->text().trimmed().toStdString();
  o.confidencePattern = confidencePattern_->text().trimmed().toStdString();
  o.radialDistance = radial_->isChecked();
  o.labelPattern = labelPattern_->text().trimmed().toStdString();
  o.classFile = classFile_->text().trimmed().toStdString();
  o.intrinsicsFile = intrinsicsFile_->text().trimmed().toStdString();
  const QStringList k = intrinsics_->text().split(',', Qt::SkipEmptyParts);
  if (k.size() == 4) o.intrinsics = Intrinsics{k[0].toDouble(), k[1].toDouble(), k[2].toDouble(), k[3].toDouble()};
  if (depthScale_->value() > 0) o.depthScale = depthScale_->value();
  o.maxTimeGapS = maxGapMs_->value() / 1000.0;
  o.framesPerSecond = fps_->value();
  o.matchByIndex = byIndex_->isChecked();
  return o;
}

void ImportDialog::showError(const QString& message) {
  report_->setPlainText(message);
  depthPreview_->clear();
  colourPreview_->clear();
}

QString ImportDialog::currentKey() const {
  QStringList k = {source(), format_->currentData().toString(), QString::number(depthScale_->value(), 'g', 12),
                   QString::number(maxGapMs_->value()), QString::number(fps_->value()), byIndex_->isChecked() ? "1" : "0", radial_->isChecked() ? "1" : "0"};
  for (const QLineEdit* e : {depthPattern_, colourPattern_, amplitudePattern_, confidencePattern_, labelPattern_, classFile_,
                             intrinsicsFile_, intrinsics_})
    k << e->text().trimmed();
  return k.join('\x1f');
}

void ImportDialog::inspect() {
  if (tasks_->isBusy() || source().isEmpty()) return;
  if (plan_ && currentKey() == inspectedKey_) return;  // e.g. focus leaving an unchanged field
  plan_.reset();
  importButton_->setEnabled(false);
  if (!intrinsics_->text().trimmed().isEmpty() && intrinsics_->text().split(',', Qt::SkipEmptyParts).size() != 4) {
    showError(tr("fx, fy, cx, cy: give four numbers separated by commas, e.g. 525,525,319.5,239.5"));
    Q_EMIT inspected(false);
    return;
  }
  report_->setPlainText(tr("Looking at %1 ...").arg(source()));
  struct Result {
    std::shared_ptr<importers::ImportPlan> plan;
    cv::Mat depth, colour;
    int valid = 0;
  };
  auto result = std::make_shared<Result>();
  const QString key = currentKey();
  const std::string src = source().toStdString();
  const importers::ImportOptions opt = options();
  tasks_->run(
      tr("Inspecting"),
      [result, src, opt](const JobControl&) {
        result->plan = std::make_shared<importers::ImportPlan>(importers::planImport(src, opt));
        const io::Frame f = importers::loadImportedFrame(*result->plan, 0);  // the first frame decodes, or we say why
        result->valid = io::countValidDepth(f.depth);
        result->depth = imaging::renderDepth(f.depth, imaging::percentileWindow(f.depth));
        if (!f.colour.empty()) result->colour = f.colour[0];
      },
      [this, result, key] {
        plan_ = result->plan;
        inspectedKey_ = key;
        const double pct = 100.0 * result->valid / std::max<double>(1.0, static_cast<double>(result->depth.total()));
        report_->setPlainText(planSummary(*plan_) + tr("first frame: %1 % of the depth pixels valid").arg(pct, 0, 'f', 1));
        depthPreview_->setPixmap(preview(result->depth, kPreviewWidth));
        colourPreview_->setPixmap(preview(result->colour, kPreviewWidth));
        if (!targetEdited_) {
          const QString name = fromStd(plan_->info.name);
          const QString base = defaultTarget_.isEmpty() ? QFileInfo(QFileInfo(source()).absoluteFilePath()).absolutePath()
                                                        : defaultTarget_;
          QString candidate = QDir(base).filePath(name + (defaultTarget_.isEmpty() ? "-recording" : ""));
          for (int k = 2; QFileInfo::exists(candidate); ++k)
            candidate = QDir(base).filePath(name + QString("-%1").arg(k));
          target_->setText(candidate);
        }
        importButton_->setEnabled(true);
        Q_EMIT inspected(true);
      },
      [this](const QString& error) {
        showError(tr("Cannot import this:\n%1").arg(error));
        Q_EMIT inspected(false);
      });
}

void ImportDialog::startImport() {
  if (!plan_ || tasks_->isBusy()) return;
  if (target().isEmpty()) {
    report_->appendPlainText(tr("\nChoose where to write the recording."));
    return;
  }
  const std::string out = target().toStdString();
  if (std::filesystem::exists(out)) {
    report_->appendPlainText(tr("\n%1 exists already: choose a new folder.").arg(target()));
    return;
  }
  auto plan = plan_;
  importButton_->setEnabled(false);
  inspectButton_->setEnabled(false);
  progress_->show();
  progress_->setRange(0, static_cast<int>(plan->frames.size()));
  progress_->setValue(0);
  tasks_->run(
      tr("Importing"), [plan, out](const JobControl& job) { importers::importRecording(*plan, out, false, job); },
      [this] {
        imported_ = target();
        progress_->hide();
        Q_EMIT importFinished(true);
        accept();
      },
      [this](const QString& error) {
        progress_->hide();
        inspectButton_->setEnabled(true);
        importButton_->setEnabled(true);
        report_->appendPlainText(tr("\nThe import stopped, nothing was written:\n%1").arg(error));
        Q_EMIT importFinished(false);
      });
}

}  // namespace tof::widgets
