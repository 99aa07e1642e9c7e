#include "core/project/label_export.h"

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/io/indexed_png.h"
#include "core/project/project.h"
#include "core/serial/atomic_file.h"

namespace fs = std::filesystem;

namespace tof::project {

int exportLabelImages(const Project& project, const std::string& recordingId, int frameCount, int width, int height,
                      const std::string& folder, bool overwrite, const JobControl& job) {
  if (!project.findRecording(recordingId)) throw InvalidArgumentError("the project has no recording '" + recordingId + "'");
  const fs::path out = fs::absolute(folder);
  if (fs::exists(out) && !overwrite) throw WriteError(folder, "exists; allow overwriting to replace it");
  if (!fs::is_directory(out.parent_path())) throw WriteError(folder, "its folder " + out.parent_path().string() + " does not exist");
  const fs::path staging = out.parent_path() / ("." + out.filename().string() + ".partial");
  std::error_code ec;
  fs::remove_all(staging, ec);
  int written = 0;
  try {
    fs::create_directories(staging / "labels", ec);
    if (ec) throw WriteError((staging / "labels").string(), "cannot create folder: " + ec.message());
    const std::vector<labels::Rgb> palette = io::paletteOf(project.classes);
    for (int i = 0; i < frameCount; ++i) {
      job.checkCancelled();
      job.report(i, frameCount, "exporting labels");
      if (!hasLabels(project, recordingId, i)) continue;
      const cv::Mat l = loadLabels(project, recordingId, i, width, height);
      if (cv::countNonZero(l) == 0) continue;
      char name[32];
      std::snprintf(name, sizeof name, "%06d.png", i);
      io::writeIndexedPng((staging / "labels" / name).string(), l, palette);
      ++written;
    }
    nlohmann::json classes = nlohmann::json::array();
    for (const labels::ClassInfo& c : project.classes.classes())
      classes.push_back({{"id", c.id}, {"name", c.name}, {"colour", {c.colour.r, c.colour.g, c.colour.b}}});
    serial::writeFileAtomic((staging / "classes.json").string(),
                            nlohmann::json({{"classes", classes}, {"project", project.name}, {"recording", recordingId},
                                    {"unlabelled", 0}})
                            .dump(2) +
                        "\n");
    job.checkCancelled();
    if (fs::exists(out)) fs::remove_all(out);
    fs::rename(staging, out, ec);
    if (ec) throw WriteError(folder, "cannot move the labels into place: " + ec.message());
    job.report(frameCount, frameCount, "exporting labels");
  } catch (const WriteError& e) {
    // A full disk: the message names the export folder and the file in it, not the staging folder.
    fs::remove_all(staging, ec);
    std::string what = e.what();
    if (what.rfind(staging.string() + "/", 0) == 0) what.erase(0, staging.string().size() + 1);
    throw WriteError(folder, "cannot export the labels (" + what + "); " +
                                 (fs::exists(out, ec) ? "the earlier export there is as it was" : "nothing was written there"));
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  return written;
}

}  // namespace tof::project
