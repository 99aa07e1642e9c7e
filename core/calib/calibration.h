#pragma once
// Zhang's calibration of each camera of the rig from checkerboard views, and the poses of the
// colour cameras relative to the ToF camera (stereo calibration), with the evidence a user
// needs to trust them: per-view and per-corner errors, parameter uncertainties, outlier views
// and coverage of the image.
#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "core/calib/checkerboard.h"
#include "core/camera/rig.h"
#include "core/task/progress.h"

namespace tof::calib {

enum class DistortionModel {
  FiveCoefficient,  ///< k1 k2 p1 p2 k3
  Rational,         ///< k1 k2 p1 p2 k3 k4 k5 k6
};

struct IntrinsicsOptions {
  DistortionModel model = DistortionModel::FiveCoefficient;
  bool fixPrincipalPoint = false;  ///< keep cx, cy at the image centre
  bool fixAspectRatio = false;     ///< fx = fy
  bool zeroTangential = false;     ///< p1 = p2 = 0
  int minViews = 4;
  /// A view is an outlier when its RMS error exceeds this many times the median view's.
  double outlierFactor = 3.0;
  /// calibrateRig: leave flagged outlier views out and calibrate again (once).
  bool rejectOutliers = true;
  /// calibrateRig: finish with a joint adjustment of all cameras and poses (see rig_adjustment.h).
  bool jointRefinement = true;

};

/// Where the corners of all used views fell, in the way ROS camera_calibration shows it: the
/// spread of the board's x, y, size and skew over the views, each 0..1 (1 = well covered), and
/// the fraction of a 10x10 grid over the image that corners touched.
struct Coverage {
  double x = 0, y = 0, size = 0, skew = 0;
  double gridFraction = 0;
};

struct ViewResult {
  std::string name;
  bool used = false;              ///< board found and not excluded
  double rmsError = 0;            ///< pixels
  std::vector<double> cornerErrors;
  bool outlier = false;
  Eigen::Isometry3d cameraFromBoard = Eigen::Isometry3d::Identity();
};

struct IntrinsicsResult {
  CameraModel camera;
  double rmsError = 0;  ///< over all corners of all used views, pixels
  std::vector<ViewResult> views;
  /// One standard deviation of fx fy cx cy k1 k2 p1 p2 k3 (k4 k5 k6), from OpenCV's estimate.
  std::vector<double> stdDeviations;
  Coverage coverage;
};

/// Calibrates one camera from detections of one board. `excluded` names views to leave out
/// (the user's reject list). Throws CalibrationError with advice when it cannot be done.
IntrinsicsResult calibrateIntrinsics(const std::string& cameraName, const std::vector<BoardDetection>& views,
                                     const std::vector<std::string>& viewNames, const CheckerboardSpec& spec,
                                     const IntrinsicsOptions& options, const std::vector<bool>& excluded = {});

struct StereoResult {
  Eigen::Isometry3d colourFromTof = Eigen::Isometry3d::Identity();
  double rmsError = 0;
  int viewsUsed = 0;
  std::vector<double> viewErrors;
};

/// Pose of camera 2 relative to camera 1 (x2 = T x1) from views where both saw the board, the
/// intrinsics held fixed.
StereoResult calibrateStereo(const std::vector<BoardDetection>& cam1, const std::vector<BoardDetection>& cam2,
                             const CameraModel& model1, const CameraModel& model2, const CheckerboardSpec& spec,
                             const std::vector<bool>& excluded = {});

struct RigCalibration {
  Rig rig;                 ///< the result: joint refinement if enabled, else the pieces below
  double jointRmsError = 0;  ///< of the joint refinement, pixels (0 if not run)
  IntrinsicsResult tof;               ///< each camera calibrated on its own
  std::vector<IntrinsicsResult> colour;
  std::vector<StereoResult> stereo;  ///< one per colour camera, before joint refinement
  std::vector<BoardDetection> tofDetections;
  std::vector<std::vector<BoardDetection>> colourDetections;
  /// Per camera (ToF first) and view: left out, by the user or as a flagged outlier.
  std::vector<std::vector<bool>> excluded;
};

/// The board found (or not) in every view of every camera of a checkerboard recording.
struct RigDetections {
  Rig rig;                                          ///< the recording's own (nominal) rig
  std::vector<std::vector<BoardDetection>> cameras;  ///< [camera][view], ToF first
  std::vector<std::string> viewNames;
};

/// Finds the board in every frame: in the ToF amplitude image and in each colour image.
RigDetections detectBoards(const std::string& recordingFolder, const CheckerboardSpec& spec, const JobControl& job = {});

/// Finds the board in image files, one list per camera, the views paired by position (camera
/// 0 is the reference: its pose is the identity, the others get a pose from it): calibrating
/// cameras from image folders, a stereo pair for instance. Cameras are named by their files'
/// common prefix ("left", "right"). Throws InvalidArgumentError for empty or unequal lists,
/// BadInputError naming the file for an unreadable image or one whose size differs from the
/// camera's first image.
RigDetections detectBoardsInImages(const std::vector<std::vector<std::string>>& imagesPerCamera,
                                   const CheckerboardSpec& spec, const JobControl& job = {});

/// Calibrates from detections, leaving out what `userExcluded[camera][view]` rejects: fast
/// enough to run again each time the user rejects or restores a view.
RigCalibration calibrateFromDetections(const RigDetections& detections, const CheckerboardSpec& spec,
                                       const IntrinsicsOptions& options,
                                       const std::vector<std::vector<bool>>& userExcluded = {}, const JobControl& job = {});

/// The whole rig from a checkerboard recording: the ToF camera from its amplitude images,
/// each colour camera from its images, then each colour camera's pose (detectBoards, then
/// calibrateFromDetections).
RigCalibration calibrateRig(const std::string& recordingFolder, const CheckerboardSpec& spec,
                            const IntrinsicsOptions& options, const JobControl& job = {});

/// OpenCV FileStorage YAML (camera_matrix, distortion_coefficients, image size) of one camera.
void writeOpenCvYaml(const CameraModel& camera, const std::string& path);
/// ROS camera_info YAML of one camera (no rectification: R = identity, P = [K | 0]).
void writeRosCameraInfo(const CameraModel& camera, const std::string& path);
/// Both files for every camera of the rig into `folder` (created if needed) as
/// NAME_opencv.yml and NAME_camera_info.yaml; returns how many cameras were written.
int exportCameraYaml(const Rig& rig, const std::string& folder);

}  // namespace tof::calib
