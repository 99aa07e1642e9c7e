#pragma once
// Synthetic recordings with ground truth: the default data of the workbench and the truth the
// tests measure against. Every frame is a pure function of (settings, frame index).
#include <cstdint>
#include <string>
#include <vector>

#include "core/io/recording.h"
#include "core/synth/objects.h"
#include "core/synth/renderer.h"
#include "core/task/progress.h"

namespace tof::synth {

enum class SceneKind {
  ObjectViews,   ///< one object at the table centre, categories x instances x 45-degree yaw steps
  ObjectMix,     ///< two or three objects at random places and yaws
  Checkerboard,  ///< a calibration board at varied poses in front of the rig
  /// Three objects of the eleven categories (seed 002's count) at random places and yaws, in a
  /// fixed order (tabletopObjectsSlot); per-object instance masks are written with the recording.
  TabletopObjects,
  /// One camera pose for the whole recording and 0..3 objects of the first seed's categories (no
  /// book) sliding and turning smoothly across the table from frame to frame (objectTrackPaths):
  /// the truth of object tracking. Instance masks as tabletop-objects, and instances.json also
  /// holds each object's visible-surface centroid and pose per frame.
  ObjectTrack,
};

/// "object-views", "object-mix", "checkerboard", "tabletop-objects", "object-track"
std::string sceneKindName(SceneKind k);
SceneKind parseSceneKind(const std::string& name);  ///< throws InvalidArgumentError

/// Seed 002's three lighting conditions, for the colour cameras only (the ToF camera's depth,
/// amplitude and confidence do not change): 1 daylight (the rig's usual light), 2 dim evening
/// light (a fifth of it, bluish, from low at the side, noisier), 3 artificial light at night
/// (a warm tungsten lamp from above). InvalidArgumentError for any other level.
Lighting lightingLevel(int level);
/// "1", "2", "3" or "daylight", "dim", "night" -> 1..3; InvalidArgumentError naming the choices.
int parseLightingLevel(const std::string& text);
constexpr int kLightingLevels = 3;

/// tabletop-objects: slot j (object j % kTabletopObjectsPerFrame of frame j / kTabletopObjectsPerFrame)
/// shows category j % 11, instance (j / 11) % 4: a frame's objects are of distinct categories and
/// every 44 slots hold every instance once.
constexpr int kTabletopObjectsPerFrame = 3;
void tabletopObjectsSlot(int slot, Category& category, int& instance);

struct SynthSettings {
  SceneKind kind = SceneKind::ObjectMix;
  int frames = 30;
  std::uint64_t seed = 1;
  double frameIntervalS = 0.1;   ///< ToF frame period
  double cameraDistanceMin = 0.9;  ///< tabletop scenes: the rig's distance to the table centre (m), drawn per frame
  double cameraDistanceMax = 1.3;
  BoardSpec board;               ///< checkerboard scenes
  double boardDistanceMin = 0.7;  ///< checkerboard scenes: the board's distance from the ToF camera (m), drawn per frame
  double boardDistanceMax = 1.3;
  io::DepthEncoding depthEncoding = io::DepthEncoding::Float32Tiff;
  ToFSimulation tof;
  /// The ToF camera's resolution: 176x144 (the SR4000-like camera), 640x480 or 1280x720
  /// (Kinect / Azure Kinect-like depth; synth::tofCameraOfSize).
  int tofWidth = 176;
  int tofHeight = 144;
  /// Lighting level 1..3 (lightingLevel) of every scene kind. The scene's geometry, the ToF
  /// images and every random draw are the same at every level: only the colour images change.
  int lighting = 1;
  /// object-track: how many objects (0..3), whether the last one leaves the camera's view sideways
  /// (it slides past the table's end; gone in the last part of the recording), and whether the
  /// first two slide together until they touch at mid-recording and then apart again.
  int trackObjects = 2;
  bool trackLeaving = false;
  bool trackMerging = false;

  void validate() const;  ///< throws InvalidArgumentError
};

/// object-track: where object k is at frame i. World frame (table top z = 0, metres, radians).
struct TrackPath {
  Category category = Category::Cup;
  int instance = 0;
  Eigen::Vector3d from = Eigen::Vector3d::Zero(), to = Eigen::Vector3d::Zero();
  double yawFrom = 0, yawTo = 0;
  bool linear = false;    ///< constant speed (the leaving object), else eased in and out
  bool bounce = false;    ///< to `to` at mid-recording and back to `from` (the merging pair)
  Eigen::Vector3d positionAt(double t) const;  ///< t = frame / (frames - 1), 0..1
  double yawAt(double t) const;
};
/// The paths of an object-track recording (its settings' trackObjects of them).
std::vector<TrackPath> objectTrackPaths(const SynthSettings& s);

/// The scene of frame `index` (camera pose included).
Scene makeScene(const SynthSettings& s, int index);

/// Checkerboard scenes: the board's pose in the ToF camera frame for frame `index`.
Eigen::Isometry3d tofFromBoard(const SynthSettings& s, int index);

/// Everything a recording of these settings holds besides its frames.
io::RecordingInfo synthRecordingInfo(const SynthSettings& s);

/// Renders frame `index` with the renderer's rig (ground truth included).
io::Frame renderFrame(const Renderer& renderer, const SynthSettings& s, int index);

/// Generates and writes a whole recording (atomically: nothing at `folder` until it is done).
/// tabletop-objects recordings also hold each frame's instance truth (instance_truth.h).
void writeSyntheticRecording(const SynthSettings& s, const std::string& folder, const JobControl& job = {},
                             bool overwrite = false);

}  // namespace tof::synth
