#pragma once
// Importing recordings from sensors and public datasets into recording format v1.
//
// An import runs in two steps. planImport() looks at the source (a folder or a file), detects
// its format, pairs the streams of each frame, finds the intrinsics and validates what it can
// without decoding every image; it writes nothing. The plan can be shown to the user (format,
// frame count, intrinsics, notes such as unmatched frames) and its first frame previewed with
// loadImportedFrame(). importRecording() then converts every frame into a hidden staging
// folder and moves it into place only when all frames converted: a bad frame, a cancel or a
// full disk leaves nothing behind.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/camera/camera_model.h"
#include "core/error/text.h"
#include "core/importers/depth_coding.h"
#include "core/io/frame.h"
#include "core/io/recording.h"
#include "core/task/progress.h"

namespace tof::importers {

/// Formats planImport() knows, for --format and the import dialog.
struct ImportFormatInfo {
  std::string id;           ///< "tum", "images", ...
  std::string description;  ///< one line for help texts
};
const std::vector<ImportFormatInfo>& importFormats();

struct ImportOptions {
  std::string format = "auto";  ///< an id of importFormats(), or "auto"
  /// TUM: largest gap between a depth and a colour timestamp that still pairs them.
  double maxTimeGapS = 0.020;
  /// Overrides the format's depth scale (metres per unit of a linear 16-bit depth image).
  std::optional<double> depthScale;
  /// Image folders: file patterns relative to the source folder; one '*' stands for the part
  /// of the name that identifies the frame ("depth/*.png", "*_depth.png"). Empty: detected.
  std::string depthPattern, amplitudePattern, confidencePattern, colourPattern, labelPattern;
  /// The depth images hold distances along each pixel's ray (what SwissRanger and pmd cameras
  /// call "distance"), not z: converted to z = d / |ray| with the camera's intrinsics.
  bool radialDistance = false;
  /// Pair streams by the name part '*' matched (default) or by position after sorting.
  bool matchByIndex = false;
  /// A file with intrinsics (Open3D camera JSON, Azure Kinect calibration.json, PCL grabber
  /// XML, a 3x3 K matrix as text, or a ToF Workbench calibration.json). Overrides the source's.
  std::string intrinsicsFile;
  /// fx fy cx cy given directly; overrides everything else.
  std::optional<Intrinsics> intrinsics;
  /// Label images: a class-name file (JSON {"value": "name", ...} or lines "value name").
  std::string classFile;
  /// Frame rate used for timestamps when the source has none.
  double framesPerSecond = 30.0;
  int maxFrames = 0;  ///< 0: all
  std::string name;   ///< recording name; default: the source's folder name
};

/// Where one frame's data comes from.
struct ImportFrameSource {
  std::string key;  ///< what identifies the frame in the source (a name part, a timestamp)
  std::string depth, amplitude, confidence, colour, labels, cloud;
  std::string meta;  ///< YCB-Video's <key>-meta.mat (factor_depth, intrinsic_matrix), if there is one
  std::int64_t tofTimestampNs = 0, colourTimestampNs = 0;
};

struct ImportPlan {
  std::string source;            ///< the folder or file given
  std::string format;            ///< id of importFormats()
  std::string formatDescription; ///< what was detected, for people
  io::RecordingInfo info;            ///< rig (intrinsics), streams, classes
  std::string intrinsicsSource;  ///< where the intrinsics came from (intrinsicsFrom.str())
  Text intrinsicsFrom;           ///< the same as data, for a GUI to translate (core/error/text.h)
  DepthConvention depth;
  std::vector<ImportFrameSource> frames;
  std::vector<std::string> notes;  ///< unmatched frames, defaults assumed, ... (noteTexts' str())
  std::vector<Text> noteTexts;     ///< the same as data, one per note
  /// Label value in the source's images -> class id (0 = unlabelled). Empty: values are ids.
  std::map<int, std::uint16_t> labelClass;
  /// Colour is stored in another camera's frame (NYU raw): not on the depth grid.
  bool colourRegisteredToDepth = true;
  bool radialDistance = false;  ///< see ImportOptions

  /// Adds a note, as text and as data.
  void note(Text t) {
    notes.push_back(t.str());
    noteTexts.push_back(std::move(t));
  }
  /// Says where the intrinsics came from, as text and as data.
  void setIntrinsicsSource(Text t) {
    intrinsicsSource = t.str();
    intrinsicsFrom = std::move(t);
  }
};

/// Looks at `source` and builds the plan. Reads file lists, text indices, calibration files
/// and the first frame's images (to learn sizes); validates that every frame's files exist.
/// Throws FileNotFoundError / BadInputError / UnsupportedFormatError naming the file.
ImportPlan planImport(const std::string& source, const ImportOptions& options = {});

/// Reads and converts frame i of a plan (depth in metres, colour BGR, labels as class ids).
/// Throws BadInputError naming the file for a corrupt or wrongly sized image.
io::Frame loadImportedFrame(const ImportPlan& plan, int i);

/// Converts every frame into recording format v1 at `folder` (atomically: see the file
/// comment). Progress per frame; CancelledError leaves nothing behind.
void importRecording(const ImportPlan& plan, const std::string& folder, bool overwrite = false,
                     const JobControl& job = {});

/// A few lines for people: format, frames, sizes, intrinsics and their source, notes.
std::string describePlan(const ImportPlan& plan);

}  // namespace tof::importers
