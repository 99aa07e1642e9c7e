#pragma once
// Object tracking after recognition (seed 002, section 3; issue 23 item 3). Each recognised object
// gets a track: CamShift (camshift.h, OpenCV's algorithm) on a back-projection of the object's
// colour histogram (hue, plus dark / grey / bright bins for colourless pixels) registered onto the
// depth grid through the rig, multiplied by a depth band around the object's predicted depth and
// by the table's height band. Each frame gives each track its window, its 3D pose (centroid and
// principal axes of the window's points in the bands, within the object's radius of where it was)
// and its state. A track is lost when its window collapses, its back-projection mass or its points
// fall below a share of their reference, or its centroid jumps; lost tracks are looked for again
// by segmentation + recognition (segmentObjects, ObjectClassifier::classify) and re-associated by
// class and 3D distance. Objects the re-detection finds that no track holds start new tracks.
//
// ObjectTracker is a plain value: copy it, call start() on a frame, then update() on each next
// frame (from one thread at a time). trackRecording runs it over a whole recording.
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include "core/camera/rig.h"
#include "core/io/frame.h"
#include "core/objects/object.h"
#include "core/objects/segmentation.h"
#include "core/task/progress.h"

namespace tof::objects {

class ObjectClassifier;

enum class TrackState {
  Tracked,     ///< followed by CamShift this frame
  Redetected,  ///< (re)started from segmentation this frame (the first frame of every track too)
  Lost,        ///< not found this frame: no measurement (box and pose are the last known ones)
};
std::string trackStateName(TrackState s);  ///< "tracked", "redetected", "lost"

struct TrackerSettings {
  int hueBins = 30;               ///< hue histogram bins, plus three for colourless pixels (dark, grey, bright)
  double minSaturation = 0.25;    ///< HSV saturation (0..1) below which a pixel counts as colourless
  double darkValue = 0.2;         ///< colourless and darker than this (HSV value 0..1): the dark bin
  double brightValue = 0.7;       ///< colourless and brighter than this: the bright bin, else grey
  /// Depth band: the object's own depth extent at detection plus this margin either side (metres),
  /// around its predicted depth; the weight falls linearly to 0 over another margin.
  double depthMargin = 0.04;
  int searchMargin = 12;          ///< pixels around the predicted window where the back-projection is made (plus half its size)
  int camShiftIterations = 10;
  /// Pose: the window's points in the bands whose back-projection is at least this (0..1)...
  double poseMinProbability = 0.05;
  /// ... and that lie within this factor of the object's radius (at detection) of the predicted centroid.
  double poseGate = 1.3;
  /// Lost when the back-projection mass in the window falls below this share of its reference...
  double lostMass = 0.25;
  /// ... or the pose has fewer points than this share of the reference (and than minPoints)...
  double lostPoints = 0.25;
  int minPoints = 12;
  int minWindow = 3;              ///< ... or the window is narrower than this (pixels)...
  double maxStep = 0.10;          ///< ... or the centroid is farther than this from its prediction (metres).
  /// Two measured tracks whose centroids come closer than this (metres) hold one object: the weaker is lost.
  double duplicateDistance = 0.025;
  /// Two measured tracks are "merged" (objects touching or one before the other) while their
  /// windows overlap this much (IoU), or their windows meet and their points come closer than
  /// touchDistance (metres) in 3D; "parted" when neither holds any more.
  double mergeOverlap = 0.3;
  double touchDistance = 0.02;
  /// Re-detection when a track is lost: at once and then every `redetectEvery` frames while any
  /// is; with no track at all, every `idleRedetectEvery` frames. A detection joins a lost track
  /// of the same class (when classified) within redetectRadius + redetectGrowth x frames lost of
  /// its last centroid (capped at 0.5 m).
  int redetectEvery = 5;
  int idleRedetectEvery = 10;
  double redetectRadius = 0.12;
  double redetectGrowth = 0.02;
  int maxLostFrames = 15;         ///< a track lost this long ends (its last row is lost)
  bool startNewTracks = true;     ///< detections no track takes start tracks of their own
  /// The table plane is checked every frame on a sparse sample; when fewer than this share of
  /// its inliers at detection remain (the camera moved), it is fitted again.
  double planeRefit = 0.6;
  int colourCamera = 0;           ///< the rig's colour camera the histograms come from

  void validate() const;  ///< InvalidArgumentError naming the setting and its range
};

/// One track in one frame.
struct TrackedObject {
  int id = 0;                 ///< 1-based, unique within a tracker's life
  std::string className;      ///< empty without a classifier
  int classIndex = -1;        ///< into the classifier's classes, -1 without one
  float confidence = 0;       ///< the class posterior at the last (re)detection
  TrackState state = TrackState::Tracked;
  bool measured = false;      ///< box and pose measured this frame (not for Lost)
  cv::Rect box;               ///< the CamShift window on the depth grid (pixels)
  cv::RotatedRect ellipse;    ///< CamShift's rotated rectangle
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();  ///< metres, depth camera frame
  Eigen::Matrix3f axes = Eigen::Matrix3f::Identity();  ///< columns: principal axes, largest variance first, signs kept from frame to frame
  int points = 0;             ///< points the pose was computed from
  float quality = 0;          ///< back-projection mass / its reference
  bool merged = false;        ///< its window overlaps another track's (objects touching)
  bool touchesBorder = false; ///< the window reaches the image border
  int redetections = 0;       ///< times this track was found again after being lost
  int framesLost = 0;         ///< consecutive frames lost (0 when measured)
};

/// One frame's tracks.
struct FrameTracks {
  int frame = 0;
  double timeS = 0;                      ///< the frame's ToF timestamp (seconds)
  std::vector<TrackedObject> tracks;     ///< the live tracks (lost ones included until they end)
  std::vector<std::string> events;       ///< what happened: lost, found again, ended, merged, parted, nothing on the table
  bool segmented = false;                ///< segmentation + recognition ran on this frame
  double trackMs = 0, detectMs = 0;      ///< wall time of the CamShift part and of segmentation + recognition
};

struct TrackSummary {
  int frames = 0, tracks = 0;            ///< frames seen, tracks started
  int lost = 0, redetections = 0;        ///< times a track was lost / found again
  int detections = 0;                    ///< frames segmented
  int ended = 0;                         ///< tracks that ended lost
  double trackMs = 0, detectMs = 0;      ///< total wall times
};

class ObjectTracker {
 public:
  /// `classifier` may be null (tracks without classes). Settings are validated here.
  ObjectTracker(TrackerSettings settings, SegmentationSettings segmentation,
                std::shared_ptr<const ObjectClassifier> classifier = nullptr);

  /// Segments and classifies `frame` and starts a track on every object (tracks already there end).
  FrameTracks start(const io::Frame& frame, const Rig& rig, const JobControl& job = {});
  /// Starts from objects already segmented and classified in `frame` (the workbench's recognition;
  /// classIndex from classId - 1 when classId > 0).
  FrameTracks start(const io::Frame& frame, const Rig& rig, const FrameObjects& recognised);
  /// Follows the tracks into the next frame (start() first when never started).
  FrameTracks update(const io::Frame& frame, const Rig& rig, const JobControl& job = {});

  bool started() const { return started_; }
  int frameIndex() const { return frame_; }  ///< frames seen so far - 1
  const TrackSummary& summary() const { return summary_; }
  const TrackerSettings& settings() const { return settings_; }

  /// A track's state between frames (its appearance model and motion), for the tracker itself.
  struct Track {
    TrackedObject last;               ///< what the last frame reported
    std::vector<float> histogram;     ///< colour codes (hueBins + 3), peak 1; empty: no colour
    Eigen::Vector3f velocity = Eigen::Vector3f::Zero();  ///< centroid's motion a frame (metres)
    Eigen::Vector2f pixelVelocity = Eigen::Vector2f::Zero();
    float radius = 0.05f;             ///< the object's radius at detection (metres)
    float depthHalf = 0.05f;          ///< half its depth extent at detection (metres)
    double referenceMass = 0;         ///< back-projection mass in the window when tracking went well
    double referencePoints = 0;
    Eigen::Vector3f lostAt = Eigen::Vector3f::Zero();  ///< the centroid when it was lost
    std::vector<Eigen::Vector3f> sample;  ///< up to 256 of the last pose's points (for touching)
  };

 private:
  FrameTracks begin(const io::Frame& frame, const Rig& rig, const FrameObjects& objects, double detectMs);
  void redetect(const io::Frame& frame, const Rig& rig, const cv::Mat& points, FrameTracks& out, const JobControl& job);
  void follow(Track& track, const cv::Mat& points, const cv::Mat& colour, cv::Mat& codes, const Rig& rig, FrameTracks& out);
  Track newTrack(const SegmentedObject& object, const cv::Mat& points, const cv::Mat& colour, const Rig& rig);
  void checkPlane(const cv::Mat& points, FrameTracks& out);
  void checkPairs(FrameTracks& out);
  FrameTracks report(const io::Frame& frame, FrameTracks out) const;

  TrackerSettings settings_;
  SegmentationSettings segmentation_;
  std::shared_ptr<const ObjectClassifier> classifier_;
  std::vector<Track> tracks_;  // the live ones
  Plane plane_;
  double planeFraction_ = 0;
  bool started_ = false;
  int frame_ = -1, nextId_ = 1, lastDetection_ = -1;
  TrackSummary summary_;
  std::vector<std::pair<int, int>> mergedPairs_;
};

/// A whole recording: frames 0..count-1 from `frameAt` (RecordingReader::readFrame, an import
/// plan's loadImportedFrame), started on frame 0. Progress per frame; cancellation throws.
struct TrackingRun {
  std::vector<FrameTracks> frames;
  TrackSummary summary;
  std::string note;  ///< "no object on the table in any frame" and the like, else ""
};
TrackingRun trackRecording(const std::function<io::Frame(int)>& frameAt, int count, const Rig& rig,
                           std::shared_ptr<const ObjectClassifier> classifier, const SegmentationSettings& segmentation,
                           const TrackerSettings& settings, const JobControl& job = {});

/// The tracks as CSV (frame,time,id,class,confidence,box_x,box_y,box_w,box_h,centroid_x,centroid_y,
/// centroid_z,axis0_x..axis2_z,state,points,quality; box and pose empty on lost rows) and as JSON
/// (tofworkbench.object-tracks, version 1: the summary, per frame its tracks and events).
std::string tracksToCsv(const TrackingRun& run);
std::string tracksToJson(const TrackingRun& run);

}  // namespace tof::objects
