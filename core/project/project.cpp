#include "core/project/project.h"

#include <algorithm>
#include <filesystem>

#include "core/error/errors.h"
#include "core/io/image_io.h"
#include "core/io/recording.h"
#include "core/labels/class_table_json.h"
#include "core/serial/json_errors.h"
#include "core/serial/json_file.h"
#include "core/serial/staging_folder.h"

namespace fs = std::filesystem;

namespace tof::project {
namespace {

constexpr const char* kFormat = "tofworkbench.project";
constexpr int kVersion = 1;

}  // namespace

std::string labelPath(const Project& p, const std::string& recordingId, int frame) {
  return (fs::path(labelFolder(p, recordingId)) / io::frameFileName(frame, ".png")).string();
}

bool isValidRecordingId(const std::string& id) {
  if (id.empty() || id.size() > 64) return false;
  for (char c : id)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  return id != "." && id != "..";
}

std::string labelFolder(const Project& p, const std::string& recordingId) {
  return (fs::path(p.folder) / "labels" / recordingId).string();
}

std::string Project::recordingPath(const ProjectRecording& r) const {
  const fs::path p(r.path);
  return p.is_absolute() ? p.string() : (fs::path(folder) / p).lexically_normal().string();
}

const ProjectRecording* Project::findRecording(const std::string& id) const {
  for (const auto& r : recordings)
    if (r.id == id) return &r;
  return nullptr;
}

std::string projectManifestPath(const std::string& folder) { return (fs::path(folder) / "project.json").string(); }

Project loadProject(const std::string& folder) try {
  const std::string manifest = projectManifestPath(folder);
  if (!fs::exists(manifest)) throw FileNotFoundError(manifest, "not a ToF Workbench project (no project.json)");
  const nlohmann::json j = serial::readJsonFile(manifest);
  serial::checkFormat(j, kFormat, kVersion, manifest);
  Project p;
  p.folder = folder;
  p.name = j.value("name", fs::path(folder).filename().string());
  for (const char* key : {"recordings", "removed_recordings"}) {
    const auto& recs = j.value(key, nlohmann::json::array());
    if (!recs.is_array()) throw BadInputError(manifest, std::string("\"") + key + "\" must be an array");
    const bool removed = std::string(key) == "removed_recordings";
    for (const auto& r : recs) {
      ProjectRecording pr{serial::stringField(r, "id", manifest), serial::stringField(r, "path", manifest)};
      if (!isValidRecordingId(pr.id)) throw BadInputError(manifest, "recording id '" + pr.id + "' is not a valid name");
      const bool twice = p.findRecording(pr.id) ||
                         std::any_of(p.removedRecordings.begin(), p.removedRecordings.end(),
                                     [&](const ProjectRecording& q) { return q.id == pr.id; });
      if (twice) throw BadInputError(manifest, "recording id '" + pr.id + "' appears twice");
      (removed ? p.removedRecordings : p.recordings).push_back(pr);
    }
  }
  if (j.contains("classes")) p.classes = labels::detail::classTableFromJson(j["classes"], manifest);
  // What imports into the project that were killed left there (best effort: nothing is removed
  // from a read-only project, and no running import's folder is touched).
  serial::removeAbandonedStagingIn(fs::path(folder) / "recordings");
  return p;
} catch (const nlohmann::json::exception& e) {
  serial::throwJsonContentError(projectManifestPath(folder), e);
}

void saveProject(const Project& p) {
  if (p.folder.empty()) throw InvalidArgumentError("a project needs a folder before it can be saved");
  const auto toJson = [](const std::vector<ProjectRecording>& list) {
    nlohmann::json recs = nlohmann::json::array();
    for (const auto& r : list) {
      if (!isValidRecordingId(r.id)) throw InvalidArgumentError("recording id '" + r.id + "' is not a valid name");
      recs.push_back({{"id", r.id}, {"path", r.path}});
    }
    return recs;
  };
  nlohmann::json j = {{"format", kFormat},
                      {"version", kVersion},
                      {"name", p.name},
                      {"recordings", toJson(p.recordings)},
                      {"classes", labels::detail::classTableToJson(p.classes)}};
  if (!p.removedRecordings.empty()) j["removed_recordings"] = toJson(p.removedRecordings);
  std::error_code ec;
  fs::create_directories(p.folder, ec);
  if (ec) throw WriteError(p.folder, "cannot create project folder: " + ec.message());
  serial::writeJsonFile(projectManifestPath(p.folder), j);
}

cv::Mat loadLabels(const Project& p, const std::string& recordingId, int frame, int width, int height) {
  const std::string path = labelPath(p, recordingId, frame);
  if (!fs::exists(path)) return cv::Mat::zeros(height, width, CV_16UC1);
  return io::readImageChecked(path, {width, height, CV_16UC1, "label"});
}

bool hasLabels(const Project& p, const std::string& recordingId, int frame) {
  return fs::exists(labelPath(p, recordingId, frame));
}

void saveLabels(const Project& p, const std::string& recordingId, int frame, const cv::Mat& labels) {
  if (labels.type() != CV_16UC1) throw InvalidArgumentError("label images are 16-bit, one channel");
  const bool removed = std::any_of(p.removedRecordings.begin(), p.removedRecordings.end(),
                                   [&](const ProjectRecording& r) { return r.id == recordingId; });
  if (!p.findRecording(recordingId) && !removed) throw InvalidArgumentError("project has no recording '" + recordingId + "'");
  const std::string path = labelPath(p, recordingId, frame);
  std::error_code ec;
  fs::create_directories(fs::path(path).parent_path(), ec);
  if (ec) throw WriteError(path, "cannot create label folder: " + ec.message());
  io::writeImageAtomic(path, labels);
}

std::vector<int> paintedFrames(const Project& p, const std::string& recordingId) {
  std::vector<int> frames;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(labelFolder(p, recordingId), ec)) {
    const std::string stem = e.path().stem().string();
    if (e.path().extension() != ".png" || stem.empty() || stem.size() > 9) continue;
    if (!std::all_of(stem.begin(), stem.end(), [](char c) { return c >= '0' && c <= '9'; })) continue;
    const int frame = std::stoi(stem);
    if (e.path().filename().string() == io::frameFileName(frame, ".png")) frames.push_back(frame);  // ours, not a stray file
  }
  std::sort(frames.begin(), frames.end());
  return frames;
}

cv::Mat loadPaintedLabels(const Project& p, const std::string& recordingId, int frame) {
  return io::readImageChecked(labelPath(p, recordingId, frame), {0, 0, CV_16UC1, "label"});
}

}  // namespace tof::project
