#include "core/objects/object_crops.h"

#include <cstdio>
#include <filesystem>
#include <system_error>
#include <vector>

#include "core/error/errors.h"
#include "core/io/image_io.h"
#include "core/objects/object_classifier.h"
#include "core/serial/atomic_file.h"
#include "core/serial/staging_folder.h"

namespace tof::objects {

namespace fs = std::filesystem;

std::string classFolderName(const std::string& className) {
  std::string out;
  for (unsigned char c : className) {
    const bool bad = c < 0x20 || c == 0x7f || c == '/' || c == '\\' || c == ':' || c == '*' || c == '?' || c == '"' || c == '<' ||
                     c == '>' || c == '|';
    out += bad ? '_' : static_cast<char>(c);
  }
  if (!out.empty() && out[0] == '.') out[0] = '_';
  return out.empty() ? "_" : out;
}

namespace {

void writePng(const std::string& path, const cv::Mat& image) { io::writeImageAtomic(path, image); }

}  // namespace

CropsExportSummary exportObjectCrops(const io::RecordingReader& reader, const std::string& folderText, const CropsExportOptions& options,
                                     const JobControl& job) {
  const fs::path folder = fs::path(folderText).lexically_normal();
  if (folderText.empty()) throw InvalidArgumentError("object crops: no folder given");
  {
    std::error_code ec;
    if (fs::exists(folder, ec)) {
      if (!fs::is_directory(folder, ec)) throw BadInputError(folderText, "exists and is not a folder: choose a new folder for the crops");
      if (!fs::is_empty(folder, ec)) throw BadInputError(folderText, "is not empty: choose a new or empty folder for the crops");
    }
  }
  SegmentationSettings seg = options.segmentation;
  seg.colourCrops = true;
  seg.validate();
  const fs::path parent = folder.has_parent_path() ? folder.parent_path() : fs::path(".");
  {
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec) throw WriteError(parent.string(), "could not create the folder: " + ec.message());
  }
  // Built in a staging folder of its own (removed unless the export reaches its end; it removes
  // those that killed exports to the same folder left).
  serial::StagingFolder staging(folder);

  CropsExportSummary summary;
  std::string index = "class,crop,mask,frame,id,confidence,colour_x,colour_y,colour_w,colour_h,depth_x,depth_y,depth_w,depth_h,pixels\n";
  int emptyFrames = 0;
  const int n = reader.frameCount();
  for (int i = 0; i < n; ++i) {
    job.checkCancelled();
    const io::Frame frame = reader.readFrame(i);
    FrameObjects found;
    try {
      found = segmentObjects(frame, reader.rig(), seg, JobControl{nullptr, job.cancel});
    } catch (const InvalidArgumentError& e) {
      throw BadInputError(reader.folder() + " frame " + std::to_string(i), e.what());
    }
    ++summary.frames;
    if (found.objects.empty()) ++emptyFrames;
    for (const SegmentedObject& o : found.objects) {
      job.checkCancelled();
      if (o.colourCrop.empty() || o.colourMask.empty() || o.colourCrop.size() != o.colourMask.size()) {
        ++summary.withoutColour;
        continue;
      }
      std::string cls = options.unnamedClass;
      float confidence = 0;
      if (options.classifier) {
        const ObjectPrediction p = options.classifier->classify(o);
        cls = p.classIndex >= 0 ? p.className : options.undecidedClass;
        confidence = p.confidence;
      }
      const std::string dir = classFolderName(cls);
      char stem[64];
      std::snprintf(stem, sizeof stem, "%05d_%d", i, o.id);
      const fs::path classDir = staging.path() / dir;
      std::error_code ec;
      fs::create_directory(classDir, ec);
      if (ec) throw WriteError(classDir.string(), "could not create the folder: " + ec.message());
      const std::string crop = std::string(stem) + ".png", mask = std::string(stem) + "_mask.png";
      writePng((classDir / crop).string(), o.colourCrop);
      writePng((classDir / mask).string(), o.colourMask);
      ++summary.objects;
      ++summary.perClass[dir];
      char line[512];
      std::snprintf(line, sizeof line, ",%s/%s,%s/%s,%d,%d,%.4f,%d,%d,%d,%d,%d,%d,%d,%d,%d\n", dir.c_str(), crop.c_str(), dir.c_str(),
                    mask.c_str(), i, o.id, confidence, o.colourBox.x, o.colourBox.y, o.colourBox.width, o.colourBox.height, o.box.x, o.box.y,
                    o.box.width, o.box.height, o.pixelCount);
      const bool quote = dir.find_first_of(",\"") != std::string::npos;
      std::string name = dir;
      if (quote) {
        name = "\"";
        for (char c : dir) name += c == '"' ? std::string("\"\"") : std::string(1, c);
        name += "\"";
      }
      index += name + line;
    }
    job.report(i + 1, n, "frame " + std::to_string(i + 1) + " of " + std::to_string(n) + ": " + std::to_string(summary.objects) + " object(s)");
  }
  job.checkCancelled();
  serial::writeFileAtomic((staging.path() / "crops.csv").string(), index);
  {
    std::error_code ec;
    if (fs::exists(folder, ec)) fs::remove(folder, ec);  // empty, checked above
    fs::rename(staging.path(), folder, ec);
    if (ec) throw WriteError(folderText, "could not move the crops into place: " + ec.message());
    staging.keep();
  }
  if (emptyFrames) summary.note += std::to_string(emptyFrames) + " frame(s) without objects";
  if (summary.withoutColour)
    summary.note += (summary.note.empty() ? "" : "; ") + std::to_string(summary.withoutColour) + " object(s) without a colour crop left out";
  return summary;
}

}  // namespace tof::objects
