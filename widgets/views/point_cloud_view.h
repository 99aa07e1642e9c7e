#pragma once
// The 3D view: a QOpenGLWidget driving a VTK render window (VTK 9.1 has no Qt6 widget; see
// ../shared/docs/platform.md). Shows an organized point cloud with per-point colours and a
// marker for the linked cursor. VTK types stay inside the .cpp.
#include <QOpenGLWidget>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <vector>

namespace tof::widgets {

class PointCloudView : public QOpenGLWidget {
  Q_OBJECT

 public:
  explicit PointCloudView(QWidget* parent = nullptr);
  ~PointCloudView() override;

  /// points: CV_32FC3 in the ToF frame (NaN: no point); colours: CV_8UC3 BGR of the same size.
  void setCloud(const cv::Mat& points, const cv::Mat& colours);
  /// Line segments drawn with the cloud (camera frusta, board outlines ...), in the same frame;
  /// `colours` BGR, one per segment. Replaces earlier lines.
  void setLines(const std::vector<cv::Vec3f>& from, const std::vector<cv::Vec3f>& to, const std::vector<cv::Vec3b>& colours);
  /// Marks a 3D point (the linked cursor); a NaN point hides the marker.
  void setMarker(const cv::Vec3f& point);
  /// Looks from the ToF camera's own viewpoint, the cloud in full view.
  void resetCamera();
  /// Turns the camera about the focal point (degrees): to see a rig or a cloud from the side.
  void orbit(double azimuthDeg, double elevationDeg);
  /// Moves the camera back along its view direction until everything drawn is in view.
  void fitAll();

  int pointCount() const;

 protected:
  void initializeGL() override;
  void paintGL() override;
  void resizeGL(int w, int h) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> d_;
};

/// Must run before the QApplication exists: an OpenGL 3.2 core profile with depth buffer,
/// which VTK's OpenGL2 backend needs.
void setDefaultSurfaceFormatForVtk();

}  // namespace tof::widgets
