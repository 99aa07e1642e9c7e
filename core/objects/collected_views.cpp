#include "core/objects/collected_views.h"

#include <cstdio>
#include <filesystem>
#include <map>
#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/io/image_io.h"
#include "core/objects/labelled_views.h"
#include "core/serial/json_errors.h"
#include "core/serial/json_file.h"

namespace tof::objects {
namespace {

namespace fs = std::filesystem;
constexpr const char* kFormat = "tofworkbench.object-views";
constexpr int kVersion = 1;

std::string listPath(const std::string& project) { return (fs::path(project) / "objects" / "views.json").string(); }
std::string maskPath(const std::string& project, const std::string& file) { return (fs::path(project) / "objects" / "views" / file).string(); }

void writeList(const std::string& project, const std::vector<CollectedView>& views) {
  nlohmann::json list = nlohmann::json::array();
  for (const CollectedView& v : views)
    list.push_back({{"class", v.className}, {"recording", v.recording}, {"frame", v.frame}, {"source", v.source}, {"mask", v.mask}});
  fs::create_directories(fs::path(listPath(project)).parent_path());
  serial::writeJsonFile(listPath(project), {{"format", kFormat}, {"version", kVersion}, {"views", list}});
}

}  // namespace

std::vector<CollectedView> readCollectedViews(const std::string& projectFolder) try {
  const std::string path = listPath(projectFolder);
  if (!fs::exists(path)) return {};
  const nlohmann::json j = serial::readJsonFile(path);
  serial::checkFormat(j, kFormat, kVersion, path);
  const nlohmann::json& list = serial::field(j, "views", path);
  if (!list.is_array()) throw BadInputError(path, "\"views\" is not a list");
  std::vector<CollectedView> views;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = path + " view " + std::to_string(i);
    CollectedView v;
    v.className = serial::stringField(list[i], "class", where);
    v.recording = serial::stringField(list[i], "recording", where);
    v.frame = serial::intField(list[i], "frame", where);
    v.source = serial::stringField(list[i], "source", where);
    v.mask = serial::stringField(list[i], "mask", where);
    if (v.className.empty() || v.frame < 0 || v.mask.empty() || v.mask.find('/') != std::string::npos || v.mask.find('\\') != std::string::npos)
      throw BadInputError(where, "an empty class, a negative frame or a mask file outside objects/views");
    views.push_back(std::move(v));
  }
  return views;
} catch (const nlohmann::json::exception& e) {
  serial::throwJsonContentError(listPath(projectFolder), e);
}

std::vector<CollectedView> addCollectedView(const std::string& projectFolder, CollectedView view, const cv::Mat& mask) {
  if (view.className.empty()) throw InvalidArgumentError("a collected view needs a class name");
  if (mask.empty() || mask.type() != CV_8UC1 || cv::countNonZero(mask) == 0)
    throw InvalidArgumentError("a collected view needs a mask (CV_8UC1) with the object on it");
  std::vector<CollectedView> views = readCollectedViews(projectFolder);
  // The next free number: never one a view had before (its mask file may still be open somewhere).
  int next = 1;
  for (const CollectedView& v : views) {
    int n = 0;
    if (std::sscanf(v.mask.c_str(), "%d.png", &n) == 1) next = std::max(next, n + 1);
  }
  char name[32];
  std::snprintf(name, sizeof name, "%06d.png", next);
  view.mask = name;
  fs::create_directories(fs::path(maskPath(projectFolder, name)).parent_path());
  cv::Mat binary = mask != 0;
  io::writeImageAtomic(maskPath(projectFolder, name), binary);  // first the mask, then the list that names it
  views.push_back(view);
  writeList(projectFolder, views);
  return views;
}

std::vector<CollectedView> removeCollectedView(const std::string& projectFolder, int index) {
  std::vector<CollectedView> views = readCollectedViews(projectFolder);
  if (index < 0 || index >= static_cast<int>(views.size()))
    throw InvalidArgumentError("no collected view " + std::to_string(index) + " (there are " + std::to_string(views.size()) + ")");
  const std::string mask = maskPath(projectFolder, views[static_cast<size_t>(index)].mask);
  views.erase(views.begin() + index);
  writeList(projectFolder, views);  // first the list, then the file it no longer names
  std::error_code ec;
  fs::remove(mask, ec);
  return views;
}

cv::Mat readCollectedMask(const std::string& projectFolder, const CollectedView& view) {
  io::ImageExpectation expect;
  expect.type = CV_8UC1;
  expect.role = "object mask";
  return io::readImageChecked(maskPath(projectFolder, view.mask), expect);
}

std::vector<LabelledObject> loadCollectedViews(const std::string& projectFolder, const std::vector<CollectedView>& views,
                                               const std::function<io::Frame(const std::string&, int)>& frameOf,
                                               const std::function<Rig(const std::string&)>& rigOf,
                                               const SegmentationSettings& settings, std::string* note) {
  std::vector<LabelledObject> out;
  std::map<std::string, int> skipped;
  std::map<std::string, int> perClass;
  for (const CollectedView& v : views) {
    try {
      const io::Frame frame = frameOf(v.recording, v.frame);
      const cv::Mat mask = readCollectedMask(projectFolder, v);
      if (mask.size() != frame.depth.size())
        throw BadInputError(v.mask, "the mask is " + std::to_string(mask.cols) + "x" + std::to_string(mask.rows) + ", the frame " +
                                        std::to_string(frame.depth.cols) + "x" + std::to_string(frame.depth.rows));
      LabelledObject o;
      o.object = objectFromTruthMask(frame, rigOf(v.recording), mask, settings);
      if (o.object.pixelCount == 0) throw BadInputError(v.mask, "no valid depth under the mask");
      o.className = v.className;
      o.instance = v.className + "_" + v.recording;  // one instance per class and recording: folds keep a recording together
      o.view = v.recording + " frame " + std::to_string(v.frame);
      o.sequence = v.recording;
      o.frame = v.frame;
      ++perClass[v.className];
      out.push_back(std::move(o));
    } catch (const Error& e) {
      ++skipped[e.what()];
    }
  }
  if (note && !skipped.empty()) {
    std::string text;
    for (const auto& [why, n] : skipped) text += (text.empty() ? "" : "; ") + std::to_string(n) + " view(s) left out: " + why;
    *note = text;
  }
  return out;
}

}  // namespace tof::objects
