#pragma once
// The calibration workspace: find the board in a checkerboard recording, calibrate the rig,
// and judge the result the way OpenCV's and ROS's tools let one: per-view errors (click a bar
// to reject or restore that view and recalibrate), coverage bars, parameters with their
// uncertainties, and each view with its detected corners.
#include <QWidget>
#include <memory>
#include <string>
#include <vector>

class QComboBox;
class QSpinBox;
class QDoubleSpinBox;
class QCheckBox;
class QPushButton;
class QLabel;
class QTableWidget;
class QProgressBar;

class QChartView;
class QStackedBarSeries;

namespace tof::io {
class RecordingReader;
}
namespace tof {
struct Rig;
}

namespace tof::calib {
struct RigDetections;
struct RigCalibration;
struct DepthCheckResult;
}  // namespace tof::calib

namespace tof::widgets {

class FrameImageView;
class PointCloudView;
class TaskRunner;

class CalibrationPanel : public QWidget {
  Q_OBJECT

 public:
  explicit CalibrationPanel(QWidget* parent = nullptr);
  ~CalibrationPanel() override;

  /// The checkerboard recording to calibrate from.
  void setRecording(const QString& folder);
  /// Or image files: one list per camera (the first is the reference camera; a second list
  /// makes a stereo pair whose pose is calibrated too), views paired by position.
  void setImages(const QStringList& camera1, const QStringList& camera2 = {});
  /// Splits a selection of files into cameras by name ("left01.jpg ... right01.jpg" -> two
  /// lists of equal length), else one list; each sorted naturally.
  static std::vector<QStringList> splitByCamera(const QStringList& files);
  /// Finds the boards (in the background) and calibrates.
  void run();
  /// Rejects (or restores) a view of a camera and calibrates again.
  void toggleView(int camera, int view);
  /// Compares ToF depth with the boards' planes under the calibrated rig (in the background),
  /// shows the per-pixel residual and the offset per distance, and keeps the fitted correction
  /// for Save Rig.
  void checkDepth();
  const calib::DepthCheckResult* depthCheck() const { return depthCheck_.get(); }
  /// Writes the calibrated rig (versioned JSON, atomic). False with a message on failure.
  bool saveRig(const QString& file);
  /// Writes OpenCV FileStorage and ROS camera_info YAML of every camera into a folder.
  bool exportYaml(const QString& folder);
  /// The calibrated rig as Save Rig writes it (the depth correction included), for applying.
  bool calibratedRig(tof::Rig& out) const;

  const calib::RigCalibration* result() const { return result_.get(); }
  int shownCamera() const;
  void showCamera(int camera);
  QChartView* errorChart() const { return chart_; }
  /// Where (in errorChart()'s viewport) the bar of a view is.
  QPoint barPosition(int view) const;
  QTableWidget* parameterTable() const { return table_; }
  FrameImageView* viewImage() const { return image_; }
  PointCloudView* rigView() const { return rig3d_; }

 Q_SIGNALS:
  /// A calibration finished (or failed: then `ok` is false and `message` says why).
  void calibrated(bool ok, const QString& message);
  /// The user asked to use the calibrated rig (with the depth correction, if checked) for the
  /// recordings of the open project.
  void applyRigRequested(const tof::Rig& rig);

 private:
  void calibrate();
  void refresh();
  void showView(int view);
  void drawRig();
  QString summary() const;

  QString recording_;
  std::vector<std::vector<std::string>> images_;  ///< image mode: files per camera
  std::unique_ptr<io::RecordingReader> reader_;  ///< for showing views; opened on first use
  QSpinBox* cols_;
  QSpinBox* rows_;
  QDoubleSpinBox* square_;
  QComboBox* model_;
  QCheckBox* fixPrincipal_;
  QCheckBox* fixAspect_;
  QPushButton* runButton_;
  QPushButton* imagesButton_;
  QPushButton* saveButton_;
  QPushButton* applyButton_;
  QPushButton* cancelButton_;
  QPushButton* depthButton_;
  QPushButton* exportButton_;
  QLabel* status_;
  QComboBox* camera_;
  QTableWidget* table_;
  QProgressBar* coverage_[4];
  QChartView* chart_;
  QStackedBarSeries* series_ = nullptr;
  FrameImageView* image_;
  PointCloudView* rig3d_;
  TaskRunner* tasks_;
  std::shared_ptr<calib::RigDetections> detections_;
  std::unique_ptr<calib::RigCalibration> result_;
  std::unique_ptr<calib::DepthCheckResult> depthCheck_;
  std::vector<std::vector<bool>> rejected_;  ///< the user's rejections [camera][view]
  int view_ = -1;
  bool rigShown_ = false;
};

}  // namespace tof::widgets
