#pragma once
// The frame on screen, drawn: the 2D view (any stream, with the painted labels and the forest's
// prediction over it), the 3D view (the cloud coloured by colour, depth, labels or the forest),
// their tool bars, the hover readout, and the shown frame's colour registered onto its ToF grid
// (in the background for big frames). It reads the workbench's state and never changes it.
#include <QImage>
#include <QObject>
#include <QPoint>
#include <functional>
#include <string>
#include <vector>
#include <opencv2/core/mat.hpp>

#include "app/workbench/streams.h"
#include "widgets/common/latest_job.h"

class QAction;
class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QMenu;
class QSlider;
class QWidget;

namespace tof::io {
struct Frame;
}

namespace tof::widgets {
class FrameImageView;
class PointCloudView;
class LabelPanel;
class PreprocessPanel;
class TaskScheduler;
}  // namespace tof::widgets

namespace tof::workbench {

struct WorkbenchState;

class FrameDisplay : public QObject {
  Q_OBJECT

 public:
  /// What the display asks of the painting side (which sits above it).
  struct Hooks {
    std::function<bool()> labellingOpen;      ///< the Labels panel is open: the overlay is drawn
    std::function<bool()> strokeInProgress;   ///< a stroke is being painted: the 3D marker waits
    std::function<bool()> polygonInProgress;  ///< a polygon is being drawn: its message stays
    std::function<bool()> objectsOpen;        ///< the Objects panel is open: the objects found are drawn
  };
  FrameDisplay(WorkbenchState& state, widgets::TaskScheduler* tasks, widgets::LabelPanel* labelPanel,
               widgets::PreprocessPanel* preprocess, Hooks hooks, QWidget* parent);

  /// The 2D view with its tool bar, and the 3D view with its own, for the window's layout.
  QWidget* imagePane() const { return imagePane_; }
  QWidget* cloudPane() const { return cloudPane_; }
  widgets::FrameImageView* imageView() const { return imageView_; }
  widgets::PointCloudView* cloudView() const { return cloudView_; }
  QLabel* hoverLabel() const { return hoverLabel_; }
  /// The 3D view's paint toggle (enabled by the labelling side).
  QAction* paint3D() const { return paint3D_; }
  /// View menu entries for the first nine streams (Alt+1..9), greyed out with the stream list.
  void addStreamActions(QMenu* view);

  /// The kind of stream shown, and with its camera.
  Stream stream() const;
  StreamChoice streamChoice() const;
  /// Shows stream `kind` (of colour camera `camera` for Stream::Colour) if the list has it.
  void setStream(Stream kind, int camera = 0);
  CloudColouring colouring() const;
  void setCloudColouring(CloudColouring c);
  bool autoWindow() const;

  /// A recording is shown: the streams it lacks are greyed out (with the reason as tooltip).
  void recordingShown();
  /// The state's frame and points are new: per-frame caches go, its colour is registered,
  /// the preprocessing runs. The views are drawn by refresh2D / refresh3D.
  void frameShown();
  /// The preprocessing panel's settings changed: its result again.
  void recomputePreprocessing();

  void refresh2D(bool recomputeWindow);
  /// After the labels or the prediction changed (not the stream's picture): the overlay again,
  /// over the picture refresh2D kept, only inside `changed` (2D view pixels; empty: all of it).
  /// `forestChanged`: a new prediction, which also changes the forest's own maps.
  void refreshOverlay(const cv::Rect& changed = {}, bool forestChanged = false);
  void refresh3D();
  /// The objects found in the frame shown (the state's), outlined with their class on the 2D
  /// view, whatever stream it shows, and boxed in the 3D view; nothing while the Objects panel
  /// is closed.
  void refreshObjects();
  /// The hover readout for 2D view pixel `pixel`; (-1, -1): none.
  void onHover(QPoint pixel);

  /// Colour on the ToF grid of the frame shown (left camera, occlusions filled from the right);
  /// empty while it is being registered or when the recording has no colour.
  const cv::Mat& registeredColour() const { return registeredColour_; }
  bool registrationPending() const { return registrationPending_; }
  /// The shown frame's registered colour now, computed here if it is still on its way.
  const cv::Mat& registeredColourNow();

  /// The colour camera whose image the 2D view shows and can be painted on, -1 on the ToF grid
  /// (or a colour image without its camera).
  int paintedColourCamera() const;
  /// Image pixels of the 2D view per ToF pixel (1 on the ToF grid).
  double viewPixelsPerToFPixel() const;
  /// Which ToF pixel each pixel of colour camera `camera` shows, for the shown frame (cached).
  const cv::Mat& colourOwners(int camera);
  /// The ToF pixel under a pixel of the 2D view, (-1, -1) where none.
  cv::Point tofPixelUnder(QPoint viewPixel);
  /// Whether the 3D view's colours follow the forest (prediction, uncertainty) or the painted
  /// labels (its Paint toggle on): only then do those changes re-render it.
  bool cloudShowsForest() const;
  bool cloudShowsLabels() const;

 Q_SIGNALS:
  /// The user chose another stream in the list or the View menu.
  void streamChanged();
  /// The 3D view's Paint toggle changed.
  void paint3DToggled();
  /// The shown frame's colour has been registered onto its ToF grid.
  void colourRegistered(int index);
  /// For the status bar.
  void message(const QString& text, int timeoutMs);
  void clearMessage();
  /// The cursor is over ToF pixel `tofPixel` of the frame shown ((-1, -1): over none).
  void hoveredToFPixel(QPoint tofPixel);

 private:
  void buildImagePane(QWidget* parent);
  /// The stream list (and the View menu's entries) for a rig with `colourCameras` colour cameras.
  void fillStreamList(int colourCameras);
  int indexOf(const StreamChoice& c) const;
  void buildCloudPane(QWidget* parent);
  void registerShownColour();
  void startColourRegistration();  // the background job for the shown frame, once no other runs
  void colourArrived(const cv::Mat& colour, int index);  // keeps it, redraws what shows it, says so
  /// The rig's frames are registered in seconds rather than tens of milliseconds (1280x720 depth,
  /// colour over 1280x960): the 3D view does not wait for their colour.
  bool slowRegistration() const;
  /// Draws the kept picture with the overlay; inside `changed` only, if not empty.
  void showOverlaid(const cv::Rect& changed);
  bool overlayShown();  // not const: a colour camera's owners are made on first use
  /// Colour camera `camera`'s map to the ToF pixels is not made yet and comes with the shown
  /// frame's registration, in the background (big frames): it is not made on the GUI thread.
  bool colourOwnersDeferred(int camera) const;
  void drawObjects2D();
  void drawObjects3D();

  WorkbenchState& s_;
  widgets::TaskScheduler* tasks_;  // registers big frames' colour in its registration lane
  widgets::LabelPanel* labelPanel_;
  widgets::PreprocessPanel* preprocess_;
  Hooks hooks_;

  QWidget* imagePane_ = nullptr;
  QWidget* cloudPane_ = nullptr;
  widgets::FrameImageView* imageView_ = nullptr;
  widgets::PointCloudView* cloudView_ = nullptr;
  QLabel* hoverLabel_ = nullptr;
  QComboBox* streamBox_ = nullptr;
  std::vector<QAction*> streamActions_;  ///< View menu, Alt+1..9, in the stream list's order
  QMenu* streamMenu_ = nullptr;          ///< the View menu; its stream entries stand before streamMenuEnd_
  QAction* streamMenuEnd_ = nullptr;
  int colourCameras_ = 2;                ///< the stream list is the registry's for this many colour cameras
  static constexpr int kCameraRole = Qt::UserRole + 1;  ///< the stream list's item data: the camera
  QComboBox* colouringBox_ = nullptr;
  QDoubleSpinBox* lowBox_ = nullptr;
  QDoubleSpinBox* highBox_ = nullptr;
  QCheckBox* autoWindow_ = nullptr;
  QWidget* windowGroup_ = nullptr;  // auto window, low, high: for depth, amplitude, confidence
  QCheckBox* edgesBox_ = nullptr;   // registration check: depth edges over colour
  QSlider* blendSlider_ = nullptr;  // registration check: colour over depth
  QAction* paint3D_ = nullptr;

  // The 2D view's picture before the overlay, for which stream and frame; that picture with the
  // overlay (B, G, R), and as shown.
  cv::Mat basePicture_, composed_;
  int baseStream_ = -1;
  const io::Frame* baseFrame_ = nullptr;
  QImage shownImage_;
  widgets::LatestJob overlayJob_;  // a big picture's overlay, composed off the GUI thread
  int pictureSerial_ = 0;          // counts the pictures refresh2D made
  int shownOf_ = -1;               // the picture (serial) shownImage_ shows, as it is or with its overlay

  std::string cloudOf_;  // the recording (folder) whose frame the 3D view draws now
  cv::Mat registeredColour_;  // colour on the ToF grid, occlusions filled from the other camera
  bool registrationPending_ = false;  // the frame shown waits for its registered colour
  int registrationGeneration_ = 0;    // counts frames shown: a result for an older one is dropped
  cv::Mat preprocessedDepth_, removed_, preprocessedPoints_;  // after the preprocessing panel's steps
  std::vector<cv::Mat> colourOwners_;  // per colour camera: the ToF pixel each colour pixel shows (lazily)
  std::vector<cv::Mat> depthEdges_;    // per colour camera: the registration check's depth edges (lazily)
};

}  // namespace tof::workbench
