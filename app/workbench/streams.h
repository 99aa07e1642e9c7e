#pragma once
// What the workbench's views can show: the 2D view's streams and the 3D view's colourings, and
// the registry that lists a rig's streams (one colour stream per colour camera) for the stream
// list, the View menu's Alt+number keys and tofworkbench --stream.
#include <QCoreApplication>
#include <QString>
#include <QStringList>
#include <optional>
#include <vector>

namespace tof::io {
struct RecordingInfo;
}

namespace tof::workbench {

/// What kind of picture the 2D view shows.
enum class Stream {
  Depth, Amplitude, Confidence,
  Colour,            ///< a colour camera's own image (StreamChoice::camera says which)
  RegisteredColour, GroundTruth, PreprocessedDepth,
  Uncertainty,       ///< entropy of the forest's posterior (bits)
  ClassProbability,  ///< the forest's probability of the class chosen in the Labels panel
  Margin             ///< the two most likely classes' probabilities apart (small: unsure)
};
/// How the 3D view colours its points.
enum class CloudColouring {
  RegisteredColour, Depth, Amplitude, GroundTruth,
  Prediction,   ///< the forest's most likely class (grey where there is no prediction)
  Uncertainty   ///< the forest's posterior entropy
};

/// One stream of the list: its kind and, for Colour, the camera (0-based; -1 otherwise).
struct StreamChoice {
  Stream kind = Stream::Depth;
  int camera = -1;
  bool operator==(const StreamChoice& o) const { return kind == o.kind && camera == o.camera; }
};

/// The stream shows a picture on the ToF grid (not a colour camera's image).
inline bool onToFGrid(Stream s) { return s != Stream::Colour; }
/// The forest's own maps: they change with every new prediction, and no prediction is drawn over them.
inline bool isForestMap(Stream s) { return s == Stream::Uncertainty || s == Stream::ClassProbability || s == Stream::Margin; }

struct StreamEntry {
  StreamChoice choice;
  QString cliName;  ///< tofworkbench --stream NAME: depth, colour0, colour1, ...
  QString label;    ///< in the stream list and the View menu (translated)
};

class StreamRegistry {
  Q_DECLARE_TR_FUNCTIONS(tof::workbench::StreamRegistry)

 public:
  /// The streams of a rig with `colourCameras` colour cameras, in the list's order: depth,
  /// amplitude, confidence, each camera's colour, the colour on the depth grid, ground truth,
  /// preprocessed depth, the forest's maps.
  static std::vector<StreamEntry> forRig(int colourCameras);
  /// The stream a --stream name asks for (colourN for any N); nothing for an unknown name.
  static std::optional<StreamChoice> parse(const QString& name);
  /// The names --stream takes, for its help.
  static QString cliNames();
  /// Why a recording cannot show `choice` (it has no amplitude images, ...); empty if it can.
  static QString whyMissing(const StreamChoice& choice, const io::RecordingInfo& info, int colourCameras);
};

}  // namespace tof::workbench
