// tofcli objects: whole objects on a table (seeds 001 and 002). `segment` writes, for every frame
// in order, the objects core/objects/segmentation finds, as JSON (and the label images as
// indexed PNGs).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/tofcli/cli_common.h"
#include "app/tofcli/segmentation_options.h"
#include "core/error/errors.h"
#include "core/importers/import_plan.h"
#include "core/serial/atomic_file.h"
#include "core/io/indexed_png.h"
#include "core/io/recording.h"
#include "core/importers/uw_scene_boxes.h"
#include "core/objects/detection_match.h"
#include "core/objects/segmentation.h"
#include "core/synth/instance_truth.h"

namespace tofcli {
namespace {

/// Frames of a recording folder (recording.json) or of any source `tofcli import` reads.
class FrameSource {
 public:
  FrameSource(const std::string& path, const std::string& format) {
    if (std::filesystem::exists(std::filesystem::path(path) / "recording.json")) {
      reader_ = std::make_unique<tof::io::RecordingReader>(path);
    } else {
      if (!std::filesystem::exists(path)) throw tof::FileNotFoundError(path, "no such recording or import source");
      tof::importers::ImportOptions options;
      options.format = format;
      plan_ = std::make_unique<tof::importers::ImportPlan>(tof::importers::planImport(path, options));
    }
  }
  int frames() const { return reader_ ? reader_->frameCount() : static_cast<int>(plan_->frames.size()); }
  const tof::Rig& rig() const { return reader_ ? reader_->rig() : plan_->info.rig; }
  tof::io::Frame frame(int i) const { return reader_ ? reader_->readFrame(i) : tof::importers::loadImportedFrame(*plan_, i); }
  std::string describe() const { return reader_ ? "recording" : "import source (" + plan_->format + ")"; }

 private:
  std::unique_ptr<tof::io::RecordingReader> reader_;
  std::unique_ptr<tof::importers::ImportPlan> plan_;
};

/// Distinct colours for object ids (0 black): hues a golden angle apart.
std::vector<tof::labels::Rgb> objectPalette() {
  std::vector<tof::labels::Rgb> p(256);
  for (int i = 1; i < 256; ++i) {
    const double h = std::fmod(i * 137.508, 360.0) / 60.0, s = 0.75, v = i % 2 ? 1.0 : 0.8;
    const double c = v * s, x = c * (1 - std::abs(std::fmod(h, 2.0) - 1)), m = v - c;
    double r = 0, g = 0, b = 0;
    switch (static_cast<int>(h)) {
      case 0: r = c, g = x; break;
      case 1: r = x, g = c; break;
      case 2: g = c, b = x; break;
      case 3: g = x, b = c; break;
      case 4: r = x, b = c; break;
      default: r = c, b = x; break;
    }
    p[static_cast<size_t>(i)] = {static_cast<std::uint8_t>(std::lround(255 * (r + m))), static_cast<std::uint8_t>(std::lround(255 * (g + m))),
                                 static_cast<std::uint8_t>(std::lround(255 * (b + m)))};
  }
  return p;
}

nlohmann::json round3(const Eigen::Vector3f& v) {
  auto r = [](float f) { return std::isfinite(f) ? std::round(static_cast<double>(f) * 1e5) / 1e5 : 0.0; };
  return nlohmann::json::array({r(v.x()), r(v.y()), r(v.z())});
}

nlohmann::json objectJson(const tof::objects::SegmentedObject& o) {
  nlohmann::json j;
  j["id"] = o.id;
  j["box"] = {o.box.x, o.box.y, o.box.width, o.box.height};
  j["pixels"] = o.pixelCount;
  j["centroid"] = round3(o.centroid);
  j["half_extent"] = round3(o.halfExtent);
  j["touches_border"] = o.touchesBorder;
  j["merged"] = o.merged;
  if (!o.colourBox.empty()) j["colour_box"] = {o.colourBox.x, o.colourBox.y, o.colourBox.width, o.colourBox.height};
  if (o.classId != 0) {
    j["class"] = o.className;
    j["confidence"] = o.confidence;
  }
  return j;
}

}  // namespace

void registerObjects(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("objects", "Whole objects on a table: segmentation (seeds 001 and 002)");
  cmd->require_subcommand(1);
  registerObjectModelCommands(cmd);  // describe, train, crossval, predict (objects_model_commands.cpp)
  registerObjectTrackCommand(cmd);   // track (objects_track_command.cpp)

  struct SegmentArgs {
    std::string recording, json, masks, format = "auto", truthBoxes;
    double iou = 0.5;
    int truthMinPixels = 50;
    SegmentationArgs segmentation;  // segmentation_options.h
    int threads = 2;
    bool quiet = false;
  };
  auto a = std::make_shared<SegmentArgs>();
  CLI::App* seg = cmd->add_subcommand("segment", "Find the objects of every frame; write them as JSON (and label PNGs)");
  seg->add_option("recording", a->recording, "Recording folder, or any source tofcli import reads (e.g. a UW RGB-D scene folder)")->required();
  seg->add_option("--json", a->json, "Output JSON file")->required();
  seg->add_option("--format", a->format, "Import format when RECORDING is not a recording folder (as tofcli import --format)")
      ->capture_default_str();
  seg->add_option("--masks", a->masks, "Also write each frame's object labels as DIR/NNNNNN.png (palette PNG, value = object id)");
  addSegmentationOptions(seg, a->segmentation, true);
  seg->add_option("--truth-boxes", a->truthBoxes,
                  "UW RGB-D Scenes annotations (e.g. table_1.mat, cell k = frame k): print and store box precision / recall");
  seg->add_option("--iou", a->iou, "--truth-boxes: smallest box IoU of a match; instance truth: smallest mask IoU")
      ->check(CLI::Range(0.01, 1.0))
      ->capture_default_str();
  seg->add_option("--truth-min-pixels", a->truthMinPixels, "Instance truth: true objects with fewer visible pixels are left out")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  addThreadsOption(seg, a->threads);
  seg->add_flag("-q,--quiet", a->quiet, "No progress on stderr");
  seg->footer(
      "JSON: {\"frames\": [{\"frame\": i, \"plane\": {normal, d, inliers, rms} or null, \"note\", \"objects\": [{\"id\",\n"
      "\"box\": [x, y, width, height] (depth-grid pixels), \"pixels\", \"centroid\" (metres, depth camera frame),\n"
      "\"half_extent\" (oriented box, metres), \"touches_border\", \"merged\", \"colour_box\"}]}]}. A frame without objects\n"
      "has a note saying why. With --truth-boxes, each frame's \"truth\" lists the labelled boxes and each matched object\n"
      "names its box (\"truth\": {\"box\": index, \"iou\"}). A recording with instance truth (tofcli synth --kind\n"
      "tabletop-objects) is scored by mask IoU against it (\"instance_evaluation\"). Example:\n"
      "  tofcli objects segment ../shared/data/washington_rgbd_samples/rgbd-scenes/table/table_1 --json table_1.json --masks masks");
  seg->callback([a] {
    tof::objects::SegmentationSettings s = segmentationSettings(a->segmentation);
    s.colourCrops = true;  // colour boxes in the JSON
    checkWritable(a->json);
    if (!a->masks.empty()) std::filesystem::create_directories(a->masks);
    ThreadLimit limit(a->threads);
    const FrameSource source(a->recording, a->format);
    const tof::ProgressSink progress = stderrProgress(a->quiet);
    const auto palette = objectPalette();
    std::vector<std::vector<tof::importers::LabelledBox>> truth;
    if (!a->truthBoxes.empty()) {
      truth = tof::importers::readUwSceneBoxes(a->truthBoxes);
      if (static_cast<int>(truth.size()) != source.frames())
        throw tof::BadInputError(a->truthBoxes, "has boxes for " + std::to_string(truth.size()) + " frames, the source has " +
                                                    std::to_string(source.frames()));
    }
    tof::objects::MatchCount all, inside, instances;
    const bool instanceTruth = std::filesystem::exists(std::filesystem::path(a->recording) / "recording.json") &&
                               tof::synth::hasInstanceTruth(a->recording);
    nlohmann::json frames = nlohmann::json::array();
    long objects = 0;
    int empty = 0;
    double ms = 0;
    for (int i = 0; i < source.frames(); ++i) {
      const tof::io::Frame f = source.frame(i);
      const auto t0 = std::chrono::steady_clock::now();
      tof::objects::FrameObjects fo;
      try {
        fo = tof::objects::segmentObjects(f, source.rig(), s);
      } catch (const tof::InvalidArgumentError& e) {
        throw tof::BadInputError(a->recording + " frame " + std::to_string(i), e.what());
      }
      ms += 1000 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      nlohmann::json j;
      j["frame"] = i;
      j["tof_timestamp_ns"] = f.tofTimestampNs;
      if (fo.plane.found())
        j["plane"] = {{"normal", round3(fo.plane.normal)}, {"d", std::round(fo.plane.d * 1e5) / 1e5}, {"inliers", fo.plane.inliers},
                      {"rms", std::round(fo.plane.rmsResidual * 1e6) / 1e6}};
      else
        j["plane"] = nullptr;
      if (!fo.note.empty()) j["note"] = fo.note;
      j["objects"] = nlohmann::json::array();
      for (const auto& o : fo.objects) j["objects"].push_back(objectJson(o));
      objects += static_cast<long>(fo.objects.size());
      if (!truth.empty()) {
        std::vector<cv::Rect> det, detInside, gt;
        for (const auto& o : fo.objects) {
          det.push_back(o.box);
          if (!o.touchesBorder) detInside.push_back(o.box);
        }
        nlohmann::json boxes = nlohmann::json::array();
        for (const auto& b : truth[static_cast<size_t>(i)]) {
          gt.push_back(b.box);
          boxes.push_back({{"category", b.category}, {"instance", b.instance}, {"box", {b.box.x, b.box.y, b.box.width, b.box.height}}});
        }
        const auto pairs = tof::objects::matchBoxPairs(det, gt, a->iou);
        for (const auto& p : pairs)  // which labelled box each matched object is
          j["objects"][static_cast<size_t>(p.detection)]["truth"] = {{"box", p.truth}, {"iou", std::round(p.iou * 1e4) / 1e4}};
        const tof::objects::MatchCount m{static_cast<int>(det.size()), static_cast<int>(gt.size()), static_cast<int>(pairs.size())};
        all += m;
        inside += tof::objects::matchBoxes(detInside, gt, a->iou);
        j["truth"] = {{"boxes", gt.size()}, {"matched", m.matched}, {"labelled", boxes}};
      }
      if (instanceTruth) {
        const cv::Mat t = tof::synth::readInstanceMask(a->recording, i, fo.labels.cols, fo.labels.rows);
        const auto m = tof::objects::matchMasks(fo.labels, t, a->iou, a->truthMinPixels);
        instances += m;
        j["instance_truth"] = {{"objects", m.truths}, {"matched", m.matched}};
      }
      empty += fo.objects.empty();
      frames.push_back(j);
      if (!a->masks.empty()) {
        cv::Mat idx;
        fo.labels.copyTo(idx);
        idx.setTo(255, fo.labels > 255);  // more than 255 objects: the rest share the last value
        char name[32];
        std::snprintf(name, sizeof name, "%06d.png", i);
        tof::io::writeIndexedPng((std::filesystem::path(a->masks) / name).string(), idx, palette);
      }
      if (progress) progress(i + 1, source.frames(), "frame " + std::to_string(i + 1) + " of " + std::to_string(source.frames()) + ": " +
                                           std::to_string(fo.objects.size()) + " object(s)");
    }
    nlohmann::json out;
    out["source"] = a->recording;
    out["settings"] = {{"plane", tof::objects::planeMethodName(s.plane)},
                       {"components", tof::objects::componentMethodName(s.components)},
                       {"plane_tolerance", s.planeTolerance},
                       {"band", {s.bandMin, s.bandMax}},
                       {"cell_size", s.cellSize},
                       {"neighbour_distance", s.neighbourDistance},
                       {"foreground_band", s.foregroundBand},
                       {"tray_distance", s.trayDistance},
                       {"min_points", s.minPoints},
                       {"seed", s.seed}};
    out["frames"] = frames;
    if (!truth.empty()) {
      out["evaluation"] = {{"truth_file", a->truthBoxes}, {"iou", a->iou}, {"truth_boxes", all.truths},
                           {"detections", all.detections}, {"matched", all.matched}, {"precision", all.precision()},
                           {"recall", all.recall()}, {"detections_off_border", inside.detections}, {"matched_off_border", inside.matched},
                           {"precision_off_border", inside.precision()}, {"recall_off_border", inside.recall()}};
      std::printf("boxes at IoU %.2f: %d labelled, %d detected, %d matched: precision %.3f, recall %.3f "
                  "(objects off the image border only: %d detected, precision %.3f, recall %.3f)\n",
                  a->iou, all.truths, all.detections, all.matched, all.precision(), all.recall(), inside.detections, inside.precision(),
                  inside.recall());
    }
    if (instanceTruth) {
      out["instance_evaluation"] = {{"iou", a->iou}, {"truth_min_pixels", a->truthMinPixels}, {"truth_objects", instances.truths},
                                    {"detections", instances.detections}, {"matched", instances.matched},
                                    {"precision", instances.precision()}, {"recall", instances.recall()}};
      std::printf("instance truth, masks at IoU %.2f (true objects of at least %d pixels): %d true, %d detected, %d matched: "
                  "precision %.3f, recall %.3f\n",
                  a->iou, a->truthMinPixels, instances.truths, instances.detections, instances.matched, instances.precision(),
                  instances.recall());
    }
    tof::serial::writeFileAtomic(a->json, out.dump(1) + "\n");
    std::printf("%d frame(s) of the %s %s: %ld object(s), %d frame(s) without any; segmentation %.2f ms a frame on average; wrote %s\n",
                source.frames(), source.describe().c_str(), a->recording.c_str(), objects, empty,
                source.frames() ? ms / source.frames() : 0.0, a->json.c_str());
  });
}

}  // namespace tofcli
