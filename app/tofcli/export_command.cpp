// tofcli export: a frame's cloud (PLY / PCD with colour, labels, posteriors), its images, or a
// frame range of a recording as a new recording in format v1.
#include <cstdio>
#include <filesystem>

#include "app/tofcli/cli_common.h"
#include "core/error/errors.h"
#include "core/exporters/cloud_export.h"
#include "core/features/frame_features.h"
#include "core/forest/model_file.h"
#include "core/geometry/point_cloud.h"
#include "core/io/image_io.h"
#include "core/io/indexed_png.h"
#include "core/io/recording.h"
#include "core/registration/registration.h"

namespace fs = std::filesystem;

namespace tofcli {
namespace {

struct ExportArgs {
  std::string recording, cloud, images, outRecording, model, frames;
  int frame = 0;
  bool overwrite = false, quiet = false;
  int threads = 0;
};

void exportFrame(const ExportArgs& a) {
  const tof::io::RecordingReader reader(a.recording);
  const tof::io::Frame f = reader.readFrame(a.frame);
  const tof::Rig& rig = reader.rig();
  tof::exporters::CloudFields fields;
  fields.points = tof::geometry::backProject(f.depth, rig.tof);
  if (!f.colour.empty()) fields.colour = tof::registration::registerColour(fields.points, rig, f.colour).colour;
  tof::labels::ClassTable classes = reader.info().classes;
  fields.labels = f.groundTruth;
  if (!a.model.empty()) {
    const tof::forest::PixelModel model = tof::forest::readPixelModel(a.model);
    const auto prepared = tof::features::prepareFrame(f, rig, tof::forest::predictionSpec(model), model.preprocess);
    const tof::forest::PixelPrediction pred = tof::forest::predictFrame(model, prepared);
    fields.labels = pred.label;
    fields.posterior = pred.posterior;
    for (const auto& c : model.classes.classes()) fields.classNames.push_back(c.name);
    classes = model.classes;
  }
  if (!a.cloud.empty()) {
    tof::exporters::cloudFormatOf(a.cloud);  // a wrong extension fails before any work
    checkWritable(a.cloud);
    const long n = tof::exporters::writeCloud(a.cloud, fields);
    std::printf("wrote %s: %ld points%s%s%s\n", a.cloud.c_str(), n, fields.colour.empty() ? "" : ", colour",
                fields.labels.empty() ? "" : (a.model.empty() ? ", ground-truth labels" : ", predicted labels"),
                fields.posterior.empty() ? "" : ", posteriors");
  }
  if (!a.images.empty()) {
    if (fs::exists(a.images) && !fs::is_directory(a.images)) throw tof::WriteError(a.images, "exists and is not a folder");
    fs::create_directories(a.images);
    const fs::path dir(a.images);
    char stem[32];
    std::snprintf(stem, sizeof stem, "%06d", a.frame);
    const std::string s(stem);
    tof::io::writeImageAtomic((dir / (s + "_depth.tiff")).string(), f.depth);
    tof::io::writeImageAtomic((dir / (s + "_depth_mm.png")).string(), tof::io::depthToMillimetres(f.depth));
    if (!f.amplitude.empty()) tof::io::writeImageAtomic((dir / (s + "_amplitude.png")).string(), f.amplitude);
    for (size_t c = 0; c < f.colour.size(); ++c)
      tof::io::writeImageAtomic((dir / (s + "_colour" + std::to_string(c) + ".png")).string(), f.colour[c]);
    if (!fields.labels.empty())
      tof::io::writeIndexedPng((dir / (s + "_labels.png")).string(), fields.labels, tof::io::paletteOf(classes));
    std::printf("wrote the images of frame %d to %s\n", a.frame, a.images.c_str());
  }
}

void exportRecording(const ExportArgs& a) {
  const tof::io::RecordingReader reader(a.recording);
  std::vector<int> frames = parseFrameList(a.frames);
  if (frames.empty())
    for (int i = 0; i < reader.frameCount(); ++i) frames.push_back(i);
  for (int i : frames) (void)reader.indexEntry(i);  // every frame exists, before anything is written
  checkWritable(fs::absolute(a.outRecording).string());
  tof::io::RecordingWriter writer(a.outRecording, reader.info(), a.overwrite);
  const tof::JobControl job{stderrProgress(a.quiet), nullptr};
  for (size_t k = 0; k < frames.size(); ++k) {
    job.report(static_cast<long>(k), static_cast<long>(frames.size()), "exporting frames");
    writer.addFrame(reader.readFrame(frames[k]));
  }
  writer.commit();
  job.report(static_cast<long>(frames.size()), static_cast<long>(frames.size()), "exporting frames");
  std::printf("wrote %s (%zu frames)\n", a.outRecording.c_str(), frames.size());
}

}  // namespace

void registerExport(CLI::App& app) {
  auto a = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand("export", "Export a frame's cloud (PLY/PCD with colour, labels and posteriors), its "
                                               "images, or frames of a recording as a new recording");
  cmd->add_option("recording", a->recording, "recording folder")->required();
  cmd->add_option("-f,--frame", a->frame, "frame for --cloud and --images")->capture_default_str();
  cmd->add_option("--cloud", a->cloud, "write the frame's cloud here (.ply: valid points; .pcd: organized, NaN where invalid)");
  cmd->add_option("--images", a->images, "write the frame's depth (float TIFF m, 16-bit PNG mm), amplitude, colour and labels here");
  cmd->add_option("--model", a->model, "label the cloud with this model's prediction and add its posterior per class");
  cmd->add_option("--recording", a->outRecording, "write the frames of --frames as a new recording (format v1)");
  cmd->add_option("--frames", a->frames, "frames for --recording, e.g. 0-9,20 (default: all)");
  cmd->add_flag("--overwrite", a->overwrite, "replace an existing recording at --recording");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress on stderr");
  addThreadsOption(cmd, a->threads);
  cmd->callback([a] {
    ThreadLimit limit(a->threads);
    if (a->cloud.empty() && a->images.empty() && a->outRecording.empty())
      throw tof::InvalidArgumentError("nothing to export: give --cloud FILE, --images FOLDER or --recording FOLDER");
    if (!a->cloud.empty() || !a->images.empty()) exportFrame(*a);
    if (!a->outRecording.empty()) exportRecording(*a);
  });
}

}  // namespace tofcli
