#include "core/objects/labelled_views.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/geometry/point_cloud.h"
#include "core/importers/import_plan.h"
#include "core/importers/uw_scene_boxes.h"
#include "core/io/image_io.h"
#include "core/io/recording.h"
#include "core/objects/detection_match.h"
#include "core/objects/instance_views.h"
#include "core/objects/object_builder.h"
#include "core/synth/instance_truth.h"
#include "core/synth/objects.h"

namespace fs = std::filesystem;

namespace tof::objects {

std::string viewObjectsName(ViewObjects v) { return v == ViewObjects::Truth ? "truth" : "segment"; }

ViewObjects parseViewObjects(const std::string& s) {
  if (s == "truth") return ViewObjects::Truth;
  if (s == "segment") return ViewObjects::Segment;
  throw InvalidArgumentError("unknown object source '" + s + "' (truth: the view's mask; segment: segmentObjects on the frame)");
}

SegmentedObject objectFromTruthMask(const io::Frame& frame, const Rig& rig, const cv::Mat& mask, const SegmentationSettings& settings) {
  const cv::Mat points = geometry::backProject(frame.depth, rig.tof);
  cv::Mat labels(mask.size(), CV_32S, cv::Scalar(0));
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x) {
      const cv::Vec3f p = points.at<cv::Vec3f>(y, x);
      if (mask.at<uchar>(y, x) && std::isfinite(p[2]) && p[2] > 0) labels.at<int>(y, x) = 1;
    }
  SegmentationSettings s = settings;
  s.minPoints = std::min(s.minPoints, 10);
  s.minObjectSize = 0, s.maxObjectSize = 0;  // the truth says what the object is, whatever its size
  FrameObjects out;
  buildObjects(points, labels, frame, rig, s, out);
  if (out.objects.empty()) return SegmentedObject{};
  return out.objects.front();
}

namespace {

/// The object for a view: the truth mask itself, or the segmented object overlapping it most.
bool viewObject(const io::Frame& frame, const Rig& rig, const cv::Mat& truth, const LabelledViewsOptions& o, SegmentedObject& out,
                std::string& why) {
  if (cv::countNonZero(truth) == 0) {
    why = "empty truth mask";
    return false;
  }
  if (o.objects == ViewObjects::Truth) {
    out = objectFromTruthMask(frame, rig, truth, o.segmentation);
    if (out.pixelCount == 0) why = "no valid depth on the truth mask";
    return out.pixelCount > 0;
  }
  FrameObjects fo = segmentObjects(frame, rig, o.segmentation);
  int best = -1, bestOverlap = 0;
  for (size_t i = 0; i < fo.objects.size(); ++i) {
    const auto& ob = fo.objects[i];
    const int overlap = cv::countNonZero(ob.mask & truth(ob.box));
    if (overlap > bestOverlap) bestOverlap = overlap, best = static_cast<int>(i);
  }
  if (best < 0 || bestOverlap * 2 < fo.objects[static_cast<size_t>(best)].pixelCount) {
    why = fo.objects.empty() ? "segmentation found no object (" + fo.note + ")" : "no segmented object lies mostly on the truth mask";
    return false;
  }
  out = fo.objects[static_cast<size_t>(best)];
  return true;
}

std::vector<LabelledObject> syntheticViews(const std::string& folder, const LabelledViewsOptions& o, const JobControl& job,
                                           std::map<std::string, int>& skipped) {
  if (synth::hasInstanceTruth(folder)) return instanceTruthViews(folder, o, job, skipped);  // tabletop-objects
  const io::RecordingReader reader(folder);
  if (reader.info().description.find("scene kind object-views") == std::string::npos)
    throw BadInputError(folder, "not a synthetic object-views recording (its description is \"" + reader.info().description +
                                    "\"): labelled object views are UW RGB-D Object folders or `tofcli synth --kind object-views` or "
                                    "`--kind tabletop-objects` recordings");
  std::vector<LabelledObject> views;
  const int n = reader.frameCount();
  for (int i = 0; i < n; ++i) {
    job.checkCancelled();
    const io::Frame f = reader.readFrame(i);
    if (f.groundTruth.empty()) throw BadInputError(folder, "frame " + std::to_string(i) + " has no ground truth");
    const auto cat = static_cast<synth::Category>(i % synth::kCategoryCount);
    const int instance = (i / synth::kCategoryCount) % synth::kInstancesPerCategory;
    const cv::Mat truth = f.groundTruth == synth::classIdOf(cat);
    LabelledObject v;
    std::string why;
    if (!viewObject(f, reader.rig(), truth, o, v.object, why)) {
      ++skipped["frame " + std::to_string(i) + ": " + why];
    } else {
      v.className = synth::categoryName(cat);
      v.instance = v.className + "_" + std::to_string(instance + 1);
      v.view = "frame " + std::to_string(i);
      v.sequence = folder;
      v.frame = i;
      views.push_back(std::move(v));
    }
    job.report(i + 1, n, "view " + std::to_string(i + 1) + " of " + std::to_string(n));
  }
  return views;
}

std::vector<LabelledObject> washingtonViews(const std::string& input, const LabelledViewsOptions& o, const JobControl& job,
                                            std::map<std::string, int>& skipped) {
  // Instance folders: every folder holding *_mask.png files.
  std::vector<fs::path> instanceDirs;
  auto holdsMasks = [](const fs::path& d) {
    for (const auto& e : fs::directory_iterator(d))
      if (e.is_regular_file() && e.path().filename().string().size() > 9 &&
          e.path().filename().string().substr(e.path().filename().string().size() - 9) == "_mask.png")
        return true;
    return false;
  };
  if (holdsMasks(input)) instanceDirs.push_back(input);
  for (const auto& e : fs::recursive_directory_iterator(input))
    if (e.is_directory() && holdsMasks(e.path())) instanceDirs.push_back(e.path());
  std::sort(instanceDirs.begin(), instanceDirs.end());
  instanceDirs.erase(std::unique(instanceDirs.begin(), instanceDirs.end()), instanceDirs.end());
  if (instanceDirs.empty())
    throw BadInputError(input, "holds no recording.json and no UW RGB-D Object views (CATEGORY/INSTANCE/NAME_depth.png, NAME.png, NAME_mask.png)");
  std::vector<LabelledObject> views;
  int done = 0;
  for (size_t d = 0; d < instanceDirs.size(); ++d) {
    const fs::path dir = fs::absolute(instanceDirs[d]).lexically_normal();
    const std::string instance = dir.filename().string();
    const std::string category = dir.parent_path().filename().string();
    importers::ImportOptions io;
    io.format = "washington";
    const importers::ImportPlan plan = importers::planImport(dir.string(), io);
    for (size_t i = 0; i < plan.frames.size(); ++i) {
      job.checkCancelled();
      const std::string depthPath = plan.frames[i].depth;
      std::string stem = fs::path(depthPath).filename().string();
      if (stem.size() > 10 && stem.substr(stem.size() - 10) == "_depth.png") stem.resize(stem.size() - 10);
      const std::string maskPath = (fs::path(depthPath).parent_path() / (stem + "_mask.png")).string();
      if (!fs::exists(maskPath)) {
        ++skipped[stem + ": no mask"];
        continue;
      }
      const io::Frame f = importers::loadImportedFrame(plan, static_cast<int>(i));
      io::ImageExpectation expect;
      expect.width = f.depth.cols, expect.height = f.depth.rows, expect.role = "object mask";
      const cv::Mat raw = io::readImageChecked(maskPath, expect);
      cv::Mat m(raw.size(), CV_8U, cv::Scalar(0));
      std::vector<cv::Mat> channels;
      cv::split(raw, channels);
      for (const cv::Mat& ch : channels) m |= ch != 0;
      LabelledObject v;
      std::string why;
      if (!viewObject(f, plan.info.rig, m != 0, o, v.object, why)) {
        ++skipped[stem + ": " + why];
        continue;
      }
      v.className = category;
      v.instance = instance;
      v.view = stem;
      v.sequence = dir.string();
      v.frame = static_cast<int>(i);
      views.push_back(std::move(v));
      job.report(++done, -1, stem);
    }
  }
  return views;
}

std::vector<LabelledObject> sceneViews(const std::string& folder, const std::string& matPath, const LabelledViewsOptions& o,
                                       const JobControl& job, std::map<std::string, int>& skipped, std::string& summary) {
  if (o.objects != ViewObjects::Segment)
    throw InvalidArgumentError(folder + ": UW RGB-D Scenes label their objects with boxes, not masks: use the segmented objects "
                                        "(--objects segment), which are matched to the boxes");
  const auto boxes = importers::readUwSceneBoxes(matPath);
  importers::ImportOptions io;
  io.format = "washington";
  const importers::ImportPlan plan = importers::planImport(folder, io);
  if (plan.frames.size() != boxes.size())
    throw BadInputError(matPath, "has boxes for " + std::to_string(boxes.size()) + " frames, " + folder + " holds " +
                                     std::to_string(plan.frames.size()));
  const std::string sequence = fs::absolute(folder).lexically_normal().string();
  std::vector<LabelledObject> views;
  MatchCount total;
  const int n = static_cast<int>(plan.frames.size());
  for (int i = 0; i < n; ++i) {
    job.checkCancelled();
    const io::Frame f = importers::loadImportedFrame(plan, i);
    FrameObjects fo;
    try {
      fo = segmentObjects(f, plan.info.rig, o.segmentation);
    } catch (const InvalidArgumentError& e) {
      throw BadInputError(folder + " frame " + std::to_string(i) + " (" + plan.frames[static_cast<size_t>(i)].key + ")", e.what());
    }
    std::vector<cv::Rect> det, gt;
    for (const auto& ob : fo.objects) det.push_back(ob.box);
    for (const auto& b : boxes[static_cast<size_t>(i)]) gt.push_back(b.box);
    const auto pairs = matchBoxPairs(det, gt, o.minBoxIoU);
    total += MatchCount{static_cast<int>(det.size()), static_cast<int>(gt.size()), static_cast<int>(pairs.size())};
    if (pairs.size() < gt.size()) skipped["labelled boxes without a detection at IoU " + std::to_string(o.minBoxIoU).substr(0, 4)] +=
                                  static_cast<int>(gt.size() - pairs.size());
    // In the labelled boxes' order, so a frame's views do not depend on how the matching ran.
    std::vector<const BoxPair*> byTruth(gt.size(), nullptr);
    for (const auto& p : pairs) byTruth[static_cast<size_t>(p.truth)] = &p;
    for (size_t t = 0; t < gt.size(); ++t) {
      if (!byTruth[t]) continue;
      const importers::LabelledBox& b = boxes[static_cast<size_t>(i)][t];
      LabelledObject v;
      v.object = fo.objects[static_cast<size_t>(byTruth[t]->detection)];
      v.className = b.category;
      v.instance = b.category + "_" + std::to_string(b.instance);
      v.view = plan.frames[static_cast<size_t>(i)].key + " " + v.instance;
      v.sequence = sequence;
      v.frame = i;
      views.push_back(std::move(v));
    }
    job.report(i + 1, n, "frame " + std::to_string(i + 1) + " of " + std::to_string(n) + ": " + std::to_string(pairs.size()) + " of " +
                             std::to_string(gt.size()) + " labelled boxes detected");
  }
  char buf[256];
  std::snprintf(buf, sizeof buf, "%d frames, %d labelled boxes, %d detections, %d matched at box IoU %.2f (precision %.3f, recall %.3f)", n,
                total.truths, total.detections, total.matched, o.minBoxIoU, total.precision(), total.recall());
  summary = buf;
  return views;
}

}  // namespace

std::string sceneBoxesFile(const std::string& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return {};
  fs::path dir = fs::absolute(folder).lexically_normal();
  if (dir.filename().empty()) dir = dir.parent_path();  // "table_1/"
  const std::string name = dir.filename().string();
  for (const fs::path& c : {dir.parent_path() / (name + ".mat"), dir / (name + ".mat")})
    if (fs::is_regular_file(c, ec)) return c.string();
  return {};
}

std::vector<LabelledObject> loadLabelledViews(const std::string& input, const LabelledViewsOptions& o, const JobControl& job,
                                              std::string* note) {
  o.segmentation.validate();
  if (!fs::exists(input)) throw FileNotFoundError(input, "no such folder of labelled object views");
  if (!fs::is_directory(input))
    throw BadInputError(input, "is not a folder (labelled object views are UW RGB-D Object or Scenes folders or object-views recordings)");
  std::map<std::string, int> skipped;
  std::string summary;
  const std::string mat = sceneBoxesFile(input);
  std::vector<LabelledObject> views = fs::exists(fs::path(input) / "recording.json") ? syntheticViews(input, o, job, skipped)
                                      : !mat.empty()                                 ? sceneViews(input, mat, o, job, skipped, summary)
                                                                                     : washingtonViews(input, o, job, skipped);
  if (note) {
    std::string s = summary;
    int total = 0;
    for (const auto& [why, n] : skipped) total += n;
    if (total) {
      s += (s.empty() ? "" : "; ") + std::to_string(total) + " view(s) skipped";
      int shown = 0;
      for (const auto& [why, n] : skipped)
        if (shown++ < 5) s += "; " + why;
    }
    *note = s;
  }
  return views;
}

}  // namespace tof::objects
