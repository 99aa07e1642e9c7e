#pragma once
// What the workbench shows, shared by the main window and its controllers: the project and the
// recording open, the frame on screen, its painted labels and the forest's prediction of it.
// One owner writes each part (the main window the project, recording and frame; the labelling
// controller the labels; the training controller the forest; the objects controller the
// objects found); the others read.
#include <memory>
#include <string>
#include <opencv2/core/mat.hpp>

namespace tof::labels {
class ClassTable;
}  // namespace tof::labels
namespace tof::project {
struct Project;
}  // namespace tof::project
namespace tof::io {
class RecordingReader;
class FrameCache;
struct Frame;
}  // namespace tof::io
namespace tof::forest {
struct PixelModel;
}  // namespace tof::forest
namespace tof::session {
class ProjectSession;
}  // namespace tof::session
namespace tof::objects {
struct FrameRecognition;
struct FrameTracks;
struct TrackingRun;
}  // namespace tof::objects

namespace tof::workbench {

/// The forest's prediction of one frame of one of the project's recordings.
struct ForestView {
  std::shared_ptr<const forest::PixelModel> model;  ///< the model shown (trained or restored)
  cv::Mat label, posterior, entropy;                ///< of frame `frame` of recording `recording`
  int recording = -1, frame = -1;
  void clear() {
    label.release(), posterior.release(), entropy.release();
    recording = frame = -1;
  }
};

/// The Objects workspace's recognition of one frame of one of the project's recordings.
struct ObjectsView {
  std::shared_ptr<const objects::FrameRecognition> result;
  std::shared_ptr<const io::Frame> of;  ///< the frame it was made from (held: its address is never another's)
  int frame = -1;
  /// Tracks over the whole of the recording in folder `tracksOf` (Track Recording), shown while
  /// `showTracks`.
  std::shared_ptr<const objects::TrackingRun> tracks;
  std::string tracksOf;
  bool showTracks = true;
  void clear() {
    result.reset();
    of.reset();
    frame = -1;
  }
};

struct WorkbenchState {
  WorkbenchState();
  ~WorkbenchState();
  WorkbenchState(const WorkbenchState&) = delete;
  WorkbenchState& operator=(const WorkbenchState&) = delete;

  /// The project open (core/session/project_session.h: its recordings, label store, class edits,
  /// model history), written by the project controller; `project` is its project, null without one.
  std::unique_ptr<tof::session::ProjectSession> session;
  project::Project* project = nullptr;
  /// Shared with the timeline's thumbnail reads, which may still run on it after it is replaced.
  std::shared_ptr<io::RecordingReader> recording;
  std::unique_ptr<io::FrameCache> frameCache;  // after recording: destroyed before the reader it reads
  int recordingIndex = 0;                  // which of the project's recordings is shown
  std::shared_ptr<const io::Frame> frame;
  int shownFrame = -1;    // the frame whose data is on screen (the browser may be ahead while scrubbing)
  int pendingFrame = -1;  // asked for while scrubbing, loading in the background
  cv::Mat points;         // organized cloud of the frame shown (ToF grid)

  cv::Mat labels;               // painted labels of the frame shown (CV_16UC1, ToF grid)
  bool labelsReadable = false;  // false: the label file is damaged; painting would overwrite it
  /// Why the open project's folder cannot be written ("Read-only file system"); empty: it can.
  /// Painting is off then (nothing painted could be kept); Save Project As makes a copy that can.
  std::string projectReadOnly;

  ForestView forest;
  ObjectsView objects;  // written by the objects controller

  /// The project's id of the recording shown; empty without a project.
  std::string recordingId() const;
  /// The classes names and colours come from: the project's, else the recording's.
  const labels::ClassTable& classes() const;
  /// The forest's most likely class at each pixel of the frame shown; empty if it has none.
  /// The objects found in the frame shown; null if it has not been recognised.
  const objects::FrameRecognition* shownObjects() const {
    return frame && objects.of == frame ? objects.result.get() : nullptr;
  }
  /// The tracks in the frame shown, when the recording shown was tracked; null otherwise.
  const objects::FrameTracks* shownTracks() const;
  cv::Mat shownPrediction() const {
    return forest.recording == recordingIndex && forest.frame == shownFrame ? forest.label : cv::Mat();
  }
};

}  // namespace tof::workbench
