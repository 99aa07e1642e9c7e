#pragma once
// A project: a folder with a versioned manifest (project.json) tying recordings, the class
// table and per-frame label images together. Every write is atomic.
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "core/labels/class_table.h"

namespace tof::project {

struct ProjectRecording {
  std::string id;    ///< short name, unique in the project; names the label folder
  std::string path;  ///< recording folder, relative to the project folder (or absolute)
};

struct Project {
  std::string folder;  ///< where project.json lives (not stored in the file)
  std::string name;
  std::vector<ProjectRecording> recordings;
  /// Recordings the user removed whose labels are still on disk (labels/ID): adding the same
  /// recording again gives it its id, and so its labels, back.
  std::vector<ProjectRecording> removedRecordings;
  labels::ClassTable classes;

  /// Absolute path of a recording of this project.
  std::string recordingPath(const ProjectRecording& r) const;
  const ProjectRecording* findRecording(const std::string& id) const;
};

std::string projectManifestPath(const std::string& folder);
/// Where the labels of recording `recordingId` live: FOLDER/labels/ID.
std::string labelFolder(const Project& p, const std::string& recordingId);
/// The label file of frame `frame` of recording `recordingId`: FOLDER/labels/ID/<frame>.png.
std::string labelPath(const Project& p, const std::string& recordingId, int frame);
/// A recording id: 1-64 letters, digits, '_', '-', '.'; not "." or "..".
bool isValidRecordingId(const std::string& id);

/// Reads project.json from `folder`; throws FileNotFoundError / BadInputError /
/// UnsupportedFormatError (a newer version) naming the file.
Project loadProject(const std::string& folder);
/// Writes project.json atomically (creates the folder if needed).
void saveProject(const Project& project);

/// Label image of one frame on the depth grid (CV_16UC1, 0 = unlabelled). A frame nobody has
/// painted yet gives an all-zero image of the given size.
cv::Mat loadLabels(const Project& p, const std::string& recordingId, int frame, int width, int height);
/// Whether anything was ever painted on this frame (a label file exists).
bool hasLabels(const Project& p, const std::string& recordingId, int frame);
/// Writes a frame's labels (atomically) for a recording of the project or one removed from it
/// whose labels are kept (removedRecordings).
void saveLabels(const Project& p, const std::string& recordingId, int frame, const cv::Mat& labels);
/// The frames of recording `recordingId` that have a label file, in order (read from the label
/// folder: the recording itself need not be there).
std::vector<int> paintedFrames(const Project& p, const std::string& recordingId);
/// A painted frame's labels as stored (CV_16UC1, the size the file has): for edits across a project
/// that must not need the recordings, such as class merges over removed or moved ones.
cv::Mat loadPaintedLabels(const Project& p, const std::string& recordingId, int frame);

}  // namespace tof::project
