#include "core/importers/import_plan.h"

#include <filesystem>
#include <sstream>

#include "core/error/errors.h"
#include "core/importers/detail/file_layout.h"
#include "core/importers/format_registry.h"
#include "core/importers/image_frames.h"
#include "core/serial/utf8.h"

namespace fs = std::filesystem;

namespace tof::importers {

// ---------------------------------------------------------------------------- plan
//
// The steps every format shares; what differs between formats is behind FormatImporter
// (format_importer.h), found in the registry (format_registry.cpp).

namespace {

void checkOptions(const std::string& source, const ImportOptions& opt) {
  if (!fs::exists(source)) throw FileNotFoundError(source, "nothing to import here: no such file or folder");
  if (!(opt.framesPerSecond > 0)) throw InvalidArgumentError("the frame rate must be positive");
  if (!(opt.maxTimeGapS >= 0)) throw InvalidArgumentError("the maximum time gap must be 0 or more");
  if (opt.depthScale && !(*opt.depthScale > 0)) throw InvalidArgumentError("the depth scale must be positive");
}

// A folder's name, or a file's without its extension ("recording.mkv" -> "recording").
std::string recordingName(const std::string& source, const ImportOptions& opt) {
  const fs::path absoluteSource = fs::path(fs::absolute(source)).lexically_normal();
  std::string name = !opt.name.empty()               ? opt.name
                     : fs::is_regular_file(source) ? absoluteSource.stem().string()
                                                   : absoluteSource.filename().string();
  if (name.empty() || name == ".") name = fs::absolute(source).lexically_normal().parent_path().filename().string();
  return serial::asUtf8(name);  // a name recording.json shows: a Latin-1 folder's name in UTF-8
}

// At least one frame, at most --max-frames, and every file of every frame there.
void checkFrames(ImportPlan& plan, const ImportOptions& opt) {
  if (plan.frames.empty())
    throw BadInputError(plan.source, "no complete frames to import (see the notes: " +
                                         (plan.notes.empty() ? std::string("none") : plan.notes.back()) + ")");
  if (opt.maxFrames > 0 && plan.frames.size() > static_cast<size_t>(opt.maxFrames)) {
    plan.note(Text("importing the first %1 of %2 frames",
                   {Text::verbatim(std::to_string(opt.maxFrames)), Text::verbatim(std::to_string(plan.frames.size()))}));
    plan.frames.resize(static_cast<size_t>(opt.maxFrames));
  }
  for (const auto& f : plan.frames)
    for (const std::string* p : {&f.depth, &f.amplitude, &f.confidence, &f.colour, &f.labels, &f.cloud, &f.meta})
      if (!p->empty() && !fs::is_regular_file(*p)) throw FileNotFoundError(*p, "listed for frame " + f.key + " but missing");
}

}  // namespace

ImportPlan planImport(const std::string& source, const ImportOptions& opt) {
  checkOptions(source, opt);
  const importers::FormatImporter& format = importers::formatFor(source, opt.format);
  ImportPlan plan;
  plan.source = source;
  plan.format = format.id();
  plan.formatDescription = format.description();
  plan.info.name = recordingName(source, opt);
  plan.info.description = "imported from " + serial::asUtf8(source) + " (" + plan.format + ")";  // shown, not looked up
  plan.info.hasAmplitude = false;
  importers::ImportContext context{source, fs::is_directory(source) ? source : fs::path(source).parent_path().string(),
                                   opt, {}};

  format.planFrames(plan, context);
  checkFrames(plan, opt);
  format.planCameras(plan, context);
  if (opt.depthScale) {
    if (plan.depth.coding != DepthCoding::Linear)
      throw InvalidArgumentError("a depth scale applies to linear depth images; the " + plan.format +
                                 " format encodes depth its own way");
    plan.depth.metresPerUnit = *opt.depthScale;
  }
  if (!context.firstRawDepth.empty() && plan.depth.coding == DepthCoding::Linear)
    importers::warnIfEightBitDepth(plan, context.firstRawDepth);
  for (const auto& f : plan.frames)
    if (!f.labels.empty()) {
      format.planLabels(plan, context);
      break;
    }
  return plan;
}

// ---------------------------------------------------------------------------- frames

io::Frame loadImportedFrame(const ImportPlan& plan, int i) {
  if (i < 0 || static_cast<size_t>(i) >= plan.frames.size())
    throw InvalidArgumentError("frame " + std::to_string(i) + " is outside the import's 0.." +
                               std::to_string(static_cast<long>(plan.frames.size()) - 1));
  return importers::formatNamed(plan.format).loadFrame(plan, i);
}

void importRecording(const ImportPlan& plan, const std::string& folder, bool overwrite, const JobControl& job) {
  io::RecordingInfo info = plan.info;
  info.depthEncoding = io::DepthEncoding::Float32Tiff;  // lossless whatever the source's scale
  info.colourEncoding = io::ColourEncoding::Png;
  io::RecordingWriter writer(folder, info, overwrite);  // checks the target before any work
  const long n = static_cast<long>(plan.frames.size());
  for (long i = 0; i < n; ++i) {
    job.checkCancelled();
    job.report(i, n, "importing frames");
    writer.addFrame(loadImportedFrame(plan, static_cast<int>(i)));
  }
  job.checkCancelled();
  writer.commit();
  job.report(n, n, "importing frames");
}

std::string describePlan(const ImportPlan& plan) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(2);
  const CameraModel& t = plan.info.rig.tof;
  s << "format:      " << plan.format << " (" << plan.formatDescription << ")\n";
  s << "source:      " << plan.source << "\n";
  s << "frames:      " << plan.frames.size() << "\n";
  s << "depth:       " << t.width() << "x" << t.height();
  if (plan.frames.front().cloud.empty()) {
    // Float images (OpenEXR always, TIFF and .npy when float) hold metres; the convention is for integer ones.
    const std::string ext = importers::extensionOf(plan.frames.front().depth);
    if (ext == ".exr")
      s << ", metres (OpenEXR float)";
    else if (ext == ".tiff" || ext == ".tif" || ext == ".npy")
      s << ", " << plan.depth.describe() << " if integer, metres if float";
    else
      s << ", " << plan.depth.describe();
  }
  s << "\n";
  s << "intrinsics:  fx " << t.intrinsics().fx << "  fy " << t.intrinsics().fy << "  cx " << t.intrinsics().cx << "  cy "
    << t.intrinsics().cy << (t.distortion().isZero() ? "" : "  (with distortion)") << "\n";
  s << "             " << plan.intrinsicsSource << "\n";
  if (plan.radialDistance) s << "             distances along each pixel's ray, converted to z\n";
  s << "amplitude:   " << (plan.info.hasAmplitude ? "yes" : "none") << (plan.info.hasConfidence ? ", confidence: yes" : "")
    << "\n";
  if (plan.info.rig.colour.empty()) {
    s << "colour:      none\n";
  } else {
    const auto& c = plan.info.rig.colour[0];
    s << "colour:      " << c.camera.width() << "x" << c.camera.height() << ", fx " << c.camera.intrinsics().fx << ", "
      << (plan.colourRegisteredToDepth ? "registered to depth" : "own camera, pose from the calibration") << "\n";
  }
  if (plan.info.hasGroundTruth) {
    s << "labels:      ";
    for (const auto& c : plan.info.classes.classes()) s << c.id << " " << c.name << "  ";
    s << "\n";
  }
  if (!plan.frames.empty() && plan.frames.size() > 1) {
    const double span = (plan.frames.back().tofTimestampNs - plan.frames.front().tofTimestampNs) / 1e9;
    s << "duration:    " << span << " s\n";
  }
  for (const auto& n : plan.notes) s << "note:        " << n << "\n";
  return s.str();
}

}  // namespace tof::importers
