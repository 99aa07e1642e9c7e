#pragma once
// Recording format v1: a folder holding a manifest (recording.json), the rig calibration
// (calibration.json) and one image per stream and frame. See docs in README "Recording
// format v1". Reading is lazy: opening reads only the manifest and calibration.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/camera/rig.h"
#include "core/io/frame.h"
#include "core/labels/class_table.h"

namespace tof::serial {
class StagingFolder;
}

namespace tof::io {

enum class DepthEncoding {
  Float32Tiff,  ///< depth/NNNNNN.tiff, 32-bit float metres, NaN invalid (lossless)
  Uint16PngMm,  ///< depth/NNNNNN.png, 16-bit millimetres, 0 invalid (as most sensors write)
};

enum class ColourEncoding { Png, Jpeg };

/// Everything about a recording except its frames.
struct RecordingInfo {
  std::string name;
  std::string description;
  Rig rig;
  DepthEncoding depthEncoding = DepthEncoding::Float32Tiff;
  ColourEncoding colourEncoding = ColourEncoding::Png;
  bool hasAmplitude = true;  ///< false for RGB-D sensors and datasets without amplitude / IR
  bool hasConfidence = false;
  bool hasGroundTruth = false;
  labels::ClassTable classes;  ///< the classes of the ground truth, if any
};

/// Per-frame entry of the index.
struct FrameIndexEntry {
  std::int64_t tofTimestampNs = 0;
  std::vector<std::int64_t> colourTimestampNs;
};

class RecordingReader {
 public:
  /// Reads the manifest and calibration of the recording folder. Throws FileNotFoundError,
  /// BadInputError or UnsupportedFormatError naming the file and the problem. With
  /// `checkFrameSizes`, also refuses (BadInputError naming the image, both sizes and the
  /// calibration file) a calibration whose cameras are larger than the frames read
  /// (kMaxDepthSide, kMaxColourSide) and images whose headers disagree with the calibration's
  /// image sizes, over a sample of frames: the first, the last and up to 30 spread between
  /// (headers only, about 0.03 ms a file; docs/recordings.md, "Frames a reader refuses"). Files
  /// missing or unreadable there are left to readFrame. `tofcli validate` opens without it to
  /// report every broken frame.
  explicit RecordingReader(const std::string& folder, bool checkFrameSizes = true);

  const std::string& folder() const { return folder_; }
  const RecordingInfo& info() const { return info_; }
  const Rig& rig() const { return info_.rig; }
  int frameCount() const { return static_cast<int>(index_.size()); }
  const FrameIndexEntry& indexEntry(int i) const;

  /// Loads frame i from disk, checking every image's size and type. Safe to call from several
  /// threads at once.
  Frame readFrame(int i) const;
  /// Only frame i's depth (metres, the calibration's depth correction applied): for thumbnails
  /// and overviews that need nothing else.
  cv::Mat readDepth(int i) const;

 private:
  void checkFrameSizesAgainstRig(const std::string& calibration) const;

  std::string folder_;
  RecordingInfo info_;
  std::vector<FrameIndexEntry> index_;
};

/// Writes a recording into a hidden sibling folder and moves it into place on commit(), so a
/// crash or cancel never leaves a half-written recording where a reader would look. The staging
/// folders that killed writers left beside the same folder are removed when the next one starts
/// (serial/staging_folder.h).
class RecordingWriter {
 public:
  /// Throws WriteError if `folder` exists and `overwrite` is false, or if it cannot be created.
  RecordingWriter(const std::string& folder, RecordingInfo info, bool overwrite = false);
  ~RecordingWriter();  ///< discards everything if commit() was not called
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  /// Checks the frame against the rig (sizes, types, one colour image per colour camera).
  void addFrame(const Frame& frame);
  int frameCount() const { return static_cast<int>(index_.size()); }
  /// The hidden folder the recording is written into until commit(): where a writer puts extra
  /// files that belong to the recording (the synthetic rig's instance truth), so they appear with it.
  const std::string& stagingFolder() const { return staging_; }
  /// Writes manifest and calibration, then moves the folder into place.
  void commit();

 private:
  std::string folder_, staging_;
  std::unique_ptr<serial::StagingFolder> stagingFolder_;
  RecordingInfo info_;
  bool overwrite_ = false, committed_ = false;
  std::vector<FrameIndexEntry> index_;
};

/// For a recording of 16-bit millimetre depth PNGs: a warning naming the file and the largest
/// value when no depth pixel of the first `frames` frames exceeds 255 (at most 0.255 m: 8-bit
/// depth saved as 16-bit, or a scale lost on the way), else "". Decodes those frames' depth.
std::string depthRangeWarning(const RecordingReader& reader, int frames = 3);

/// Replaces a recording's calibration with `rig` (a calibration made from a checkerboard
/// recording of the same rig). The cameras must match: the ToF image size, the number of colour
/// cameras and their image sizes (InvalidArgumentError saying which differs). The previous
/// calibration is kept as calibration.previous.json; both files are written atomically.
void applyRigToRecording(const Rig& rig, const std::string& folder);

/// File names inside a recording folder, for tools and tests.
std::string recordingManifestName();
std::string frameFileName(int index, const char* extension);

}  // namespace tof::io
