#include "core/forest/batch_predict.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/error/errors.h"
#include "core/features/frame_features.h"
#include "core/forest/pixel_forest.h"
#include "core/serial/atomic_file.h"
#include "core/io/indexed_png.h"
#include "core/io/npy.h"
#include "core/io/recording.h"
#include "core/serial/utf8.h"

namespace fs = std::filesystem;

namespace tof::forest {

BatchPredictResult predictRecording(const PixelModel& model, const io::RecordingReader& reader, const std::string& folder,
                                    const BatchPredictOptions& o, const JobControl& job) {
  const fs::path out = fs::absolute(folder);
  if (fs::exists(out) && !o.overwrite) throw WriteError(folder, "exists; allow overwriting to replace it");
  if (!fs::is_directory(out.parent_path()))
    throw WriteError(folder, "its folder " + out.parent_path().string() +
                                 (fs::exists(out.parent_path()) ? " is a file, not a folder" : " does not exist"));
  std::vector<int> frames = o.frames;
  if (frames.empty())
    for (int i = 0; i < reader.frameCount(); ++i) frames.push_back(i);
  for (int f : frames) (void)reader.indexEntry(f);  // every frame exists, before any work
  const fs::path staging = out.parent_path() / ("." + out.filename().string() + ".partial");
  std::error_code ec;
  fs::remove_all(staging, ec);
  BatchPredictResult result;
  try {
    for (const char* sub : {"labels", "posteriors", "entropy"}) {
      fs::create_directories(staging / sub, ec);
      if (ec) throw WriteError((staging / sub).string(), "cannot create folder: " + ec.message());
    }
    const std::vector<labels::Rgb> palette = io::paletteOf(model.classes);
    double seconds = 0;
    for (size_t k = 0; k < frames.size(); ++k) {
      job.checkCancelled();
      char name[32];
      std::snprintf(name, sizeof name, "%06d", frames[k]);
      job.report(static_cast<long>(k), static_cast<long>(frames.size()), std::string("predicting frame ") + name);
      const features::FrameFeatures ff = features::prepareFrame(reader.readFrame(frames[k]), reader.rig(), predictionSpec(model), model.preprocess, job);
      const auto t0 = std::chrono::steady_clock::now();
      const PixelPrediction pred = predictFrame(model, ff);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      io::writeIndexedPng((staging / "labels" / (std::string(name) + ".png")).string(), pred.label, palette);
      if (o.posteriors) io::writeNpy((staging / "posteriors" / (std::string(name) + ".npy")).string(), pred.posterior);
      io::writeNpy((staging / "entropy" / (std::string(name) + ".npy")).string(), pred.entropy);
    }
    nlohmann::json classes = nlohmann::json::array();
    for (const labels::ClassInfo& c : model.classes.classes())
      classes.push_back({{"id", c.id}, {"name", c.name}, {"colour", {c.colour.r, c.colour.g, c.colour.b}}});
    serial::writeFileAtomic((staging / "classes.json").string(),
                            nlohmann::json({{"posteriorChannels", classes}, {"model", serial::asUtf8(o.modelName)}, {"recording", serial::asUtf8(reader.folder())},
                                    {"frames", frames}})
                            .dump(2) +
                        "\n");
    job.checkCancelled();
    if (fs::exists(out)) fs::remove_all(out);
    fs::rename(staging, out, ec);
    if (ec) throw WriteError(folder, "cannot move the predictions into place: " + ec.message());
    job.report(static_cast<long>(frames.size()), static_cast<long>(frames.size()), "predicting frames");
    result.frames = static_cast<int>(frames.size());
    result.forestMsPerFrame = frames.empty() ? 0 : 1000 * seconds / static_cast<double>(frames.size());
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  return result;
}

}  // namespace tof::forest
