#pragma once
// What the workbench's views can show: the 2D view's streams and the 3D view's colourings.

namespace tof::workbench {

/// What the 2D view shows.
enum class Stream {
  Depth, Amplitude, Confidence, ColourLeft, ColourRight, RegisteredColour, GroundTruth, PreprocessedDepth,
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

/// The stream shows a picture on the ToF grid (not a colour camera's image).
inline bool onToFGrid(Stream s) { return s != Stream::ColourLeft && s != Stream::ColourRight; }
/// The forest's own maps: they change with every new prediction, and no prediction is drawn over them.
inline bool isForestMap(Stream s) { return s == Stream::Uncertainty || s == Stream::ClassProbability || s == Stream::Margin; }

}  // namespace tof::workbench
