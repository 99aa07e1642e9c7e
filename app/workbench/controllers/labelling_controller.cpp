#include "app/workbench/controllers/labelling_controller.h"

#include <QAbstractButton>
#include <QAction>
#include <QWidget>
#include <QColor>
#include <QCoreApplication>
#include <QPointer>
#include <QStringList>
#include <QUndoStack>
#include <cmath>
#include <set>
#include <utility>
#include <opencv2/imgproc.hpp>

#include "app/workbench/controllers/frame_display.h"
#include "app/workbench/workbench_state.h"
#include "core/edit/label_edits.h"
#include "core/error/errors.h"
#include "core/imaging/colour_map.h"
#include "core/io/recording.h"
#include "core/labels/label_edit.h"
#include "core/project/class_edits.h"
#include "core/project/label_recovery.h"
#include "core/project/label_store.h"
#include "core/project/project.h"
#include "core/session/project_session.h"
#include "widgets/common/core_error_text.h"
#include "widgets/common/edit_command.h"
#include "widgets/common/task_scheduler.h"
#include "widgets/common/thread_handoff.h"
#include "widgets/labelling/label_panel.h"
#include "widgets/views/frame_image_view.h"
#include "widgets/views/point_cloud_view.h"

namespace tof::workbench {
namespace {

QString fromStd(const std::string& s) { return QString::fromStdString(s); }

/// What a core call threw, for the user.
QString errorText(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return widgets::coreErrorText(x);
  } catch (...) {
    return QStringLiteral("?");
  }
}

/// The label store's writer in the workbench: the TaskScheduler's writing lane (PNG encoding and
/// fsync off the GUI thread, one writer thread keeping the order of the edits), each `done` back
/// on the GUI thread.
class LaneWriter final : public project::LabelWriter {
 public:
  explicit LaneWriter(widgets::TaskScheduler* tasks) : tasks_(tasks) {}
  void post(std::function<void()> work, std::function<void()> done) override {
    tasks_->write([work = std::move(work), done = std::move(done)] {
      work();
      widgets::postTo(qApp, done);
    });
  }
  void wait() override {
    if (tasks_->pendingWrites() > 0) tasks_->drainWrites(-1);
  }

 private:
  widgets::TaskScheduler* tasks_;
};

/// The smallest rectangle around the pixels of a label image `cols` wide (row-major indices).
cv::Rect boundsOf(const std::vector<int>& pixels, int cols) {
  if (pixels.empty() || cols <= 0) return {};
  int x0 = cols, x1 = -1, y0 = pixels.front() / cols, y1 = y0;
  for (const int i : pixels) {
    const int y = i / cols, x = i - y * cols;
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

}  // namespace

LabellingController::LabellingController(WorkbenchState& state, FrameDisplay* display, widgets::LabelPanel* panel, QUndoStack* undo,
                                         widgets::TaskScheduler* tasks, std::function<bool()> labellingOpen, QObject* parent)
    : QObject(parent),
      s_(state),
      display_(display),
      labelPanel_(panel),
      undo_(undo),
      labellingOpen_(std::move(labellingOpen)),
      writer_(std::make_unique<LaneWriter>(tasks)) {
  connect(display_->imageView(), &widgets::FrameImageView::strokePoint, this, &LabellingController::onStrokePoint);
  connect(display_->imageView(), &widgets::FrameImageView::strokeFinished, this, &LabellingController::onStrokeFinished);
  connect(display_->cloudView(), &widgets::PointCloudView::pointPicked, this, &LabellingController::onPointPicked);
  connect(display_->cloudView(), &widgets::PointCloudView::pickFinished, this, &LabellingController::onStrokeFinished);
  connect(display_, &FrameDisplay::paint3DToggled, this, &LabellingController::updatePaintMode);
  connect(labelPanel_, &widgets::LabelPanel::toolChanged, this, &LabellingController::updatePaintMode);
  connect(labelPanel_, &widgets::LabelPanel::addClassRequested, this, [this](const QString& name) {
    const labels::Rgb c = labels::distinctClassColour(s_.project ? s_.project->classes.size() : 0);  // far from the others' colours
    addClass(name, QColor(c.r, c.g, c.b));
  });
  connect(labelPanel_, &widgets::LabelPanel::renameClassRequested, this, &LabellingController::renameClass);
  connect(labelPanel_, &widgets::LabelPanel::recolourClassRequested, this, &LabellingController::recolourClass);
  connect(labelPanel_, &widgets::LabelPanel::mergeClassRequested, this, &LabellingController::mergeClass);
  connect(labelPanel_, &widgets::LabelPanel::moveClassRequested, this, [this](std::uint16_t id, int index) {
    if (moveClass(id, index)) labelPanel_->chooseClassRow(index);  // the moved class stays chosen
  });
}

LabellingController::~LabellingController() = default;

void LabellingController::setPolygonKeys(std::vector<QAction*> keys) {
  polygonKeys_ = std::move(keys);
  for (QAction* a : polygonKeys_) a->setEnabled(!polygon_.isEmpty());
}

void LabellingController::addPaintingKeys(QWidget* window, std::function<bool()> open, std::function<void()> train) {
  for (int k = 0; k < 9; ++k) {
    auto* a = new QAction(window);
    a->setShortcut(QKeySequence(Qt::Key_1 + k));
    connect(a, &QAction::triggered, this, [this, k, open] {
      if (open()) labelPanel_->chooseClassRow(k);
    });
    window->addAction(a);
  }
  auto key = [this, window, open](QKeySequence seq, std::function<void()> fn) {
    auto* a = new QAction(window);
    a->setShortcut(seq);
    connect(a, &QAction::triggered, this, [fn, open] {
      if (open()) fn();
    });
    window->addAction(a);
    return a;
  };
  key(QKeySequence(Qt::Key_BracketLeft), [this] { labelPanel_->setBrushRadius(labelPanel_->brushRadius() - 1); });
  key(QKeySequence(Qt::Key_BracketRight), [this] { labelPanel_->setBrushRadius(labelPanel_->brushRadius() + 1); });
  key(QKeySequence(Qt::Key_T), train);
  // Enter and Esc belong to the polygon only while one is drawn (spin boxes and lists keep them otherwise).
  setPolygonKeys({key(QKeySequence(Qt::Key_Return), [this] { closePolygon(); }),
                  key(QKeySequence(Qt::Key_Enter), [this] { closePolygon(); }),
                  key(QKeySequence(Qt::Key_Escape), [this] { cancelPolygon(); })});
  for (auto [k, name] : {std::pair{Qt::Key_B, "brushTool"}, std::pair{Qt::Key_E, "eraserTool"}, std::pair{Qt::Key_G, "fillTool"},
                         std::pair{Qt::Key_P, "polygonTool"}})
    key(QKeySequence(k), [this, n = QString(name)] {
      if (auto* b = labelPanel_->findChild<QAbstractButton*>(n)) b->click();
    });
}

QString LabellingController::sessionOpened(bool journal) {
  project::LabelStore& store = s_.session->labels();
  QPointer<LabellingController> self(this);
  store.onWriteFailed([self](const project::LabelStore::Key&, const std::exception_ptr& e) {
    // The labels stay in memory (and on the undo stack); the next edit of the frame tries again.
    if (!self) return;
    const QString message = errorText(e);
    Q_EMIT self->message(tr("Labels not saved: %1").arg(message), 15000);
    Q_EMIT self->writeFailed(message);
  });
  if (!journal) return {};
  // The journal of the project open before (perhaps this one, reopened) was closed after its
  // writes (ProjectController::openPath), so that its checkpoints ran.
  const project::LabelStore::JournalOpening o = store.openJournal();
  QStringList said;
  if (o.recoveryFailed) {
    said << tr("The label journal could not be applied: %1. It is kept as it was; the labels on disk are unchanged.")
                .arg(errorText(o.recoveryFailed));
    return said.join(' ');  // a new journal would set it aside: it waits for the next open
  }
  const project::LabelRecovery& r = o.recovery;
  if (r.recovered()) {
    QStringList where;
    for (const auto& [id, frames] : r.frames) {
      QStringList numbers;
      for (std::size_t i = 0; i < frames.size() && i < 8; ++i) numbers << QString::number(frames[i]);
      if (frames.size() > 8) numbers << QStringLiteral("...");
      where << tr("frame(s) %1 of %2", "", static_cast<int>(frames.size())).arg(numbers.join(", "), fromStd(id));
    }
    said << tr("Recovered painting that was not saved when the workbench stopped: %n edit(s) on %1. It is saved now.", "",
               static_cast<int>(r.edits))
                .arg(where.join("; "));
  }
  if (!r.keptAside.empty())
    said << tr("Some of the label journal could not be applied (%1); it is kept as %2.")
                .arg(fromStd(r.problem.empty() && !r.skipped.empty() ? r.skipped.front() : r.problem), fromStd(r.keptAside));
  if (o.journalFailed)
    said << tr("Crash-safe labelling is off: %1. Labels are still saved after each stroke.").arg(errorText(o.journalFailed));
  return said.join(' ');
}

void LabellingController::journal(const labels::LabelEdit& edit, bool undo, cv::Size grid) {
  if (!s_.session) return;
  // A journal that cannot be written is off from here: painting goes on, each stroke still saved when it ends.
  if (const std::exception_ptr e = s_.session->labels().journal(s_.recordingId(), edit, undo, grid))
    Q_EMIT message(tr("Crash-safe labelling is off: %1. Labels are still saved after each stroke.").arg(errorText(e)), 15000);
}

void LabellingController::frameShown(int index) {
  s_.labels.release();
  s_.labelsReadable = false;
  if (!s_.project) return;
  try {
    s_.labels = labelsOf(index);
    s_.labelsReadable = true;
  } catch (const Error& e) {
    Q_EMIT message(tr("Labels of this frame cannot be read (%1); painting is off so nothing overwrites them").arg(widgets::coreErrorText(e)), 15000);
  }
}

void LabellingController::releaseRecording() {
  onStrokeFinished();  // a stroke belongs to the frame it was painted on
  if (s_.session) s_.session->labels().forgetAll();  // what is still being written is read from memory until it is on disk
}

bool LabellingController::hasPaintedLabels(int frame) {
  return s_.session && s_.session->labels().hasPainted(s_.recordingId(), frame);
}


void LabellingController::updatePaintMode() {
  const auto stream = display_->stream();
  const bool canPaint = s_.project && s_.labelsReadable && !editsWait() && s_.projectReadOnly.empty();
  labelPanel_->setEnabledForPainting(
      canPaint,
      s_.project && !s_.projectReadOnly.empty()
          ? tr("This project's folder cannot be written (%1): nothing painted could be saved. File > Save Project As "
               "makes a copy you can paint in.")
                .arg(fromStd(s_.projectReadOnly))
      : s_.project && s_.recording && editsWait()
          ? tr("The label files are being rewritten (a class edit, or a copy of the project); painting is back when that is done.")
      : s_.project ? (s_.recording ? tr("The labels of this frame cannot be read; see the status bar.")
                             : tr("Add a recording to the project to paint on it (File > Add Recording to Project)."))
               : tr("Labels belong to a project: make one for this recording (one click below), open a project, or File > New Project."),
      !s_.project && s_.recording, s_.project && !s_.recording);
  display_->imageView()->setPaintMode(labellingOpen_() && canPaint && (onToFGrid(stream) || display_->paintedColourCamera() >= 0));
  display_->paint3D()->setEnabled(labellingOpen_() && canPaint);
  display_->cloudView()->setPaintMode(display_->paint3D()->isEnabled() && display_->paint3D()->isChecked());
  const widgets::LabelTool tool = labelPanel_->tool();
  if (tool != widgets::LabelTool::Polygon) cancelPolygon();
  // A brush in centimetres gets its outline from the depth under the cursor (onHover).
  const bool pointTool = tool == widgets::LabelTool::Fill || tool == widgets::LabelTool::Polygon;
  if (pointTool || labelPanel_->brushRadiusMetres() <= 0)
    display_->imageView()->setBrushRadius(pointTool ? 0 : static_cast<int>(std::lround(labelPanel_->brushRadius() * display_->viewPixelsPerToFPixel())));
}

void LabellingController::onStrokePoint(QPoint pixel, bool first) { strokeAt(pixel, first, display_->paintedColourCamera()); }

void LabellingController::onPointPicked(QPoint tofPixel, bool first) {
  if (labelPanel_->tool() == widgets::LabelTool::Polygon) {
    if (first) Q_EMIT message(tr("The polygon tool draws in the 2D view; in 3D use the brush, eraser or fill"), 5000);
    return;
  }
  strokeAt(tofPixel, first, -1);
  display_->refresh3D();
}

void LabellingController::strokeAt(QPoint pixel, bool first, int colourCamera) {
  if (s_.labels.empty() || !s_.labelsReadable) return;
  const widgets::LabelTool tool = labelPanel_->tool();
  const std::uint16_t value = tool == widgets::LabelTool::Eraser ? labels::kUnlabelled : labelPanel_->currentClass();
  if (tool != widgets::LabelTool::Eraser && value == labels::kUnlabelled) {
    Q_EMIT message(tr("Choose a class to paint first"), 4000);
    return;
  }
  const cv::Point p(pixel.x(), pixel.y());
  // On a colour image (colourCamera >= 0) labels land on the ToF pixels shown there.
  auto onTofGrid = [&](QPoint q) { return colourCamera < 0 ? cv::Point(q.x(), q.y()) : display_->tofPixelUnder(q); };
  const cv::Size viewSize = colourCamera < 0 ? s_.labels.size() : display_->colourOwners(colourCamera).size();
  if (tool == widgets::LabelTool::Polygon) {
    if (!first || p.x < 0 || p.y < 0 || p.x >= viewSize.width || p.y >= viewSize.height) return;
    // A click on (or next to) the first corner closes the polygon.
    if (polygon_.size() >= 3 && std::abs(p.x - polygon_.front().x()) <= 1 && std::abs(p.y - polygon_.front().y()) <= 1) {
      closePolygon();
      return;
    }
    polygon_.push_back(pixel);
    display_->imageView()->setPolygon(polygon_);
    for (QAction* a : polygonKeys_) a->setEnabled(true);
    Q_EMIT message(tr("Polygon: %n corner(s); click the first corner or press Enter to fill, Esc to cancel", "",
                                static_cast<int>(polygon_.size())),
                             6000);
    return;
  }
  if (tool == widgets::LabelTool::Fill) {
    if (!first) return;
    labels::LabelEdit e = labels::surfaceFill(s_.labels, s_.points, onTofGrid(pixel), labelPanel_->fillToleranceM(), value);
    e.frame = s_.shownFrame;
    if (e.empty()) {
      Q_EMIT message(tr("Nothing to fill here (no depth, or already this class)"), 4000);
      return;
    }
    journal(e, false, s_.labels.size());
    pushEdit(std::move(e));
    return;
  }
  if (first || !stroke_) {
    stroke_ = std::make_unique<labels::LabelEdit>();
    stroke_->frame = s_.shownFrame;
    strokePath_ = {p};
  }
  const std::vector<cv::Point> segment = {strokePath_.back(), p};
  strokePath_.push_back(p);
  const double metres = labelPanel_->brushRadiusMetres();
  labels::LabelEdit part;
  if (colourCamera < 0) {
    part = metres > 0 ? labels::paintSurfaceStroke(s_.labels, s_.points, segment, metres, value)
                      : labels::paintStroke(s_.labels, segment, labelPanel_->brushRadius(), value);
  } else if (metres > 0) {
    // The ball brush around the points the colour pixels show.
    std::vector<cv::Point> onTof;
    for (const cv::Point& q : segment)
      if (const cv::Point t = onTofGrid(QPoint(q.x, q.y)); t.x >= 0) onTof.push_back(t);
    if (!onTof.empty()) part = labels::paintSurfaceStroke(s_.labels, s_.points, onTof, metres, value);
  } else {
    // The brush drawn on the colour image, at the size it has on the ToF grid.
    const cv::Mat& owners = display_->colourOwners(colourCamera);
    cv::Mat mask = cv::Mat::zeros(owners.size(), CV_8UC1);
    const int r = static_cast<int>(std::lround((labelPanel_->brushRadius() + 0.5) * display_->viewPixelsPerToFPixel()));
    cv::line(mask, segment.front(), segment.back(), cv::Scalar(255), 2 * r + 1);
    cv::circle(mask, segment.back(), r, cv::Scalar(255), cv::FILLED);
    part = labels::labelThroughOwners(s_.labels, owners, mask, value);
  }
  part.frame = s_.shownFrame;
  journal(part, false, s_.labels.size());  // each piece of the stroke as it is painted
  stroke_->pixels.insert(stroke_->pixels.end(), part.pixels.begin(), part.pixels.end());
  stroke_->before.insert(stroke_->before.end(), part.before.begin(), part.before.end());
  stroke_->after.insert(stroke_->after.end(), part.after.begin(), part.after.end());
  // Only where the brush changed labels; on a colour image all of it (its pixels are not the grid's).
  if (!part.empty()) display_->refreshOverlay(colourCamera < 0 ? boundsOf(part.pixels, s_.labels.cols) : cv::Rect());
}

void LabellingController::closePolygon() {
  if (polygon_.isEmpty()) return;
  if (polygon_.size() < 3 || s_.labels.empty() || !s_.labelsReadable) {
    Q_EMIT message(tr("A polygon needs at least three corners"), 4000);
    return;
  }
  const std::uint16_t value = labelPanel_->currentClass();
  if (value == labels::kUnlabelled) {
    Q_EMIT message(tr("Choose a class to paint first"), 4000);
    return;
  }
  std::vector<cv::Point> corners;
  for (const QPoint& c : polygon_) corners.emplace_back(c.x(), c.y());
  cancelPolygon();
  labels::LabelEdit e;
  if (const int camera = display_->paintedColourCamera(); camera >= 0) {
    const cv::Mat& owners = display_->colourOwners(camera);
    cv::Mat shape(owners.size(), CV_16UC1, cv::Scalar(0));
    labels::fillPolygon(shape, corners, 1);
    e = labels::labelThroughOwners(s_.labels, owners, shape != 0, value);
  } else {
    e = labels::fillPolygon(s_.labels, corners, value);
  }
  e.frame = s_.shownFrame;
  if (e.empty()) {
    Q_EMIT message(tr("The polygon holds no pixel of another class"), 4000);
    return;
  }
  journal(e, false, s_.labels.size());
  pushEdit(std::move(e));
}

void LabellingController::cancelPolygon() {
  polygon_.clear();
  display_->imageView()->setPolygon(polygon_);
  for (QAction* a : polygonKeys_) a->setEnabled(false);
}

void LabellingController::onStrokeFinished() {
  if (!stroke_) return;
  labels::LabelEdit e = std::move(*stroke_);
  stroke_.reset();
  if (!e.empty()) pushEdit(std::move(e));
}

void LabellingController::pushEdit(labels::LabelEdit edit) {
  const QString what = labelPanel_->tool() == widgets::LabelTool::Eraser ? tr("Erase %n pixel(s)", "", static_cast<int>(edit.pixels.size()))
                                                                         : tr("Label %n pixel(s)", "", static_cast<int>(edit.pixels.size()));
  const cv::Rect changed = display_->paintedColourCamera() < 0 ? boundsOf(edit.pixels, s_.labels.cols) : cv::Rect();
  undo_->push(new widgets::EditCommand(std::make_unique<edit::PaintEdit>(*this, s_.recordingIndex, std::move(edit), what.toStdString()), what));
  saveFrameLabels();
  display_->refreshOverlay(changed);
  if (display_->cloudShowsLabels()) display_->refresh3D();
  Q_EMIT labelsEdited();
}

cv::Mat LabellingController::labelsOf(int frame) {
  const auto& camera = s_.recording->rig().tof;
  return s_.session->labels().labels(s_.recordingId(), frame, cv::Size(camera.width(), camera.height()));
}

void LabellingController::saveLabelsInBackground(int frame, const cv::Mat& labels) {
  // Once written, the journal's records up to here are in the label files (the frame shown holds
  // every piece of a stroke; with a stroke in progress another frame may not yet).
  s_.session->labels().write(s_.recordingId(), frame, labels, !stroke_);
}

void LabellingController::rewriteLabelsOfAnotherRecording(int recording, const labels::LabelEdit& edit, bool undo) {
  // Read, changed and written on the writing lane, after every write before it: no file is read
  // on the GUI thread, and a recording that is not shown is not opened here.
  const project::Project& project = *s_.project;
  const std::string id = recording < 0 ? project.removedRecordings[static_cast<size_t>(-1 - recording)].id
                                       : project.recordings[static_cast<size_t>(recording)].id;
  QPointer<LabellingController> self(this);
  s_.session->labels().editOnDisk(id, edit, undo, [self, frame = edit.frame](std::exception_ptr problem) {
    if (!self) return;
    if (!problem)
      Q_EMIT self->message(tr("Changed the labels of frame %1").arg(frame), 4000);
    else
      Q_EMIT self->message(tr("Undo failed: %1").arg(errorText(problem)), 15000);
  });
}

void LabellingController::saveFrameLabels() {
  if (!s_.project || s_.labels.empty()) return;
  saveLabelsInBackground(s_.shownFrame, s_.labels);
}

void LabellingController::applyLabelEdit(int recording, const labels::LabelEdit& edit, bool undo) {
  if (editsWait()) {  // after the class edit being written (or the project copied): edits stay in their order
    afterClassEdit_.push_back([this, recording, edit, undo] { applyLabelEdit(recording, edit, undo); });
    return;
  }
  // recording >= 0: the project's; < 0: removedRecordings[-1 - recording] (class edits reach them).
  if (!s_.project || recording >= static_cast<int>(s_.project->recordings.size()) ||
      -1 - recording >= static_cast<int>(s_.project->removedRecordings.size()))
    return;
  const bool shown = s_.recording && recording == s_.recordingIndex;
  if (shown && edit.frame == s_.shownFrame && !s_.labels.empty()) {
    journal(edit, undo, s_.labels.size());
    labels::applyEdit(s_.labels, edit, undo);
    saveFrameLabels();
    display_->refreshOverlay(display_->paintedColourCamera() < 0 ? boundsOf(edit.pixels, s_.labels.cols) : cv::Rect());
    if (display_->cloudShowsLabels()) display_->refresh3D();
  } else {
    try {
      if (shown) {  // another frame of this recording: its cached labels
        cv::Mat l = labelsOf(edit.frame);
        journal(edit, undo, l.size());
        labels::applyEdit(l, edit, undo);
        saveLabelsInBackground(edit.frame, l);
      } else {
        rewriteLabelsOfAnotherRecording(recording, edit, undo);
        return;  // Live mode: the shown recording's labels did not change
      }
      Q_EMIT message(tr("Changed the labels of frame %1").arg(edit.frame), 4000);
    } catch (const Error& e) {
      Q_EMIT message(tr("Undo failed: %1").arg(widgets::coreErrorText(e)), 15000);
    } catch (const std::out_of_range&) {
      Q_EMIT message(tr("Undo failed: the recording is no longer in the project"), 15000);
    }
  }
  Q_EMIT labelsEdited();
}

void LabellingController::setClassTable(const labels::ClassTable& classes) {
  if (editsWait()) {  // an undo of a table edit after the merge being undone: in their order
    afterClassEdit_.push_back([this, classes] { setClassTable(classes); });
    return;
  }
  if (!s_.session) return;
  try {
    s_.session->setClasses(classes);
  } catch (const Error& e) {
    Q_EMIT message(tr("Classes not saved: %1").arg(widgets::coreErrorText(e)), 15000);
    Q_EMIT writeFailed(widgets::coreErrorText(e));
  }
  showClassTable(classes);
}

void LabellingController::showClassTable(const labels::ClassTable& classes) {
  s_.project->classes = classes;
  labelPanel_->setClasses(classes);
  Q_EMIT classTableChanged();
}

bool LabellingController::changeClasses(const labels::ClassTable& table, const QString& what) {
  const labels::ClassTable before = s_.project->classes;
  setClassTable(table);
  undo_->push(new widgets::EditCommand(std::make_unique<edit::ClassTableEdit>(*this, before, table, what.toStdString()), what));
  display_->refresh2D(false);
  return true;
}

bool LabellingController::refuseWhileClassEditRuns(const QString& title) {
  if (!editsWait()) return false;
  Q_EMIT failed(title, tr("A class edit is still being written to the label files; try again in a moment."));
  return true;
}

void LabellingController::runClassEdit(const QString& title, std::function<project::ClassEdit(const project::Project&, const JobControl&)> edit,
                                       std::function<void(const project::ClassEdit&)> done) {
  // Off the GUI thread, on the writing lane: after every label write posted before it, and
  // before any after it. Painting is off meanwhile; edits and undos wait (afterClassEdit_).
  classEditRunning_ = true;
  Q_EMIT classEditRunningChanged(true);
  updatePaintMode();
  QPointer<LabellingController> self(this);
  s_.session->runClassEdit(std::move(edit), [self, title, folder = s_.project->folder, done](const project::ClassEdit& result, std::exception_ptr problem) {
    if (!self) return;
    self->classEditRunning_ = false;
    Q_EMIT self->classEditRunningChanged(false);
    if (self->s_.project && self->s_.project->folder == folder) {
      if (!problem)
        done(result);
      else
        Q_EMIT self->failed(title, errorText(problem));  // no file changed
    }
    self->updatePaintMode();
    Q_EMIT self->classEditFinished(!problem);
    if (self->held_) return;  // the edits that waited run when the hold ends
    auto queued = std::move(self->afterClassEdit_);
    self->afterClassEdit_.clear();
    // Another project is open now: the edits that waited were for the one closed (its files are
    // as the last finished edit left them, each one whole).
    if (!self->s_.project || self->s_.project->folder != folder) queued.clear();
    for (auto& f : queued) f();
  });
}

void LabellingController::holdEdits(bool hold) {
  held_ = hold;
  updatePaintMode();
  if (hold || classEditRunning_) return;
  auto queued = std::move(afterClassEdit_);
  afterClassEdit_.clear();
  for (auto& f : queued) f();
}

void LabellingController::applyToCachedFrames(const project::ClassEdit& edit, bool undo) {
  // The label files are written; the frames in memory follow (the shown frame's s_.labels shares
  // the store's pixels).
  const project::LabelStore::Key shown{s_.recordingId(), s_.shownFrame};
  bool shownFrameChanged = false;
  for (const project::LabelStore::Key& k : s_.session->labels().applyToMemory(edit, undo)) shownFrameChanged |= k == shown;
  showClassTable(undo ? edit.before : edit.after);
  display_->refresh2D(false);
  if (shownFrameChanged && display_->cloudShowsLabels()) display_->refresh3D();
  Q_EMIT labelsEdited();
}

void LabellingController::applyClassEdit(const project::ClassEdit& edit, bool undo) {
  if (editsWait()) {
    afterClassEdit_.push_back([this, edit, undo] { applyClassEdit(edit, undo); });
    return;
  }
  if (!s_.project) return;
  runClassEdit(tr("Classes"),
               [edit, undo](const project::Project& p, const JobControl& job) {
                 tof::project::applyClassEdit(p, edit, undo, job);
                 return edit;
               },
               [this, undo](const project::ClassEdit& e) { applyToCachedFrames(e, undo); });
}

bool LabellingController::editClasses(const QString& title, const QString& undoText, const std::function<void(labels::ClassTable&)>& edit) {
  if (!s_.project || refuseWhileClassEditRuns(title)) return false;
  labels::ClassTable t = s_.project->classes;
  try {
    edit(t);  // on a copy: a refused edit changes nothing
  } catch (const Error& e) {
    Q_EMIT failed(title, widgets::coreErrorText(e));
    return false;
  }
  return changeClasses(t, undoText);
}

namespace {
labels::Rgb rgbOf(const QColor& c) {
  return {static_cast<std::uint8_t>(c.red()), static_cast<std::uint8_t>(c.green()), static_cast<std::uint8_t>(c.blue())};
}
}  // namespace

bool LabellingController::addClass(const QString& name, const QColor& colour) {
  return editClasses(tr("Add class"), tr("Add class %1").arg(name), [&](labels::ClassTable& t) { t.add(name.toStdString(), rgbOf(colour)); });
}

bool LabellingController::renameClass(std::uint16_t id, const QString& name) {
  return editClasses(tr("Rename class"), tr("Rename class to %1").arg(name), [&](labels::ClassTable& t) { t.rename(id, name.toStdString()); });
}

bool LabellingController::recolourClass(std::uint16_t id, const QColor& colour) {
  return editClasses(tr("Class colour"), tr("Recolour class"), [&](labels::ClassTable& t) { t.recolour(id, rgbOf(colour)); });
}

bool LabellingController::moveClass(std::uint16_t id, int index) {
  if (index < 0) return false;
  return editClasses(tr("Move class"), tr("Move class"), [&](labels::ClassTable& t) { t.move(id, static_cast<size_t>(index)); });
}

bool LabellingController::mergeClass(std::uint16_t from, std::uint16_t into) {
  if (!s_.project || refuseWhileClassEditRuns(tr("Merge classes"))) return false;
  const labels::ClassInfo* source = s_.project->classes.find(from);
  if (!source || from == into || (into != labels::kUnlabelled && !s_.project->classes.find(into))) {
    Q_EMIT failed(tr("Merge classes"), tr("Choose two different classes of the project."));
    return false;
  }
  const QString name = fromStd(source->name);
  const QString what = into == labels::kUnlabelled ? tr("Delete class %1").arg(name) : tr("Merge class %1").arg(name);
  onStrokeFinished();  // a stroke in progress is written before the files are relabelled
  runClassEdit(tr("Merge classes"),
               [from, into](const project::Project& p, const JobControl& job) { return tof::project::mergeClass(p, from, into, job); },
               [this, what](const project::ClassEdit& e) {
                 applyToCachedFrames(e, false);
                 undo_->push(new widgets::EditCommand(std::make_unique<edit::RelabelEdit>(*this, e, what.toStdString()), what));
               });
  return true;
}
}  // namespace tof::workbench
