#pragma once
// Painting labels: the brush, eraser, fill and polygon on the 2D view (ToF grid or a colour
// camera's image) and the brush in 3D; undo of label edits on any recording of the project; and
// the class table's edits, which relabel every painted frame of the project. The labels
// themselves (read once, kept, written in the order of the edits, the journal) are the project
// session's label store (core/project/label_store.h), written on the TaskScheduler's writing
// lane; this controller is the Qt wiring around it and the undo stack's target.
#include <QObject>
#include <QPoint>
#include <QVector>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>
#include <opencv2/core/mat.hpp>

#include "core/edit/label_edits.h"

class QAction;
class QColor;
class QUndoStack;
class QWidget;

namespace tof::project {
struct Project;
}  // namespace tof::project
namespace tof {
struct JobControl;
}  // namespace tof

namespace tof::project {
class LabelWriter;
}  // namespace tof::project

namespace tof::widgets {
class LabelPanel;
class TaskScheduler;
}  // namespace tof::widgets

namespace tof::workbench {

struct WorkbenchState;
class FrameDisplay;

class LabellingController : public QObject, public edit::LabelEditTarget {
  Q_OBJECT

 public:
  LabellingController(WorkbenchState& state, FrameDisplay* display, widgets::LabelPanel* panel, QUndoStack* undo,
                      widgets::TaskScheduler* tasks, std::function<bool()> labellingOpen, QObject* parent);
  ~LabellingController() override;

  /// The painting keys on `window`, acting while `open()` (the Labels panel shown): 1-9 choose a
  /// class, [ ] the brush size, B / E / G / P the tool, T `train`s, Enter and Esc close or cancel
  /// a polygon (only while one is drawn: spin boxes and lists keep them otherwise).
  void addPaintingKeys(QWidget* window, std::function<bool()> open, std::function<void()> train);
  /// Who may paint where: the Labels panel's state, the 2D view's and the 3D view's paint modes.
  void updatePaintMode();

  /// What writes the label files: the writing lane (a project session is made with it).
  project::LabelWriter& labelWriter() { return *writer_; }
  /// A project session is open (the state's): its failed writes are told. With `journal` what its
  /// label journal holds that the label files do not (the workbench stopped before they were
  /// written) is applied and saved, and a new journal takes every edit painted from now on
  /// (core/labels/label_journal.h). Returns what to tell the user (what was recovered, or why the
  /// journal is off), empty when there is nothing to say.
  QString sessionOpened(bool journal);

  /// The state's frame is new: its painted labels (painting stays off if they cannot be read).
  void frameShown(int index);
  /// The recording shown goes: its stroke finished, its labels written, the cache emptied.
  void releaseRecording();

  void onStrokePoint(QPoint pixel, bool first);
  /// A point picked in the 3D view's paint mode: the Labels panel's tool at its ToF pixel.
  void onPointPicked(QPoint tofPixel, bool first);
  void onStrokeFinished();
  /// Fills the polygon drawn so far with the chosen class (one undo step), or says why not.
  void closePolygon();
  void cancelPolygon();
  bool strokeInProgress() const { return stroke_ != nullptr; }
  bool polygonInProgress() const { return !polygon_.isEmpty(); }

  /// Painted labels of frame `frame` of the recording shown: from the cache, read on first use.
  cv::Mat labelsOf(int frame);
  /// The frame carries painted labels (in memory, or on disk if never read).
  bool hasPaintedLabels(int frame);

  /// Applies or reverts a label edit of recording `recording` (the undo stack calls this).
  void applyLabelEdit(int recording, const labels::LabelEdit& edit, bool undo) override;
  /// Makes `classes` the project's table (saved in project.json) and shows it.
  void setClassTable(const labels::ClassTable& classes) override;
  bool addClass(const QString& name, const QColor& colour);
  bool renameClass(std::uint16_t id, const QString& name);
  bool recolourClass(std::uint16_t id, const QColor& colour);
  bool moveClass(std::uint16_t id, int index);
  /// Merges (or deletes, `into` 0) a class over every label file of the project, in the
  /// background, all or nothing (core/project/class_edits); true if it started. classEditFinished
  /// follows; painting is off and other edits wait meanwhile.
  bool mergeClass(std::uint16_t from, std::uint16_t into);
  /// Undo (`undo`) or redo of a merge: the label files written back in the background.
  void applyClassEdit(const project::ClassEdit& edit, bool undo) override;
  bool classEditRunning() const { return classEditRunning_; }
  /// While held (the project being copied), painting is off and edits and undos wait; they run,
  /// in their order, on the project open when the hold ends.
  void holdEdits(bool hold);

 Q_SIGNALS:
  /// A label edit (or its undo) changed painted labels: Live mode retrains.
  void labelsEdited();
  /// The project's class table changed (saved, and shown in the Labels panel).
  void classTableChanged();
  /// A class edit over the label files started (true) or ended (false).
  void classEditRunningChanged(bool running);
  /// A merge, delete or its undo was written (`ok`) or refused (nothing changed).
  void classEditFinished(bool ok);
  /// For the status bar.
  void message(const QString& text, int timeoutMs);
  /// A refused edit: `message` says why (a dialog, outside tests).
  void failed(const QString& title, const QString& message);
  /// Writing failed in the background; the edit stays in memory and on the undo stack.
  void writeFailed(const QString& message);

 private:
  /// One point of a stroke (or a click of the fill and polygon tools) at `pixel` of the 2D
  /// view's image: the ToF grid, or colour camera `colourCamera`'s image (>= 0).
  void strokeAt(QPoint pixel, bool first, int colourCamera);
  void setPolygonKeys(std::vector<QAction*> keys);
  void pushEdit(labels::LabelEdit edit);
  /// Appends `edit` (its undo when `undo`) of frame edit.frame of the recording shown, a
  /// `grid`-sized label image, to the journal; a journal that cannot be written is turned off
  /// with a message, painting goes on.
  void journal(const labels::LabelEdit& edit, bool undo, cv::Size grid);
  void saveFrameLabels();
  void saveLabelsInBackground(int frame, const cv::Mat& labels);
  /// A label edit (or its undo) on recording `recording`, not the one shown (< 0: a removed one's).
  void rewriteLabelsOfAnotherRecording(int recording, const labels::LabelEdit& edit, bool undo);
  /// A table-only edit (add, rename, recolour, move): saved and one undo step.
  bool changeClasses(const labels::ClassTable& table, const QString& what);
  /// Shows `classes` as the project's (already in project.json).
  void showClassTable(const labels::ClassTable& classes);
  bool refuseWhileClassEditRuns(const QString& title);
  void runClassEdit(const QString& title, std::function<project::ClassEdit(const project::Project&, const JobControl&)> edit,
                    std::function<void(const project::ClassEdit&)> done);
  void applyToCachedFrames(const project::ClassEdit& edit, bool undo);
  /// Applies `edit` to a copy of the project's classes and, if it does not throw, makes it one
  /// undoable change; a refused edit is shown under `title` and changes nothing.
  bool editClasses(const QString& title, const QString& undoText, const std::function<void(labels::ClassTable&)>& edit);

  WorkbenchState& s_;
  FrameDisplay* display_;
  widgets::LabelPanel* labelPanel_;
  QUndoStack* undo_;
  std::function<bool()> labellingOpen_;
  std::unique_ptr<project::LabelWriter> writer_;  // posts to the TaskScheduler's writing lane
  std::vector<cv::Point> strokePath_;
  std::unique_ptr<labels::LabelEdit> stroke_;  // the stroke being painted, one undo step when finished
  QVector<QPoint> polygon_;            // corners of the polygon being drawn (polygon tool)
  std::vector<QAction*> polygonKeys_;
  bool classEditRunning_ = false;
  bool held_ = false;
  bool editsWait() const { return classEditRunning_ || held_; }
  std::vector<std::function<void()>> afterClassEdit_;  // edits asked for while a class edit is written
};

}  // namespace tof::workbench
