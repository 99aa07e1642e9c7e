#include "core/features/recording_features.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <string>

#include "core/error/errors.h"
#include "core/project/project.h"

#include <filesystem>
#include <opencv2/core.hpp>

namespace tof::features {

PreparedFrames prepareRecording(const io::RecordingReader& reader, const std::vector<int>& frames, const FeatureSpec& spec,
                                const preprocess::PreprocessSettings& preprocess, const JobControl& job) {
  spec.validate();
  preprocess.validate();
  PreparedFrames out;
  out.index = frames;
  if (out.index.empty()) {
    out.index.resize(static_cast<size_t>(reader.frameCount()));
    std::iota(out.index.begin(), out.index.end(), 0);
  }
  for (int i : out.index)
    if (i < 0 || i >= reader.frameCount())
      throw InvalidArgumentError("frame " + std::to_string(i) + " is outside " + reader.folder() + " (" +
                                 std::to_string(reader.frameCount()) + " frames)");
  const size_t n = out.index.size();
  out.features.resize(n);
  out.groundTruth.resize(n);
  std::atomic<long> done{0};
  tbb::parallel_for(size_t(0), n, [&](size_t k) {
    job.checkCancelled();
    const io::Frame f = reader.readFrame(out.index[k]);
    if (io::countValidDepth(f.depth) == 0)
      throw InvalidArgumentError("frame " + std::to_string(out.index[k]) + " of " + reader.folder() + " has no valid depth");
    out.features[k] = prepareFrame(f, reader.rig(), spec, preprocess, job);
    out.groundTruth[k] = f.groundTruth;
    job.report(++done, static_cast<long>(n), "preparing frames");
  });
  return out;
}

std::string describeFrames(const std::vector<int>& frames) {
  std::string s;
  for (size_t i = 0; i < frames.size();) {
    size_t j = i;
    while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
    s += (s.empty() ? "" : ",") + std::to_string(frames[i]) + (j > i ? "-" + std::to_string(frames[j]) : "");
    i = j + 1;
  }
  return s;
}

LabelledFrames prepareLabelled(const std::string& input, const std::vector<int>& frames, const FeatureSpec& spec,
                               const preprocess::PreprocessSettings& preprocess, const JobControl& job) {
  LabelledFrames out;
  if (std::filesystem::exists(project::projectManifestPath(input))) {
    const project::Project project = project::loadProject(input);
    out.classes = project.classes;
    for (const project::ProjectRecording& r : project.recordings) {
      const io::RecordingReader reader(project.recordingPath(r));
      std::vector<int> chosen, candidates = frames;
      if (candidates.empty())
        for (int i = 0; i < reader.frameCount(); ++i) candidates.push_back(i);
      std::vector<cv::Mat> labels;
      for (int i : candidates) {
        if (i < 0 || i >= reader.frameCount()) continue;
        cv::Mat l = project::loadLabels(project, r.id, i, reader.rig().tof.width(), reader.rig().tof.height());
        if (cv::countNonZero(l) == 0) continue;
        chosen.push_back(i);
        labels.push_back(l);
      }
      if (chosen.empty()) continue;
      PreparedFrames p = prepareRecording(reader, chosen, spec, preprocess, job);
      for (auto& f : p.features) out.features.push_back(std::move(f));
      for (auto& l : labels) out.labels.push_back(std::move(l));
      out.sources.push_back(reader.folder() + " frames " + describeFrames(chosen) + " (painted labels)");
    }
    if (out.features.empty())
      throw InvalidArgumentError("project " + input + " has no painted labels" +
                                 (frames.empty() ? std::string() : " in frames " + describeFrames(frames)));
    return out;
  }
  const io::RecordingReader reader(input);
  PreparedFrames p = prepareRecording(reader, frames, spec, preprocess, job);
  for (size_t k = 0; k < p.index.size(); ++k)
    if (p.groundTruth[k].empty())
      throw InvalidArgumentError("frame " + std::to_string(p.index[k]) + " of " + input +
                                 " has no ground truth; paint labels in a project to train on it");
  out.features = std::move(p.features);
  out.labels = std::move(p.groundTruth);
  out.classes = reader.info().classes;
  out.sources.push_back(reader.folder() + " frames " + describeFrames(p.index) + " (ground truth)");
  return out;
}

bool isProjectInput(const std::string& input) { return std::filesystem::exists(project::projectManifestPath(input)); }

int countLabelledFrames(const std::string& input, const std::vector<int>& frames) {
  if (!isProjectInput(input)) {
    const io::RecordingReader reader(input);
    if (frames.empty()) return reader.frameCount();
    return static_cast<int>(std::count_if(frames.begin(), frames.end(), [&](int i) { return i >= 0 && i < reader.frameCount(); }));
  }
  const project::Project project = project::loadProject(input);
  int n = 0;
  for (const project::ProjectRecording& r : project.recordings)
    for (int i : project::paintedFrames(project, r.id))
      if (frames.empty() || std::find(frames.begin(), frames.end(), i) != frames.end()) ++n;
  return n;
}

LabelledFrames holdOutEveryNth(LabelledFrames& data, int n) {
  if (n < 1) throw InvalidArgumentError("hold out every n-th frame needs n >= 1, not " + std::to_string(n));
  LabelledFrames kept, held;
  kept.classes = held.classes = data.classes;
  kept.sources = held.sources = data.sources;
  for (size_t i = 0; i < data.features.size(); ++i) {
    auto& dst = (static_cast<int>(i) % n == n - 1) ? held : kept;
    dst.features.push_back(std::move(data.features[i]));
    dst.labels.push_back(std::move(data.labels[i]));
  }
  if (kept.features.empty())
    throw InvalidArgumentError("holding out every " + std::to_string(n) + "-th frame leaves no frame to train on");
  data = std::move(kept);
  return held;
}

int HeldOutFrames::count() const {
  int n = 0;
  for (const auto& f : frames) n += static_cast<int>(f.size());
  return n;
}

HeldOutFrames unpaintedGroundTruthFrames(const std::string& input, const std::vector<int>& frames) {
  HeldOutFrames out;
  if (!std::filesystem::exists(project::projectManifestPath(input))) return out;
  const project::Project project = project::loadProject(input);
  for (const project::ProjectRecording& r : project.recordings) {
    const io::RecordingReader reader(project.recordingPath(r));
    if (!reader.info().hasGroundTruth) continue;
    std::vector<int> chosen, candidates = frames;
    if (candidates.empty())
      for (int i = 0; i < reader.frameCount(); ++i) candidates.push_back(i);
    for (int i : candidates)
      if (i >= 0 && i < reader.frameCount() && !project::hasLabels(project, r.id, i)) chosen.push_back(i);
    if (chosen.empty()) continue;
    out.recordings.push_back(reader.folder());
    out.frames.push_back(std::move(chosen));
  }
  return out;
}

LabelledFrames prepareHeldOut(const HeldOutFrames& held, const labels::ClassTable& classes, const FeatureSpec& spec,
                              const preprocess::PreprocessSettings& preprocess, const JobControl& job) {
  LabelledFrames out;
  out.classes = classes;
  for (size_t r = 0; r < held.recordings.size(); ++r) {
    const io::RecordingReader reader(held.recordings[r]);
    PreparedFrames p = prepareRecording(reader, held.frames[r], spec, preprocess, job);
    std::vector<int> used;
    for (size_t k = 0; k < p.index.size(); ++k) {
      if (p.groundTruth[k].empty()) continue;
      out.features.push_back(std::move(p.features[k]));
      out.labels.push_back(std::move(p.groundTruth[k]));
      used.push_back(p.index[k]);
    }
    if (!used.empty()) out.sources.push_back(reader.folder() + " frames " + describeFrames(used) + " (ground truth, not painted)");
  }
  return out;
}

labels::ClassTable classesOfInput(const std::string& input) {
  if (std::filesystem::exists(project::projectManifestPath(input))) return project::loadProject(input).classes;
  return io::RecordingReader(input).info().classes;
}

void checkClassList(const labels::ClassTable& classes, const std::vector<std::string>& names) {
  std::set<std::string> seen;
  for (const std::string& name : names) {
    if (!classes.idOf(name)) {
      std::string have;
      for (const labels::ClassInfo& c : classes.classes()) have += (have.empty() ? "" : ", ") + c.name;
      throw InvalidArgumentError("there is no class '" + name + "'; the labelled data has: " + have);
    }
    if (!seen.insert(name).second) throw InvalidArgumentError("class '" + name + "' is listed twice");
  }
  if (names.size() < 2)
    throw InvalidArgumentError("a forest needs at least two classes to tell apart; " + std::to_string(names.size()) + " listed");
}

void restrictToClasses(LabelledFrames& data, const std::vector<std::string>& names, int subsampling, bool requireExamples) {
  if (subsampling < 1) throw InvalidArgumentError("subsampling must be at least 1");
  checkClassList(data.classes, names);
  labels::ClassTable kept;
  for (const std::string& name : names) kept.add(*data.classes.find(*data.classes.idOf(name)));
  if (requireExamples) {
    std::map<std::uint16_t, long> examples;
    for (size_t f = 0; f < data.labels.size(); ++f) {
      const cv::Mat& l = data.labels[f];
      const cv::Mat& pts = data.features[f].points;
      for (int y = 0; y < l.rows; y += subsampling)
        for (int x = 0; x < l.cols; x += subsampling)
          if (const std::uint16_t id = l.at<std::uint16_t>(y, x); id && std::isfinite(pts.at<cv::Vec3f>(y, x)[2])) ++examples[id];
    }
    for (const labels::ClassInfo& c : kept.classes())
      if (!examples.count(c.id))
        throw InvalidArgumentError("class '" + c.name + "' has no labelled pixel with valid depth in the " +
                                   std::to_string(data.labels.size()) + " training frame(s) (at subsampling " +
                                   std::to_string(subsampling) + "); label some, or leave it out of the class list");
  }
  for (cv::Mat& l : data.labels) {
    cv::Mat own = l.clone();  // frames may share label buffers with a cache
    for (int y = 0; y < own.rows; ++y) {
      auto* row = own.ptr<std::uint16_t>(y);
      for (int x = 0; x < own.cols; ++x)
        if (row[x] && !kept.find(row[x])) row[x] = 0;
    }
    l = own;
  }
  data.classes = kept;
}

void appendLabelled(LabelledFrames& all, LabelledFrames&& more) {
  for (const labels::ClassInfo& c : more.classes.classes()) {
    const labels::ClassInfo* have = all.classes.find(c.id);
    if (!have) {
      all.classes.add(c);
    } else if (have->name != c.name) {
      throw InvalidArgumentError("class " + std::to_string(c.id) + " is '" + have->name + "' in one input and '" + c.name +
                                 "' in another; the inputs must share one class table");
    }
  }
  for (auto& f : more.features) all.features.push_back(std::move(f));
  for (auto& l : more.labels) all.labels.push_back(std::move(l));
  for (auto& s : more.sources) all.sources.push_back(std::move(s));
}

}  // namespace tof::features
