#include "app/workbench/controllers/frame_display.h"

#include <QAbstractItemView>
#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QMenu>
#include <QSlider>
#include <QStandardItemModel>
#include <QVBoxLayout>
#include <algorithm>
#include <map>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "app/workbench/workbench_state.h"
#include "core/error/errors.h"
#include "core/forest/pixel_forest.h"
#include "core/geometry/point_cloud.h"
#include "core/imaging/colour_map.h"
#include "core/imaging/overlay.h"
#include "core/io/recording.h"
#include "core/labels/label_edit.h"
#include "core/objects/frame_recognition.h"
#include "core/objects/tracking.h"
#include "core/preprocess/preprocess.h"
#include "core/project/project.h"
#include "core/registration/registration.h"
#include "widgets/common/core_error_text.h"
#include "widgets/common/flow_bar.h"
#include "widgets/common/image_convert.h"
#include "widgets/common/task_scheduler.h"
#include "widgets/labelling/label_panel.h"
#include "widgets/objects/objects_panel.h"
#include "widgets/preprocess/preprocess_panel.h"
#include "widgets/views/frame_image_view.h"
#include "widgets/views/point_cloud_view.h"

namespace tof::workbench {
namespace {

QString fromStd(const std::string& s) { return QString::fromStdString(s); }
using Lane = widgets::TaskScheduler::Lane;

/// Up to this many ToF pixels (an SR4000's 176x144 twice over) the colour is registered on the
/// GUI thread as the frame is shown: about 15 ms for two 640x480 cameras (tofcli bench
/// registration). Bigger frames (640x480 onto two 1280x960 cameras: ~95 ms) go to the background.
constexpr std::size_t kSynchronousRegistrationPixels = 2 * 176 * 144;

/// How the Labels panel draws class `id`, in 2D and 3D alike: a painted pixel at the label
/// opacity `a` times the class's `o`, a predicted one at half that, hidden classes not at all.
/// Ids outside the table are black, as renderLabels draws them.
imaging::OverlayClassLook classLook(const labels::ClassTable& classes, std::uint16_t id, bool hidden, double a, double o) {
  imaging::OverlayClassLook l;
  if (const labels::ClassInfo* c = id ? classes.find(id) : nullptr) l.colour = cv::Vec3b(c->colour.b, c->colour.g, c->colour.r);
  if (!hidden) l.painted = a * o, l.predicted = id ? 0.5 * a * o : 0.0;
  return l;
}

/// The Labels panel's looks (classLook), each id looked up once (a 640x480 frame is redrawn on
/// every move of the brush).
imaging::OverlayLooks labelLooks(const labels::ClassTable& classes, const widgets::LabelPanel& panel) {
  return imaging::OverlayLooks([&classes, &panel, a = panel.labelOpacity()](std::uint16_t id) {
    return classLook(classes, id, panel.hiddenClasses().count(id) > 0, a, panel.classOpacity(id));
  });
}

/// The same looks from a copy of what they depend on, for composing off the GUI thread (the
/// panel and the class table may change meanwhile).
imaging::OverlayLooks labelLooksSnapshot(const labels::ClassTable& classes, const widgets::LabelPanel& panel) {
  std::map<std::uint16_t, double> opacity;
  for (const labels::ClassInfo& c : classes.classes()) opacity[c.id] = panel.classOpacity(c.id);
  return imaging::OverlayLooks([classes, opacity, hidden = panel.hiddenClasses(), a = panel.labelOpacity()](std::uint16_t id) {
    const auto it = opacity.find(id);
    return classLook(classes, id, hidden.count(id) > 0, a, it == opacity.end() ? 1.0 : it->second);  // 1: as LabelPanel::classOpacity
  });
}

/// Pictures of more pixels than this (a 4K colour image: 8.3 million) are shown without a copy:
/// the view reads the frame's own BGR pixels (converting them to RGB took 15-25 ms a frame on the
/// GUI thread); the frame is never written, and the image holds it while shown.
constexpr std::size_t kSharedPicturePixels = 1280 * 960;

QImage sharedBgrImage(const cv::Mat& bgr) {
  auto* keep = new cv::Mat(bgr);
  return QImage(static_cast<const uchar*>(keep->data), keep->cols, keep->rows, static_cast<qsizetype>(keep->step), QImage::Format_BGR888,
                [](void* m) { delete static_cast<cv::Mat*>(m); }, keep);
}

}  // namespace

FrameDisplay::FrameDisplay(WorkbenchState& state, widgets::TaskScheduler* tasks, widgets::LabelPanel* labelPanel,
                           widgets::PreprocessPanel* preprocess, Hooks hooks, QWidget* parent)
    : QObject(parent), s_(state), tasks_(tasks), labelPanel_(labelPanel), preprocess_(preprocess), hooks_(std::move(hooks)) {
  imageView_ = new widgets::FrameImageView(parent);
  cloudView_ = new widgets::PointCloudView(parent);
  hoverLabel_ = new QLabel(parent);
  hoverLabel_->setObjectName("hoverLabel");
  buildImagePane(parent);
  buildCloudPane(parent);
  connect(imageView_, &widgets::FrameImageView::pixelHovered, this, &FrameDisplay::onHover);
}

void FrameDisplay::buildImagePane(QWidget* parent) {
  // A small tool bar over the image (it wraps when the view is narrow: every control stays in
  // sight with both docks open).
  auto* left = new QWidget(parent);
  imagePane_ = left;
  auto* leftBar = new widgets::FlowBar(left);
  leftBar->setObjectName("imageViewBar");
  streamBox_ = new QComboBox(left);
  streamBox_->setObjectName("streamBox");
  fillStreamList(2);  // until a recording says how many colour cameras its rig has
  streamBox_->setToolTip(tr("Which stream the 2D view shows"));
  leftBar->addGroup({new QLabel(tr("Show "), left), streamBox_});
  leftBar->addSeparator();
  // As wide as "Colour (left camera)", not as the longest name: the toolbar keeps room for the
  // stream's own controls; the list opens wide enough for every name.
  streamBox_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  streamBox_->setMinimumContentsLength(18);
  streamBox_->view()->setMinimumWidth(streamBox_->view()->sizeHintForColumn(0) + 24);
  autoWindow_ = new QCheckBox(tr("Auto window"), left);
  autoWindow_->setObjectName("autoWindow");
  autoWindow_->setChecked(true);
  autoWindow_->setToolTip(tr("Window depth and amplitude to the 1st..99th percentile of each frame"));
  lowBox_ = new QDoubleSpinBox(left);
  highBox_ = new QDoubleSpinBox(left);
  for (QDoubleSpinBox* b : {lowBox_, highBox_}) {
    b->setMaximumWidth(95);
    b->setRange(-1e6, 1e6);
    b->setDecimals(3);
    b->setKeyboardTracking(false);
  }
  lowBox_->setToolTip(tr("Value shown at the bottom of the colour scale (depth in metres)"));
  highBox_->setToolTip(tr("Value shown at the top of the colour scale (depth in metres)"));
  windowGroup_ = leftBar->addGroup({autoWindow_, lowBox_, new QLabel(QStringLiteral("\u2013"), left), highBox_});
  edgesBox_ = new QCheckBox(tr("Depth edges"), left);
  edgesBox_->setObjectName("depthEdges");
  edgesBox_->setToolTip(tr("Draw the depth image's edges on the colour image: with a good calibration they follow the outlines"));
  leftBar->addWidget(edgesBox_);
  blendSlider_ = new QSlider(Qt::Horizontal, left);
  blendSlider_->setObjectName("colourDepthBlend");
  blendSlider_->setRange(0, 100);
  blendSlider_->setValue(100);
  blendSlider_->setMaximumWidth(140);
  blendSlider_->setToolTip(tr("Blend the registered colour (right) with the depth picture (left)"));
  leftBar->addWidget(blendSlider_);
  connect(edgesBox_, &QCheckBox::toggled, this, [this] { refresh2D(false); });
  connect(blendSlider_, &QSlider::valueChanged, this, [this] { refresh2D(false); });
  connect(streamBox_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
    onHover(QPoint(-1, -1));  // a cursor in one stream's pixels means nothing in another's
    refresh2D(true);
    Q_EMIT streamChanged();
  });
  connect(autoWindow_, &QCheckBox::toggled, this, [this](bool on) { if (on) refresh2D(true); });
  for (QDoubleSpinBox* b : {lowBox_, highBox_})
    connect(b, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] {
      if (lowBox_->signalsBlocked()) return;
      autoWindow_->setChecked(false);
      refresh2D(false);
    });
  auto* leftLayout = new QVBoxLayout(left);
  leftLayout->setContentsMargins(0, 0, 0, 0);
  leftLayout->setSpacing(0);
  leftLayout->addWidget(leftBar);
  leftLayout->addWidget(imageView_, 1);
}

void FrameDisplay::buildCloudPane(QWidget* parent) {
  auto* right = new QWidget(parent);
  cloudPane_ = right;
  auto* rightBar = new widgets::FlowBar(right);
  rightBar->setObjectName("cloudViewBar");
  colouringBox_ = new QComboBox(right);
  colouringBox_->addItem(tr("Colour"), static_cast<int>(CloudColouring::RegisteredColour));
  colouringBox_->addItem(tr("Depth"), static_cast<int>(CloudColouring::Depth));
  colouringBox_->addItem(tr("Amplitude"), static_cast<int>(CloudColouring::Amplitude));
  colouringBox_->addItem(tr("Ground truth"), static_cast<int>(CloudColouring::GroundTruth));
  colouringBox_->addItem(tr("Forest prediction"), static_cast<int>(CloudColouring::Prediction));
  colouringBox_->addItem(tr("Forest uncertainty"), static_cast<int>(CloudColouring::Uncertainty));
  colouringBox_->setToolTip(tr("How the 3D view colours its points"));
  colouringBox_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  colouringBox_->setMinimumContentsLength(12);
  colouringBox_->view()->setMinimumWidth(colouringBox_->view()->sizeHintForColumn(0) + 24);
  rightBar->addGroup({new QLabel(tr("Colour by "), right), colouringBox_});
  paint3D_ = new QAction(tr("Paint"), right);
  rightBar->addAction(paint3D_);
  paint3D_->setObjectName("paint3D");
  paint3D_->setCheckable(true);
  paint3D_->setEnabled(false);
  paint3D_->setToolTip(tr("Paint labels on the points with the left button, with the tool and class of the Labels panel "
                          "(Ctrl+left still turns the view); needs the Labels panel open"));
  auto* resetView = new QAction(tr("Reset view"), right);
  rightBar->addAction(resetView);
  resetView->setToolTip(tr("Look from the ToF camera (R)"));
  connect(resetView, &QAction::triggered, cloudView_, &widgets::PointCloudView::resetCamera);
  connect(colouringBox_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { refresh3D(); });
  connect(paint3D_, &QAction::toggled, this, [this] {
    Q_EMIT paint3DToggled();
    refresh3D();  // the labels appear on the points, or go
  });
  auto* rightLayout = new QVBoxLayout(right);
  rightLayout->setContentsMargins(0, 0, 0, 0);
  rightLayout->setSpacing(0);
  rightLayout->addWidget(rightBar);
  rightLayout->addWidget(cloudView_, 1);
}

void FrameDisplay::fillStreamList(int colourCameras) {
  const std::vector<StreamEntry> entries = StreamRegistry::forRig(colourCameras);
  const StreamChoice shown = streamBox_->count() > 0 ? streamChoice() : StreamChoice{};
  streamBox_->blockSignals(true);
  streamBox_->clear();
  for (const StreamEntry& e : entries) {
    streamBox_->addItem(e.label, static_cast<int>(e.choice.kind));
    streamBox_->setItemData(streamBox_->count() - 1, e.choice.camera, kCameraRole);
  }
  const int at = indexOf(shown);
  streamBox_->setCurrentIndex(at >= 0 ? at : 0);
  streamBox_->blockSignals(false);
  colourCameras_ = colourCameras;
  // The View menu's Alt+1..9: the first nine streams (the forest's other maps are in the list).
  if (!streamMenu_) return;
  for (QAction* a : streamActions_) delete a;
  streamActions_.clear();
  for (int i = 0; i < 9 && i < static_cast<int>(entries.size()); ++i) {
    auto* a = new QAction(entries[static_cast<size_t>(i)].label, streamMenu_);
    a->setShortcut(QKeySequence(Qt::ALT | static_cast<Qt::Key>(Qt::Key_1 + i)));
    connect(a, &QAction::triggered, this, [this, c = entries[static_cast<size_t>(i)].choice] { setStream(c.kind, c.camera); });
    streamMenu_->insertAction(streamMenuEnd_, a);
    streamActions_.push_back(a);
  }
  if (at < 0 && shown.kind != Stream::Depth) Q_EMIT streamChanged();  // the stream shown went with the cameras
}

int FrameDisplay::indexOf(const StreamChoice& c) const {
  for (int i = 0; i < streamBox_->count(); ++i)
    if (streamBox_->itemData(i).toInt() == static_cast<int>(c.kind) && (c.kind != Stream::Colour || streamBox_->itemData(i, kCameraRole).toInt() == c.camera))
      return i;
  return -1;
}

void FrameDisplay::addStreamActions(QMenu* view) {
  streamMenu_ = view;
  streamMenuEnd_ = view->addSeparator();
  fillStreamList(colourCameras_);
}

Stream FrameDisplay::stream() const { return static_cast<Stream>(streamBox_->currentData().toInt()); }
StreamChoice FrameDisplay::streamChoice() const {
  const Stream kind = stream();
  return {kind, kind == Stream::Colour ? streamBox_->currentData(kCameraRole).toInt() : -1};
}
void FrameDisplay::setStream(Stream kind, int camera) {
  const int at = indexOf({kind, kind == Stream::Colour ? camera : -1});
  if (at >= 0) streamBox_->setCurrentIndex(at);
}
CloudColouring FrameDisplay::colouring() const { return static_cast<CloudColouring>(colouringBox_->currentData().toInt()); }
void FrameDisplay::setCloudColouring(CloudColouring c) { colouringBox_->setCurrentIndex(colouringBox_->findData(static_cast<int>(c))); }
bool FrameDisplay::autoWindow() const { return autoWindow_->isChecked(); }

void FrameDisplay::frameShown() {
  const std::size_t cameras = s_.recording ? s_.recording->rig().colour.size() : 0;
  colourOwners_.assign(cameras, cv::Mat());
  depthEdges_.assign(cameras, cv::Mat());
  registerShownColour();
  recomputePreprocessing();
}

void FrameDisplay::recomputePreprocessing() {
  preprocessedDepth_.release(), removed_.release(), preprocessedPoints_.release();
  if (!s_.frame) return;
  try {
    const preprocess::PreprocessResult r = preprocess::preprocessDepth(s_.frame->depth, s_.frame->amplitude, s_.recording->rig().tof, preprocess_->settings());
    preprocessedDepth_ = r.depth;
    removed_ = r.removed;
    preprocessedPoints_ = geometry::backProject(r.depth, s_.recording->rig().tof);
    preprocess_->setResult(r, io::countValidDepth(s_.frame->depth));
  } catch (const Error& e) {
    Q_EMIT message(tr("Preprocessing: %1").arg(widgets::coreErrorText(e)), 8000);
  }
}

int FrameDisplay::paintedColourCamera() const {
  const StreamChoice shown = streamChoice();
  if (onToFGrid(shown.kind) || !s_.frame || !s_.recording) return -1;
  const int c = shown.camera;
  const bool ok = static_cast<size_t>(c) < s_.recording->rig().colour.size() && static_cast<size_t>(c) < s_.frame->colour.size() &&
                  !s_.frame->colour[static_cast<size_t>(c)].empty();
  return ok ? c : -1;
}

double FrameDisplay::viewPixelsPerToFPixel() const {
  const int c = paintedColourCamera();
  if (c < 0) return 1.0;
  // A ToF pixel's footprint on the colour image, about the ratio of the focal lengths.
  return s_.recording->rig().colour[static_cast<size_t>(c)].camera.intrinsics().fx / s_.recording->rig().tof.intrinsics().fx;
}

const cv::Mat& FrameDisplay::colourOwners(int camera) {
  if (static_cast<size_t>(camera) >= colourOwners_.size()) colourOwners_.resize(static_cast<size_t>(camera) + 1);
  cv::Mat& owners = colourOwners_[static_cast<size_t>(camera)];
  if (owners.empty()) owners = registration::tofPixelsOnColour(s_.points, s_.recording->rig().tof, s_.recording->rig().colour[static_cast<size_t>(camera)]);
  return owners;
}

cv::Point FrameDisplay::tofPixelUnder(QPoint viewPixel) {
  const int c = paintedColourCamera();
  if (c < 0) return cv::Point(viewPixel.x(), viewPixel.y());
  const cv::Mat& owners = colourOwners(c);
  if (viewPixel.x() < 0 || viewPixel.y() < 0 || viewPixel.x() >= owners.cols || viewPixel.y() >= owners.rows) return cv::Point(-1, -1);
  const int o = owners.at<int>(viewPixel.y(), viewPixel.x());
  return o < 0 ? cv::Point(-1, -1) : cv::Point(o % s_.points.cols, o / s_.points.cols);
}

bool FrameDisplay::cloudShowsForest() const {
  const auto mode = colouring();
  return mode == CloudColouring::Prediction || mode == CloudColouring::Uncertainty;
}

bool FrameDisplay::cloudShowsLabels() const { return hooks_.labellingOpen() && paint3D_->isChecked(); }

void FrameDisplay::registerShownColour() {
  ++registrationGeneration_;
  registeredColour_.release();
  registrationPending_ = false;
  if (!s_.frame || s_.frame->colour.empty() || s_.frame->colour.size() != s_.recording->rig().colour.size()) return;
  if (s_.points.total() <= kSynchronousRegistrationPixels) {
    // Colour from the left camera, hidden pixels filled from the right one (the second seed).
    registeredColour_ = registration::registerColour(s_.points, s_.recording->rig(), s_.frame->colour).colour;
    Q_EMIT colourRegistered(s_.shownFrame);
    return;
  }
  registrationPending_ = true;
  startColourRegistration();
}

void FrameDisplay::startColourRegistration() {
  if (tasks_->isBusy(Lane::Registration)) return;  // an older frame's; when it ends, the shown one starts
  auto frame = s_.frame;
  const cv::Mat points = s_.points;  // shares the pixels; s_.points is replaced, never written, per frame
  const Rig rig = s_.recording->rig();
  const int generation = registrationGeneration_, index = s_.shownFrame;
  // The colour image shown (if one is) gets its map to the ToF pixels made here too: the
  // hover readout and painting on it need it, and at this size it takes tens of milliseconds.
  const int shownCamera = paintedColourCamera();
  auto out = std::make_shared<cv::Mat>(), owners = std::make_shared<cv::Mat>();
  tasks_->run(
      Lane::Registration, tr("Registering colour"),
      [frame, points, rig, out, owners, shownCamera](const JobControl&) {
        *out = registration::registerColour(points, rig, frame->colour).colour;
        if (shownCamera >= 0) *owners = registration::tofPixelsOnColour(points, rig.tof, rig.colour[static_cast<size_t>(shownCamera)]);
      },
      [this, out, owners, shownCamera, generation, index](const widgets::TaskResult& r) {
        if (generation != registrationGeneration_) {  // the user moved on meanwhile
          if (registrationPending_) startColourRegistration();
          return;
        }
        if (!r.ok()) {
          registrationPending_ = false;
          refresh3D();  // with depth colours
          Q_EMIT message(tr("The colour of this frame cannot be registered: %1").arg(r.message), 8000);
          return;
        }
        if (shownCamera >= 0 && static_cast<size_t>(shownCamera) < colourOwners_.size() &&
            colourOwners_[static_cast<size_t>(shownCamera)].empty())
          colourOwners_[static_cast<size_t>(shownCamera)] = *owners;
        colourArrived(*out, index);
      });
}

void FrameDisplay::colourArrived(const cv::Mat& colour, int index) {
  registeredColour_ = colour;
  registrationPending_ = false;
  if (stream() == Stream::RegisteredColour) refresh2D(false);
  else if (paintedColourCamera() >= 0 && hooks_.labellingOpen()) refreshOverlay();  // the overlay waited for the colour image's map
  // A render of the 3D view costs 30-70 ms on software GL at 1280x720: only when its points
  // show the colour.
  if (colouring() == CloudColouring::RegisteredColour) refresh3D();
  Q_EMIT colourRegistered(index);
}

const cv::Mat& FrameDisplay::registeredColourNow() {
  if (registrationPending_) {
    ++registrationGeneration_;  // the background one, if any, is not needed
    colourArrived(registration::registerColour(s_.points, s_.recording->rig(), s_.frame->colour).colour, s_.shownFrame);
  }
  return registeredColour_;
}

void FrameDisplay::recordingShown() {
  if (!s_.recording) return;
  const io::RecordingInfo& info = s_.recording->info();
  const int cameras = static_cast<int>(s_.recording->rig().colour.size());
  if (cameras != colourCameras_) fillStreamList(cameras);  // one colour stream per camera of the rig
  auto* items = qobject_cast<QStandardItemModel*>(streamBox_->model());
  for (int i = 0; i < streamBox_->count(); ++i) {
    const StreamChoice c{static_cast<Stream>(streamBox_->itemData(i).toInt()), streamBox_->itemData(i, kCameraRole).toInt()};
    const QString missing = StreamRegistry::whyMissing(c, info, cameras);
    if (items) items->item(i)->setEnabled(missing.isEmpty());
    streamBox_->setItemData(i, missing.isEmpty() ? QVariant() : QVariant(missing), Qt::ToolTipRole);
    if (static_cast<size_t>(i) < streamActions_.size()) {
      streamActions_[static_cast<size_t>(i)]->setEnabled(missing.isEmpty());
      streamActions_[static_cast<size_t>(i)]->setToolTip(missing);
    }
    if (!missing.isEmpty() && streamBox_->currentIndex() == i) setStream(Stream::Depth);
  }
}

void FrameDisplay::refresh2D(bool recomputeWindow) {
  baseFrame_ = nullptr;  // until a picture is made below
  if (!s_.frame) return;
  const auto stream = this->stream();
  const bool windowed = stream == Stream::Depth || stream == Stream::Amplitude || stream == Stream::Confidence ||
                        stream == Stream::PreprocessedDepth;
  // Only the controls that apply to this stream take toolbar space.
  windowGroup_->setVisible(windowed);
  edgesBox_->setVisible(stream == Stream::Colour);
  blendSlider_->setVisible(stream == Stream::RegisteredColour);
  const cv::Mat* source = stream == Stream::Depth               ? &s_.frame->depth
                          : stream == Stream::PreprocessedDepth ? &preprocessedDepth_
                          : stream == Stream::Amplitude         ? &s_.frame->amplitude
                                                                : &s_.frame->confidence;
  imaging::DisplayWindow win{lowBox_->value(), highBox_->value()};
  if (windowed && recomputeWindow && !source->empty()) {
    win = imaging::percentileWindow(*source, 1, 99);
    lowBox_->blockSignals(true);
    highBox_->blockSignals(true);
    const bool metres = stream == Stream::Depth || stream == Stream::PreprocessedDepth;
    lowBox_->setDecimals(metres ? 3 : 0);
    highBox_->setDecimals(metres ? 3 : 0);
    lowBox_->setValue(win.low);
    highBox_->setValue(win.high);
    lowBox_->blockSignals(false);
    highBox_->blockSignals(false);
  }
  cv::Mat picture;
  switch (stream) {
    case Stream::Depth: picture = imaging::renderDepth(s_.frame->depth, win); break;
    case Stream::Amplitude:
      if (!s_.frame->amplitude.empty()) picture = imaging::renderGrey(s_.frame->amplitude, win);
      break;
    case Stream::Confidence:
      if (!s_.frame->confidence.empty()) picture = imaging::renderGrey(s_.frame->confidence, win);
      break;
    case Stream::Colour: {
      const auto c = static_cast<size_t>(std::max(0, streamChoice().camera));
      if (c >= s_.frame->colour.size()) break;
      picture = s_.frame->colour[c];
      if (edgesBox_->isChecked() && c < s_.recording->rig().colour.size()) {
        picture = picture.clone();
        if (depthEdges_.size() <= c) depthEdges_.resize(c + 1);
        if (depthEdges_[c].empty()) depthEdges_[c] = registration::depthEdgesOnColour(s_.points, s_.recording->rig().tof, s_.recording->rig().colour[c]);
        picture.setTo(cv::Scalar(255, 0, 255), depthEdges_[c]);
      }
      break;
    }
    case Stream::RegisteredColour:
      if (registrationPending_) return;  // the view keeps its picture until the colour arrives
      if (registeredColour_.empty()) break;
      picture = registeredColour_;
      if (blendSlider_->value() < 100) {
        const double a = blendSlider_->value() / 100.0;
        cv::Mat blended;  // a new image: `picture` shares registeredColour_'s pixels
        cv::addWeighted(registeredColour_, a, imaging::renderDepth(s_.frame->depth, imaging::percentileWindow(s_.frame->depth)), 1 - a, 0, blended);
        picture = blended;
      }
      break;
    case Stream::GroundTruth:
      if (!s_.frame->groundTruth.empty()) picture = imaging::renderLabels(s_.frame->groundTruth, s_.recording->info().classes);
      break;
    case Stream::Uncertainty:
      // Entropy of the posterior: 0 bits (sure) blue to log2(classes) bits (no idea) red.
      if (!s_.shownPrediction().empty() && s_.forest.model && !s_.forest.entropy.empty())
        picture = imaging::renderUncertainty(s_.forest.entropy, s_.forest.model->classCount(), cv::Vec3b(40, 40, 40));
      break;
    case Stream::ClassProbability:
    case Stream::Margin: {
      if (s_.shownPrediction().empty() || !s_.forest.model || s_.forest.posterior.empty() || s_.forest.posterior.channels() != s_.forest.model->classCount()) break;
      const int C = s_.forest.model->classCount();
      int chosen = -1;
      for (int k = 0; k < C; ++k)
        if (s_.forest.model->classes.classes()[static_cast<size_t>(k)].id == labelPanel_->currentClass()) chosen = k;
      if (stream == Stream::ClassProbability && chosen < 0) {
        Q_EMIT message(tr("The forest does not know the class chosen in the Labels panel"), 4000);
        break;
      }
      // Grey where the forest classified nothing (no depth).
      picture = imaging::renderForestMap(stream == Stream::ClassProbability ? imaging::classProbabilityMap(s_.forest.posterior, s_.forest.label, chosen)
                                                                   : imaging::marginMap(s_.forest.posterior, s_.forest.label),
                                cv::Vec3b(40, 40, 40));
      break;
    }
    case Stream::PreprocessedDepth:
      if (preprocessedDepth_.empty()) break;
      // Kept pixels in the depth colours, removed ones in the colour of the step that removed them.
      picture = imaging::renderDepth(preprocessedDepth_, win);
      imaging::paintRemoved(picture, removed_);
      break;
  }
  if (picture.empty()) Q_EMIT message(tr("This recording has no such stream"), 4000);
  // Kept for the overlay's redraws: a stroke or a new prediction changes only the overlay.
  basePicture_ = picture;
  ++pictureSerial_;
  baseStream_ = static_cast<int>(stream);
  baseFrame_ = s_.frame.get();
  showOverlaid({});
  drawObjects2D();
}

void FrameDisplay::refreshObjects() {
  drawObjects2D();
  drawObjects3D();
}

namespace {

QString trackCaption(const objects::TrackedObject& t) {
  const QString name = t.className.empty() ? FrameDisplay::tr("track %1").arg(t.id)
                                           : FrameDisplay::tr("#%1 %2").arg(t.id).arg(QString::fromStdString(t.className));
  switch (t.state) {
    case objects::TrackState::Lost: return FrameDisplay::tr("%1 (lost)").arg(name);
    case objects::TrackState::Redetected: return FrameDisplay::tr("%1 (found)").arg(name);
    case objects::TrackState::Tracked: break;
  }
  return name;
}

/// A track's CamShift window on the depth grid, or carried at the track's depth into colour
/// camera `camera`'s image.
QPolygonF trackRing(const objects::TrackedObject& t, const Rig& rig, int camera) {
  cv::Point2f corners[4];
  t.ellipse.size.area() > 0 ? t.ellipse.points(corners) : cv::RotatedRect(cv::Point2f(t.box.x + 0.5f * t.box.width, t.box.y + 0.5f * t.box.height),
                                                                          cv::Size2f(t.box.size()), 0).points(corners);
  QPolygonF ring;
  for (const cv::Point2f& c : corners) {
    if (camera < 0) {
      ring << QPointF(c.x, c.y);
      continue;
    }
    const ColourCamera& cam = rig.colour[static_cast<size_t>(camera)];
    const Eigen::Vector3d p = cam.colourFromTof * rig.tof.unproject(Eigen::Vector2d(c.x, c.y), t.centroid.z());
    Eigen::Vector2d uv;
    if (!cam.camera.project(p, uv)) return {};
    ring << QPointF(uv.x(), uv.y());
  }
  return ring;
}

}  // namespace

void FrameDisplay::drawObjects2D() {
  QVector<widgets::FrameImageView::Outline> outlines;
  const bool open = hooks_.objectsOpen && hooks_.objectsOpen();
  const objects::FrameRecognition* shown = open ? s_.shownObjects() : nullptr;
  const objects::FrameTracks* tracks = open ? s_.shownTracks() : nullptr;
  const bool tofGrid = onToFGrid(stream());
  const int camera = paintedColourCamera();
  if (tracks && s_.recording && (tofGrid || camera >= 0)) {
    // Tracks instead of this frame's detections: what the tracker followed.
    for (const objects::TrackedObject& t : tracks->tracks) {
      widgets::FrameImageView::Outline outline;
      const QPolygonF ring = trackRing(t, s_.recording->rig(), tofGrid ? -1 : camera);
      if (ring.isEmpty() || (t.state == objects::TrackState::Lost && t.box.empty())) continue;
      outline.rings << ring;
      outline.colour = widgets::objectColour(static_cast<std::uint16_t>(t.classIndex + 1), t.id);
      outline.caption = trackCaption(t);
      outline.dashed = t.state == objects::TrackState::Lost;
      outlines << outline;
    }
  } else if (shown && s_.recording && (tofGrid || camera >= 0)) {
    for (const objects::SegmentedObject& o : shown->found.objects) {
      widgets::FrameImageView::Outline outline;
      for (const auto& contour : objects::objectOutline(o, s_.recording->rig(), tofGrid ? -1 : camera)) {
        QPolygonF ring;
        ring.reserve(static_cast<int>(contour.size()));
        for (const cv::Point& p : contour) ring << QPointF(p.x, p.y);
        outline.rings << ring;
      }
      if (outline.rings.isEmpty()) continue;
      outline.colour = widgets::objectColour(o.classId, o.id);
      outline.caption = widgets::objectCaption(o.id, QString::fromStdString(o.className), o.confidence);
      outlines << outline;
    }
  }
  imageView_->setOutlines(outlines);
}

void FrameDisplay::drawObjects3D() {
  std::vector<cv::Vec3f> from, to, tags;
  std::vector<cv::Vec3b> colours, tagColours;
  std::vector<QString> captions;
  const bool open = hooks_.objectsOpen && hooks_.objectsOpen();
  const objects::FrameRecognition* shown = open ? s_.shownObjects() : nullptr;
  const objects::FrameTracks* tracks = open ? s_.shownTracks() : nullptr;
  if (tracks) {
    // Each measured track's pose: its principal axes from the centroid (10, 6 and 4 cm).
    for (const objects::TrackedObject& t : tracks->tracks) {
      if (!t.measured) continue;
      const QColor c = widgets::objectColour(static_cast<std::uint16_t>(t.classIndex + 1), t.id);
      const cv::Vec3b bgr(static_cast<uchar>(c.blue()), static_cast<uchar>(c.green()), static_cast<uchar>(c.red()));
      const cv::Vec3f o(t.centroid.x(), t.centroid.y(), t.centroid.z());
      const float lengths[3] = {0.10f, 0.06f, 0.04f};
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3f end = t.centroid + lengths[k] * t.axes.col(k);
        from.push_back(o);
        to.emplace_back(end.x(), end.y(), end.z());
        colours.push_back(bgr);
      }
      tags.emplace_back(o[0], o[1] - 0.06f, o[2]);
      tagColours.push_back(bgr);
      captions.push_back(trackCaption(t));
    }
  } else if (shown) {
    for (const objects::SegmentedObject& o : shown->found.objects) {
      const QColor c = widgets::objectColour(o.classId, o.id);
      const cv::Vec3b bgr(static_cast<uchar>(c.blue()), static_cast<uchar>(c.green()), static_cast<uchar>(c.red()));
      float top = 1e9f;  // the caption floats over the box's highest corner (smallest y: up in the image)
      cv::Vec3f above;
      for (const auto& e : objects::boxEdgesOnTable(o, shown->found.plane)) {
        from.emplace_back(e.first.x(), e.first.y(), e.first.z());
        to.emplace_back(e.second.x(), e.second.y(), e.second.z());
        colours.push_back(bgr);
        for (const Eigen::Vector3f& p : {e.first, e.second})
          if (p.y() < top) top = p.y(), above = cv::Vec3f(o.boxCentre.x(), p.y() - 0.01f, o.boxCentre.z());
      }
      tags.push_back(above);
      tagColours.push_back(bgr);
      captions.push_back(widgets::objectCaption(o.id, QString::fromStdString(o.className), o.confidence));
    }
  }
  cloudView_->setLines(from, to, colours);
  cloudView_->setCaptions(tags, captions, tagColours);
}

bool FrameDisplay::colourOwnersDeferred(int camera) const {
  // A 4K image's map took 0.7-2 s on the GUI thread (a z-buffer over 8.3 million pixels, issue 19
  // item 5): while the frame's registration, which makes it too, is under way, it waits for that.
  return registrationPending_ && slowRegistration() && camera >= 0 &&
         (static_cast<size_t>(camera) >= colourOwners_.size() || colourOwners_[static_cast<size_t>(camera)].empty());
}

bool FrameDisplay::overlayShown() {
  const auto stream = static_cast<Stream>(baseStream_);
  const int colourCamera = paintedColourCamera();
  // On a big colour image the overlay follows with its map to the ToF pixels (colourArrived).
  if (colourCamera >= 0 && colourOwnersDeferred(colourCamera)) return false;
  return hooks_.labellingOpen() && (onToFGrid(stream) || colourCamera >= 0) && !basePicture_.empty() &&
         basePicture_.type() == CV_8UC3 && !s_.labels.empty() &&
         basePicture_.size() == (colourCamera >= 0 ? colourOwners(colourCamera).size() : s_.labels.size());
}

void FrameDisplay::refreshOverlay(const cv::Rect& changed, bool forestChanged) {
  const auto stream = this->stream();
  const bool forestMap = isForestMap(stream);
  // The picture under the overlay is the forest's own map, or is not the one kept: all of it again.
  if (!s_.frame || baseFrame_ != s_.frame.get() || baseStream_ != static_cast<int>(stream) || basePicture_.empty() ||
      (forestChanged && forestMap)) {
    refresh2D(false);
    return;
  }
  showOverlaid(changed);
}

void FrameDisplay::showOverlaid(const cv::Rect& changed) {
  const cv::Mat& picture = basePicture_;
  if (!overlayShown()) {
    overlayJob_.cancel();
    shownImage_ = picture.type() == CV_8UC3 && picture.total() > kSharedPicturePixels ? sharedBgrImage(picture) : widgets::toQImage(picture);
    shownOf_ = pictureSerial_;
    composed_.release();
    imageView_->setImage(shownImage_);
    return;
  }
  // Labels and the forest's prediction over any picture on the ToF grid.
  const auto stream = static_cast<Stream>(baseStream_);
  const int colourCamera = paintedColourCamera();
  const labels::ClassTable& classes = s_.classes();
  const bool forestMap = isForestMap(stream);
  cv::Mat pred = forestMap || !labelPanel_->showPrediction() ? cv::Mat() : s_.shownPrediction();  // a forest map is the forest's view itself
  if (pred.size() != s_.labels.size()) pred.release();
  // Painted labels where there are any, the prediction (at half the opacity) elsewhere; on a
  // colour image, those of the ToF pixel each colour pixel shows.
  imaging::OverlayLooks looks = labelLooks(classes, *labelPanel_);
  const cv::Mat owners = colourCamera >= 0 ? colourOwners(colourCamera) : cv::Mat();
  const cv::Rect whole(0, 0, picture.cols, picture.rows);
  // Only the region a stroke touched, where the picture shown is this one with its overlay.
  const cv::Rect region = changed & whole;
  const bool partial = !changed.empty() && composed_.size() == picture.size() && shownImage_.width() == picture.cols &&
                       shownImage_.height() == picture.rows && shownImage_.format() == QImage::Format_RGB888;
  if (partial && region.empty()) return;
  if (!partial && picture.total() > kSharedPicturePixels) {
    // A big picture (4K colour): composing its 8.3 million pixels and converting them took
    // 150-240 ms on the GUI thread. Nothing painted or predicted: shown as it is. Else composed
    // in the background, the picture as it is (or this frame's overlay before) shown meanwhile;
    // a stroke's region is then redrawn here (below), as on small pictures.
    if (shownOf_ != pictureSerial_) {  // another picture shown: this one as it is, meanwhile
      overlayJob_.cancel();
      shownImage_ = sharedBgrImage(picture);
      shownOf_ = pictureSerial_;
      composed_.release();
      imageView_->setImage(shownImage_);
    }
    if (pred.empty() && cv::countNonZero(s_.labels) == 0) {  // nothing to draw: the picture as it is
      overlayJob_.cancel();
      if (!composed_.empty()) {
        shownImage_ = sharedBgrImage(picture);
        composed_.release();
        imageView_->setImage(shownImage_);
      }
      return;
    }
    const cv::Mat labels = s_.labels.clone(), predicted = pred.clone();  // strokes write into s_.labels
    auto snapshot = std::make_shared<imaging::OverlayLooks>(labelLooksSnapshot(classes, *labelPanel_));
    struct Composed {
      cv::Mat bgr;
      QImage shown;
    };
    overlayJob_.submit(
        [picture, labels, predicted, owners, snapshot, whole] {
          Composed c;
          picture.copyTo(c.bgr);
          imaging::composeLabelOverlay(c.bgr, labels, predicted, owners, *snapshot, whole);
          c.shown = widgets::toQImage(c.bgr);
          return c;
        },
        [this, serial = pictureSerial_](Composed& c) {
          if (serial != pictureSerial_) return;  // another picture since
          composed_ = c.bgr;
          shownImage_ = c.shown;
          imageView_->setImage(shownImage_);
        },
        [](const QString& why) { qWarning("the labels overlay of a big picture was not composed: %s", qPrintable(why)); });
    return;
  }
  if (!partial) {
    picture.copyTo(composed_);
    imaging::composeLabelOverlay(composed_, s_.labels, pred, owners, looks, whole);
    shownImage_ = widgets::toQImage(composed_);
    shownOf_ = pictureSerial_;
    imageView_->setImage(shownImage_);
    return;
  }
  picture(region).copyTo(composed_(region));
  imaging::composeLabelOverlay(composed_, s_.labels, pred, owners, looks, region);
  // Into the shown image's own pixels (RGB), as toQImage converts the whole picture.
  cv::Mat shown(shownImage_.height(), shownImage_.width(), CV_8UC3, shownImage_.bits(), static_cast<size_t>(shownImage_.bytesPerLine()));
  cv::cvtColor(composed_(region), shown(region), cv::COLOR_BGR2RGB);
  imageView_->setImage(shownImage_, QRect(region.x, region.y, region.width, region.height));
}

void FrameDisplay::refresh3D() {
  if (!s_.frame || !s_.recording) return;
  const auto mode = colouring();
  cv::Mat colours;
  switch (mode) {
    case CloudColouring::RegisteredColour:
      // The view keeps its cloud until the colour arrives, if that cloud is of this recording
      // (a frame before, while scrubbing); another recording's would stay on screen as this
      // one's: this one's depth colours meanwhile.
      // Frames whose colour takes seconds to register (4K colour, 1280x720 depth) show their
      // points in depth colours meanwhile: while scrubbing, the cloud keeps up with the frame.
      if (registrationPending_ && cloudOf_ == s_.recording->folder() && !slowRegistration()) return;
      colours = registeredColour_.empty() || registrationPending_ ? imaging::renderDepth(s_.frame->depth, imaging::percentileWindow(s_.frame->depth))
                                                                   : registeredColour_;
      break;
    case CloudColouring::Depth: colours = imaging::renderDepth(s_.frame->depth, imaging::percentileWindow(s_.frame->depth)); break;
    case CloudColouring::Amplitude:
      if (!s_.frame->amplitude.empty()) colours = imaging::renderGrey(s_.frame->amplitude, imaging::percentileWindow(s_.frame->amplitude));
      break;
    case CloudColouring::GroundTruth:
      colours = s_.frame->groundTruth.empty() ? cv::Mat() : imaging::renderLabels(s_.frame->groundTruth, s_.recording->info().classes);
      break;
    case CloudColouring::Prediction:
    case CloudColouring::Uncertainty: {
      const cv::Mat pred = s_.shownPrediction();
      if (pred.empty() || pred.size() != s_.frame->depth.size() || !s_.forest.model) {
        colours = cv::Mat(s_.frame->depth.size(), CV_8UC3, cv::Scalar(128, 128, 128));  // no forest for this frame yet
        break;
      }
      colours = mode == CloudColouring::Prediction
                    ? imaging::renderLabels(pred, s_.classes())
                    : imaging::renderUncertainty(s_.forest.entropy, s_.forest.model->classCount(), cv::Vec3b(128, 128, 128));
      if (mode == CloudColouring::Prediction)  // classes unticked in the Labels panel stay grey here too
        for (std::uint16_t id : labelPanel_->hiddenClasses()) colours.setTo(cv::Scalar(128, 128, 128), pred == id);
      break;
    }
  }
  // While painting in 3D, the painted labels over whatever the points are coloured by, as in 2D.
  if (cloudShowsLabels() && !s_.labels.empty() && colours.size() == s_.labels.size() && colours.type() == CV_8UC3 &&
      mode != CloudColouring::GroundTruth && mode != CloudColouring::Prediction) {
    imaging::OverlayLooks looks = labelLooks(s_.classes(), *labelPanel_);
    colours = colours.clone();
    imaging::composeLabelOverlay(colours, s_.labels, cv::Mat(), cv::Mat(), looks, cv::Rect(0, 0, colours.cols, colours.rows));
  }
  const bool preprocessed = preprocess_->showIn3D() && !preprocessedPoints_.empty();
  cloudView_->setCloud(preprocessed ? preprocessedPoints_ : s_.points, colours);
  cloudOf_ = s_.recording->folder();
  drawObjects3D();
}

bool FrameDisplay::slowRegistration() const {
  if (!s_.recording) return false;
  const Rig& rig = s_.recording->rig();
  bool big = static_cast<long long>(rig.tof.width()) * rig.tof.height() > widgets::PointCloudView::kSynchronousCloudPixels;
  for (const ColourCamera& c : rig.colour) big = big || static_cast<std::size_t>(c.camera.width()) * c.camera.height() > kSharedPicturePixels;
  return big;
}

void FrameDisplay::onHover(QPoint pixel) {
  const auto stream = this->stream();
  if (!s_.frame || pixel.x() < 0) {
    hoverLabel_->clear();
    imageView_->setMarker(QPoint(-1, -1));
    cloudView_->setMarker(cv::Vec3f(NAN, NAN, NAN));
    Q_EMIT hoveredToFPixel(QPoint(-1, -1));
    return;
  }
  imageView_->setMarker(pixel);
  if (const double metres = labelPanel_->brushRadiusMetres(); metres > 0 && imageView_->paintMode() &&
                                                               labelPanel_->tool() != widgets::LabelTool::Fill &&
                                                               labelPanel_->tool() != widgets::LabelTool::Polygon) {
    const int onTof = labels::surfaceBrushPixels(s_.points, tofPixelUnder(pixel), metres);
    imageView_->setBrushRadius(std::max(0, static_cast<int>(std::lround(onTof * viewPixelsPerToFPixel()))));
  }
  if (!hooks_.polygonInProgress()) Q_EMIT clearMessage();  // a passing message would hide the readout
  if (!onToFGrid(stream)) {
    const cv::Mat& img = s_.frame->colour.at(static_cast<size_t>(std::max(0, streamChoice().camera)));
    const cv::Vec3b c = img.at<cv::Vec3b>(pixel.y(), pixel.x());
    QString text = tr("colour pixel (%1, %2)  RGB %3 %4 %5").arg(pixel.x()).arg(pixel.y()).arg(c[2]).arg(c[1]).arg(c[0]);
    // With the rig's calibration: the ToF pixel shown there, its point and its label.
    cv::Vec3f marker(NAN, NAN, NAN);
    // Hovering waits for a big image's map (made with the frame's colour); painting does not.
    const int painted = paintedColourCamera();
    const bool mapReady = painted >= 0 && (imageView_->paintMode() || !colourOwnersDeferred(painted));
    const cv::Point under = mapReady ? tofPixelUnder(pixel) : cv::Point(-1, -1);
    Q_EMIT hoveredToFPixel(QPoint(under.x, under.y));
    if (const cv::Point t = under; t.x >= 0) {
      marker = s_.points.at<cv::Vec3f>(t.y, t.x);
      text += tr("  shows ToF pixel (%1, %2) at %3 m").arg(t.x).arg(t.y).arg(marker[2], 0, 'f', 3);
      if (!s_.labels.empty() && s_.labels.size() == s_.points.size())
        if (const labels::ClassInfo* l = s_.classes().find(s_.labels.at<std::uint16_t>(t.y, t.x)))
          text += tr("  labelled %1").arg(fromStd(l->name));
    }
    hoverLabel_->setText(text);
    if (!hooks_.strokeInProgress()) cloudView_->setMarker(marker);
    return;
  }
  Q_EMIT hoveredToFPixel(pixel);
  const float d = s_.frame->depth.at<float>(pixel.y(), pixel.x());
  const cv::Vec3f p = s_.points.at<cv::Vec3f>(pixel.y(), pixel.x());
  QString text = s_.frame->amplitude.empty()  // RGB-D recordings have none
                     ? tr("pixel (%1, %2)").arg(pixel.x()).arg(pixel.y())
                     : tr("pixel (%1, %2)  amplitude %3").arg(pixel.x()).arg(pixel.y()).arg(s_.frame->amplitude.at<std::uint16_t>(pixel.y(), pixel.x()));
  if (std::isfinite(d))
    text += tr("  depth %1 m  point (%2, %3, %4) m").arg(d, 0, 'f', 3).arg(p[0], 0, 'f', 3).arg(p[1], 0, 'f', 3).arg(p[2], 0, 'f', 3);
  else
    text += tr("  depth invalid");
  if (!s_.shownPrediction().empty() && s_.forest.model && !s_.forest.posterior.empty() && s_.forest.posterior.channels() == s_.forest.model->classCount() &&
      pixel.x() < s_.forest.posterior.cols && pixel.y() < s_.forest.posterior.rows) {
    // The forest's posterior at the pixel, most likely classes first.
    const float* post = s_.forest.posterior.ptr<float>(pixel.y()) + static_cast<size_t>(s_.forest.model->classCount()) * pixel.x();
    std::vector<int> order(static_cast<size_t>(s_.forest.model->classCount()));
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int i, int j) { return post[i] > post[j]; });
    QString best;
    for (size_t k = 0; k < std::min<size_t>(3, order.size()) && post[order[k]] > 0; ++k)
      best += QString("%1%2 %3").arg(k ? ", " : "").arg(fromStd(s_.forest.model->classes.classes()[static_cast<size_t>(order[k])].name)).arg(post[order[k]], 0, 'f', 2);
    if (!best.isEmpty()) text += tr("  forest: %1 (entropy %2 bits)").arg(best).arg(s_.forest.entropy.at<float>(pixel.y(), pixel.x()), 0, 'f', 2);
    labelPanel_->setHoverPosterior(std::vector<float>(post, post + s_.forest.model->classCount()), s_.forest.model->classes.classes());
  } else {
    labelPanel_->setHoverPosterior({}, {});
  }
  if (stream == Stream::PreprocessedDepth && !removed_.empty()) {
    switch (static_cast<preprocess::Removed>(removed_.at<unsigned char>(pixel.y(), pixel.x()))) {
      case preprocess::Removed::LowAmplitude: text += tr("  removed: low amplitude"); break;
      case preprocess::Removed::JumpEdge: text += tr("  removed: jump edge"); break;
      default: break;
    }
  }
  if (!s_.frame->groundTruth.empty()) {
    if (const labels::ClassInfo* c = s_.recording->info().classes.find(s_.frame->groundTruth.at<std::uint16_t>(pixel.y(), pixel.x())))
      text += tr("  class %1").arg(fromStd(c->name));
  }
  hoverLabel_->setText(text);
  // Each marker move re-renders the 3D view (milliseconds on software OpenGL); while a stroke
  // is painted the 2D view has the user's eye, and the marker catches up at the next hover.
  if (!hooks_.strokeInProgress()) cloudView_->setMarker(p);
}
}  // namespace tof::workbench
