#include "core/io/recording.h"

#include <fcntl.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <opencv2/core.hpp>
#include <sstream>

#include "core/error/errors.h"
#include "core/memory/memory_bound.h"
#include "core/serial/atomic_file.h"
#include "core/serial/json_errors.h"
#include "core/serial/json_file.h"
#include "core/serial/staging_folder.h"
#include "core/io/image_io.h"
#include "core/labels/class_table_json.h"

namespace fs = std::filesystem;

namespace tof::io {
namespace {

constexpr const char* kFormat = "tofworkbench.recording";
constexpr int kVersion = 1;
constexpr const char* kManifest = "recording.json";
constexpr const char* kCalibration = "calibration.json";

const char* depthExtension(DepthEncoding e) { return e == DepthEncoding::Float32Tiff ? ".tiff" : ".png"; }
const char* colourExtension(ColourEncoding e) { return e == ColourEncoding::Png ? ".png" : ".jpg"; }
std::string colourFolder(size_t camera) { return "colour" + std::to_string(camera); }

std::string path(const std::string& folder, const std::string& sub, int index, const char* ext) {
  return (fs::path(folder) / sub / frameFileName(index, ext)).string();
}

cv::Mat millimetresToDepth(const cv::Mat& mm) {
  cv::Mat depth(mm.size(), CV_32FC1);
  for (int y = 0; y < mm.rows; ++y) {
    const auto* in = mm.ptr<std::uint16_t>(y);
    float* out = depth.ptr<float>(y);
    for (int x = 0; x < mm.cols; ++x) out[x] = in[x] == 0 ? NAN : static_cast<float>(in[x]) / 1000.0f;
  }
  return depth;
}

std::string depthEncodingName(DepthEncoding e) {
  return e == DepthEncoding::Float32Tiff ? "float32_tiff" : "uint16_png_mm";
}

// "frame 17's depth": what readImageChecked's messages call a frame's image.
std::string frameRole(int frame, const char* stream) { return "frame " + std::to_string(frame) + "'s " + stream; }

void checkSize(const cv::Mat& m, int w, int h, int type, const std::string& what, int frame) {
  if (m.cols != w || m.rows != h || m.type() != type)
    throw InvalidArgumentError("frame " + std::to_string(frame) + ": " + what + " is " + std::to_string(m.cols) +
                               "x" + std::to_string(m.rows) + " " + describeImageType(m.type()) +
                               ", the recording expects " + std::to_string(w) + "x" + std::to_string(h) + " " +
                               describeImageType(type));
}

}  // namespace

std::string recordingManifestName() { return kManifest; }

std::string frameFileName(int index, const char* extension) {
  char name[32];
  std::snprintf(name, sizeof name, "%06d%s", index, extension);
  return name;
}

// ---------------------------------------------------------------------------- reader

namespace {

// The frames whose headers opening checks: all of a short recording, else the first, the last
// and 30 spread evenly between.
std::vector<int> sampledFrames(int count) {
  constexpr int kSpread = 30;
  std::vector<int> out;
  if (count <= kSpread + 2) {
    for (int i = 0; i < count; ++i) out.push_back(i);
    return out;
  }
  out.push_back(0);
  for (int k = 1; k <= kSpread; ++k) out.push_back(static_cast<int>(static_cast<long long>(count - 1) * k / (kSpread + 1)));
  out.push_back(count - 1);
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

RecordingReader::RecordingReader(const std::string& folder, bool checkFrameSizes) try : folder_(folder) {
  if (!fs::is_directory(folder)) throw FileNotFoundError(folder, "recording folder not found");
  const std::string manifest = (fs::path(folder) / kManifest).string();
  if (!fs::exists(manifest))
    throw FileNotFoundError(manifest, "not a ToF Workbench recording (no " + std::string(kManifest) + ")");
  const nlohmann::json j = serial::readJsonFile(manifest);
  serial::checkFormat(j, kFormat, kVersion, manifest);

  info_.name = j.value("name", fs::path(folder).filename().string());
  info_.description = j.value("description", std::string());
  const std::string enc = serial::stringField(j, "depth_encoding", manifest);
  if (enc == "float32_tiff")
    info_.depthEncoding = DepthEncoding::Float32Tiff;
  else if (enc == "uint16_png_mm")
    info_.depthEncoding = DepthEncoding::Uint16PngMm;
  else
    throw UnsupportedFormatError(manifest, "unknown depth_encoding '" + enc + "'");
  const std::string cenc = j.value("colour_encoding", std::string("png"));
  if (cenc != "png" && cenc != "jpeg") throw UnsupportedFormatError(manifest, "unknown colour_encoding '" + cenc + "'");
  info_.colourEncoding = cenc == "png" ? ColourEncoding::Png : ColourEncoding::Jpeg;
  info_.hasAmplitude = j.value("has_amplitude", true);
  info_.hasConfidence = j.value("has_confidence", false);
  info_.hasGroundTruth = j.value("has_ground_truth", false);
  if (j.contains("classes")) info_.classes = labels::detail::classTableFromJson(j["classes"], manifest);

  const std::string calibration = (fs::path(folder) / serial::stringField(j, "calibration", manifest)).string();
  if (!fs::exists(calibration))
    throw FileNotFoundError(calibration, "the recording's calibration is missing (named in " + manifest + ")");
  info_.rig = readRig(calibration);

  const auto& frames = serial::field(j, "frames", manifest);
  if (!frames.is_array()) throw BadInputError(manifest, "\"frames\" must be an array");
  const size_t streams = 1 + info_.rig.colour.size();
  index_.reserve(frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    const auto& f = frames[i];
    if (!f.is_array() || f.size() != streams)
      throw BadInputError(manifest, "frame " + std::to_string(i) + " needs " + std::to_string(streams) +
                                        " timestamps (ToF, then each colour camera)");
    FrameIndexEntry e;
    for (size_t s = 0; s < streams; ++s) {
      if (!f[s].is_number_integer()) throw BadInputError(manifest, "frame " + std::to_string(i) + ": timestamp is not an integer");
      if (s == 0)
        e.tofTimestampNs = f[s].get<std::int64_t>();
      else
        e.colourTimestampNs.push_back(f[s].get<std::int64_t>());
    }
    if (!index_.empty() && e.tofTimestampNs < index_.back().tofTimestampNs)
      throw BadInputError(manifest, "frame " + std::to_string(i) + ": ToF timestamp goes back in time");
    index_.push_back(std::move(e));
  }
  if (j.contains("frame_count") && j["frame_count"] != frames.size())
    throw BadInputError(manifest, "\"frame_count\" says " + j["frame_count"].dump() + " but " +
                                      std::to_string(frames.size()) + " frames are listed");
  {
    // One decoded frame (depth as float, the 16-bit streams, colour as 8-bit BGR) must fit in
    // the machine: the calibration declares it, and the frame cache holds at least one.
    const double tofPixels = static_cast<double>(info_.rig.tof.width()) * info_.rig.tof.height();
    double bytes = tofPixels * (4 + (info_.hasAmplitude ? 2 : 0) + (info_.hasConfidence ? 2 : 0) + (info_.hasGroundTruth ? 2 : 0));
    for (const auto& c : info_.rig.colour) bytes += 3.0 * c.camera.width() * c.camera.height();
    memory::checkFitsInMemory(calibration, static_cast<std::uint64_t>(std::min(bytes, 1.8e19)),
                              "one frame of this recording (ToF " + std::to_string(info_.rig.tof.width()) + "x" +
                          std::to_string(info_.rig.tof.height()) + ", " + std::to_string(info_.rig.colour.size()) +
                          " colour camera(s))");
  }
  if (checkFrameSizes) checkFrameSizesAgainstRig(calibration);
} catch (const nlohmann::json::exception& e) {
  serial::throwJsonContentError((fs::path(folder) / kManifest).string(), e);
}

void RecordingReader::checkFrameSizesAgainstRig(const std::string& calibration) const {
  const CameraModel& tof = info_.rig.tof;
  checkFrameSizeBound(calibration, tof.width(), tof.height(), false, "the ToF camera's");
  for (size_t c = 0; c < info_.rig.colour.size(); ++c) {
    const CameraModel& cam = info_.rig.colour[c].camera;
    checkFrameSizeBound(calibration, cam.width(), cam.height(), true, "colour camera " + std::to_string(c) + "'s");
  }
  struct Stream {
    std::string sub;
    const char* extension;
    const CameraModel* camera;
    std::string role, cameraName;
  };
  std::vector<Stream> streams = {{"depth", depthExtension(info_.depthEncoding), &tof, "depth", "ToF camera"}};
  if (info_.hasAmplitude) streams.push_back({"amplitude", ".png", &tof, "amplitude", "ToF camera"});
  if (info_.hasConfidence) streams.push_back({"confidence", ".png", &tof, "confidence", "ToF camera"});
  if (info_.hasGroundTruth) streams.push_back({"ground_truth", ".png", &tof, "ground-truth label", "ToF camera"});
  for (size_t c = 0; c < info_.rig.colour.size(); ++c)
    streams.push_back({colourFolder(c), colourExtension(info_.colourEncoding), &info_.rig.colour[c].camera, "colour",
                       "colour camera " + std::to_string(c)});
  for (int i : sampledFrames(frameCount()))
    for (const Stream& s : streams) {
      const std::string file = path(folder_, s.sub, i, s.extension);
      cv::Size size;
      try {
        size = readImageSize(file, s.role);
      } catch (const BadInputError&) {
        continue;  // missing or broken: readFrame says so, for that frame
      }
      const int w = s.camera->width(), h = s.camera->height();
      if (size.width != w || size.height != h)
        throw BadInputError(file, "frame " + std::to_string(i) + "'s " + s.role + " image is " + std::to_string(size.width) +
                                      "x" + std::to_string(size.height) + ", but the calibration (" + calibration +
                                      ") gives the " + s.cameraName + " " + std::to_string(w) + "x" + std::to_string(h) +
                                      " images: images of another size than the calibration's (another camera mode, or "
                                      "resolutions mixed within the recording) are not read");
    }
}

const FrameIndexEntry& RecordingReader::indexEntry(int i) const {
  if (i < 0 || i >= frameCount())
    throw InvalidArgumentError("frame " + std::to_string(i) + " is outside the recording's 0.." +
                               std::to_string(frameCount() - 1));
  return index_[static_cast<size_t>(i)];
}

cv::Mat RecordingReader::readDepth(int i) const {
  (void)indexEntry(i);
  const int w = info_.rig.tof.width(), h = info_.rig.tof.height();
  const std::string depthPath = path(folder_, "depth", i, depthExtension(info_.depthEncoding));
  cv::Mat depth = info_.depthEncoding == DepthEncoding::Float32Tiff
                      ? readImageChecked(depthPath, {w, h, CV_32FC1, frameRole(i, "depth")})
                      : millimetresToDepth(readImageChecked(depthPath, {w, h, CV_16UC1, frameRole(i, "depth")}));
  applyDepthCorrection(depth, info_.rig.tofDepthCorrection);  // the calibration's, if it has one
  return depth;
}

Frame RecordingReader::readFrame(int i) const {
  const FrameIndexEntry& e = indexEntry(i);
  const CameraModel& tof = info_.rig.tof;
  const int w = tof.width(), h = tof.height();
  Frame f;
  f.tofTimestampNs = e.tofTimestampNs;
  f.colourTimestampNs = e.colourTimestampNs;
  f.colour.resize(info_.rig.colour.size());
  // The streams' files decoded side by side (PNG and TIFF decoders are single-threaded: a frame
  // with two colour images took twice as long read one file after the other). A broken file is
  // reported as before: the first of the frame's streams, in this order, that fails.
  std::vector<std::function<void()>> reads = {[&] { f.depth = readDepth(i); }};
  if (info_.hasAmplitude)
    reads.push_back([&] { f.amplitude = readImageChecked(path(folder_, "amplitude", i, ".png"), {w, h, CV_16UC1, frameRole(i, "amplitude")}); });
  if (info_.hasConfidence)
    reads.push_back([&] { f.confidence = readImageChecked(path(folder_, "confidence", i, ".png"), {w, h, CV_16UC1, frameRole(i, "confidence")}); });
  for (size_t c = 0; c < info_.rig.colour.size(); ++c)
    reads.push_back([&, c] {
      const CameraModel& cam = info_.rig.colour[c].camera;
      f.colour[c] = readImageChecked(path(folder_, colourFolder(c), i, colourExtension(info_.colourEncoding)),
                                     {cam.width(), cam.height(), CV_8UC3, frameRole(i, "colour")});
    });
  if (info_.hasGroundTruth)
    reads.push_back([&] { f.groundTruth = readImageChecked(path(folder_, "ground_truth", i, ".png"), {w, h, CV_16UC1, frameRole(i, "ground-truth label")}); });
  std::vector<std::exception_ptr> failed(reads.size());
  // Its own context: called inside another parallel loop that an error elsewhere cancels, the
  // reads must still all run (or the frame would come back partly empty, without an error).
  tbb::task_group_context own(tbb::task_group_context::isolated);
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, reads.size(), 1),
      [&](const tbb::blocked_range<size_t>& r) {
        for (size_t k = r.begin(); k != r.end(); ++k) {
          try {
            reads[k]();
          } catch (...) {
            failed[k] = std::current_exception();
          }
        }
      },
      own);
  for (const std::exception_ptr& error : failed)
    if (error) std::rethrow_exception(error);
  return f;
}

// ---------------------------------------------------------------------------- writer

namespace {

// A write into the staging folder failed (a full disk, a quota): the message names the
// recording's folder and the file within it rather than the hidden staging folder, and says
// what is at the target now (the staging folder goes with the writer).
[[noreturn]] void throwForTarget(const WriteError& e, const std::string& staging, const std::string& folder) {
  std::string what = e.what();
  if (what.rfind(staging + "/", 0) == 0) what.erase(0, staging.size() + 1);
  std::error_code ec;
  throw WriteError(folder, "cannot write the recording (" + what + "); " +
                               (fs::exists(folder, ec) ? "the recording there is as it was" : "nothing was written there"));
}

}  // namespace

RecordingWriter::RecordingWriter(const std::string& folder, RecordingInfo info, bool overwrite)
    : folder_(folder), info_(std::move(info)), overwrite_(overwrite) {
  info_.rig.validate(folder);
  if (fs::exists(folder)) {
    if (!overwrite) throw WriteError(folder, "already exists (choose another folder or allow overwriting)");
    if (!fs::exists(fs::path(folder) / kManifest))
      throw WriteError(folder, "exists and is not a recording; refusing to overwrite it");
  }
  const fs::path target = fs::absolute(folder);
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  if (ec) throw WriteError(target.parent_path().string(), "cannot create folder: " + ec.message());
  // (the staging folder removes what killed imports or generations to this folder left)
  stagingFolder_ = std::make_unique<serial::StagingFolder>(target);
  staging_ = stagingFolder_->path().string();
  std::vector<std::string> subs = {"depth"};
  if (info_.hasAmplitude) subs.push_back("amplitude");
  if (info_.hasConfidence) subs.push_back("confidence");
  if (info_.hasGroundTruth) subs.push_back("ground_truth");
  for (size_t c = 0; c < info_.rig.colour.size(); ++c) subs.push_back(colourFolder(c));
  for (const auto& s : subs) {
    fs::create_directories(fs::path(staging_) / s, ec);
    if (ec) throw WriteError(staging_, "cannot create folder: " + ec.message());  // the staging folder goes with it
  }
}

RecordingWriter::~RecordingWriter() = default;  // the staging folder goes unless committed

void RecordingWriter::addFrame(const Frame& f) {
  if (committed_) throw InvalidArgumentError("recording " + folder_ + " is already committed");
  const int i = frameCount();
  const int w = info_.rig.tof.width(), h = info_.rig.tof.height();
  checkSize(f.depth, w, h, CV_32FC1, "depth", i);
  if (info_.hasAmplitude) checkSize(f.amplitude, w, h, CV_16UC1, "amplitude", i);
  if (info_.hasConfidence) checkSize(f.confidence, w, h, CV_16UC1, "confidence", i);
  if (info_.hasGroundTruth) checkSize(f.groundTruth, w, h, CV_16UC1, "ground truth", i);
  if (f.colour.size() != info_.rig.colour.size() || f.colourTimestampNs.size() != info_.rig.colour.size())
    throw InvalidArgumentError("frame " + std::to_string(i) + " has " + std::to_string(f.colour.size()) +
                               " colour images, the rig has " + std::to_string(info_.rig.colour.size()) +
                               " colour cameras");
  for (size_t c = 0; c < f.colour.size(); ++c) {
    const auto& cam = info_.rig.colour[c].camera;
    checkSize(f.colour[c], cam.width(), cam.height(), CV_8UC3, "colour image " + std::to_string(c), i);
  }
  if (!index_.empty() && f.tofTimestampNs < index_.back().tofTimestampNs)
    throw InvalidArgumentError("frame " + std::to_string(i) + ": ToF timestamp goes back in time");

  try {
    const std::string depthPath = path(staging_, "depth", i, depthExtension(info_.depthEncoding));
    writeImageAtomic(depthPath, info_.depthEncoding == DepthEncoding::Float32Tiff ? f.depth : depthToMillimetres(f.depth));
    if (info_.hasAmplitude) writeImageAtomic(path(staging_, "amplitude", i, ".png"), f.amplitude);
    if (info_.hasConfidence) writeImageAtomic(path(staging_, "confidence", i, ".png"), f.confidence);
    if (info_.hasGroundTruth) writeImageAtomic(path(staging_, "ground_truth", i, ".png"), f.groundTruth);
    for (size_t c = 0; c < f.colour.size(); ++c)
      writeImageAtomic(path(staging_, colourFolder(c), i, colourExtension(info_.colourEncoding)), f.colour[c]);
  } catch (const WriteError& e) {
    throwForTarget(e, staging_, folder_);
  }
  index_.push_back({f.tofTimestampNs, f.colourTimestampNs});
}

// The calibration and the manifest, written into the staging folder by commit().
static void writeStagedIndex(const RecordingInfo& info_, const std::vector<FrameIndexEntry>& index_, const std::string& staging_) {
  writeRig(info_.rig, (fs::path(staging_) / kCalibration).string());
  nlohmann::json frames = nlohmann::json::array();
  for (const auto& e : index_) {
    nlohmann::json row = nlohmann::json::array({e.tofTimestampNs});
    for (auto t : e.colourTimestampNs) row.push_back(t);
    frames.push_back(row);
  }
  nlohmann::json j = {{"format", kFormat},
                      {"version", kVersion},
                      {"name", info_.name},
                      {"description", info_.description},
                      {"calibration", kCalibration},
                      {"depth_encoding", depthEncodingName(info_.depthEncoding)},
                      {"colour_encoding", info_.colourEncoding == ColourEncoding::Png ? "png" : "jpeg"},
                      {"has_amplitude", info_.hasAmplitude},
                      {"has_confidence", info_.hasConfidence},
                      {"has_ground_truth", info_.hasGroundTruth},
                      {"classes", labels::detail::classTableToJson(info_.classes)},
                      {"frame_count", index_.size()},
                      {"frames", frames}};
  serial::writeJsonFile((fs::path(staging_) / kManifest).string(), j);
}

void RecordingWriter::commit() {
  if (committed_) return;
  try {
    writeStagedIndex(info_, index_, staging_);
  } catch (const WriteError& e) {
    throwForTarget(e, staging_, folder_);
  }

  std::error_code ec;
  std::string old;
  if (fs::exists(folder_)) {
    // One atomic swap where the file system has it (Linux renameat2): at no moment is there no
    // recording at the target (a kill between two renames left none), and the old one lands in
    // the staging folder's place.
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, folder_.c_str(), RENAME_EXCHANGE) == 0) {
      committed_ = true;
      stagingFolder_->keep();
      fs::remove_all(staging_, ec);  // the old recording (a kill here leaves it to the next writer to remove)
      return;
    }
    old = staging_ + ".old";
    fs::rename(folder_, old, ec);
    if (ec) throw WriteError(folder_, "cannot move the existing recording aside: " + ec.message());
  }
  fs::rename(staging_, folder_, ec);
  if (ec) {
    if (!old.empty()) fs::rename(old, folder_);
    throw WriteError(folder_, "cannot move the new recording into place: " + ec.message());
  }
  committed_ = true;
  stagingFolder_->keep();
  if (!old.empty()) fs::remove_all(old, ec);
}

std::string depthRangeWarning(const RecordingReader& reader, int frames) {
  if (reader.info().depthEncoding != DepthEncoding::Uint16PngMm) return {};
  const int n = std::min(frames, reader.frameCount());
  const int w = reader.rig().tof.width(), h = reader.rig().tof.height();
  double largest = 0;
  for (int i = 0; i < n; ++i) {
    cv::Mat mm;
    try {
      mm = readImageChecked(path(reader.folder(), "depth", i, ".png"), {w, h, CV_16UC1, frameRole(i, "depth")});
    } catch (const Error&) {
      return {};  // readFrame reports it
    }
    double lo = 0, hi = 0;
    cv::minMaxLoc(mm, &lo, &hi);
    largest = std::max(largest, hi);
    if (largest > 255) return {};
  }
  if (n == 0) return {};
  std::ostringstream s;
  s << path(reader.folder(), "depth", 0, ".png") << ": no depth of the first " << n << " frame" << (n == 1 ? "" : "s")
    << " exceeds 255 mm (the largest is " << static_cast<int>(largest)
    << "): 8-bit depth saved as 16-bit, or depth in other units than millimetres? The recording reads it as at most "
       "0.255 m";
  return s.str();
}

void applyRigToRecording(const Rig& rig, const std::string& folder) {
  rig.validate(folder);
  const RecordingReader reader(folder);  // a readable recording, and its present calibration
  const Rig& now = reader.rig();
  auto size = [](const CameraModel& c) { return std::to_string(c.width()) + "x" + std::to_string(c.height()); };
  if (now.tof.width() != rig.tof.width() || now.tof.height() != rig.tof.height())
    throw InvalidArgumentError(folder + ": its ToF images are " + size(now.tof) + ", the calibration's ToF camera " + size(rig.tof));
  if (now.colour.size() != rig.colour.size())
    throw InvalidArgumentError(folder + ": it has " + std::to_string(now.colour.size()) + " colour cameras, the calibration " +
                               std::to_string(rig.colour.size()));
  for (size_t c = 0; c < rig.colour.size(); ++c)
    if (now.colour[c].camera.width() != rig.colour[c].camera.width() || now.colour[c].camera.height() != rig.colour[c].camera.height())
      throw InvalidArgumentError(folder + ": its colour camera " + std::to_string(c) + " is " + size(now.colour[c].camera) +
                                 ", the calibration's " + size(rig.colour[c].camera));
  const std::string manifest = (fs::path(folder) / kManifest).string();
  const fs::path calibration = fs::path(folder) / serial::stringField(serial::readJsonFile(manifest), "calibration", manifest);
  serial::writeFileAtomic((fs::path(folder) / "calibration.previous.json").string(), serial::readFileBytes(calibration.string()));
  writeRig(rig, calibration.string());
}

}  // namespace tof::io
