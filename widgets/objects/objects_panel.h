#pragma once
// The Objects workspace's panel: how the shown frame is segmented into whole objects (seeds 001
// and 002: the table plane's method, the height band above it, the tray distance, the cluster
// tolerance), the object model that names them, and what was found: one row per object with
// its class, confidence and size; and tracking them over the whole recording (seed 002's
// CamShift with re-detection), shown per frame and exported. Changing a setting asks for the
// frame again (settingsChanged).
#include <QColor>
#include <QImage>
#include <QStringList>
#include <QVector>
#include <QString>
#include <cstdint>
#include <functional>
#include <QWidget>
#include <vector>

#include "core/objects/segmentation.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace tof::widgets {

/// The colour an object is outlined in: its class's (a fixed qualitative palette, so a class keeps
/// its colour from frame to frame), or its number's while it has no class.
QColor objectColour(std::uint16_t classId, int objectId);
/// "cup 87 %", or "object 3" without a class.
QString objectCaption(int objectId, const QString& className, double confidence);

class ObjectsPanel : public QWidget {
  Q_OBJECT

 public:
  explicit ObjectsPanel(QWidget* parent = nullptr);

  objects::SegmentationSettings settings() const;
  /// Shows `s` (without emitting settingsChanged).
  void setSettings(const objects::SegmentationSettings& s);

  /// The model that classifies the objects: its file name and what it knows; an empty name: none.
  void setModel(const QString& name, const QString& description);

  /// One object of the shown frame, as the table lists it.
  struct Row {
    int id = 0;
    QString className;        ///< empty: not classified
    double confidence = 0;    ///< 0..1
    double sizeMetres = 0;    ///< the oriented box's longest side
    int points = 0;
    bool merged = false, touchesBorder = false;
    QColor colour;            ///< as the views outline it
  };
  /// The objects of the frame shown and a line saying how they were found (or why none were).
  void showObjects(const std::vector<Row>& rows, const QString& summary);
  /// A message instead of results (no recording, a failure); the table empties.
  void showMessage(const QString& text);
  /// The frame is being recognised (the summary says so; the rows stay until the result).
  void setBusy(bool busy);
  int rowCount() const;
  QString summary() const;

  /// Tracking the recording: what the last run found (or why there is none); `haveTracks`
  /// enables showing and exporting them.
  void setTracking(const QString& text, bool haveTracks);
  /// Tracking is running (the button stops it).
  void setTrackingBusy(bool busy);
  bool showTracks() const;
  QString trackingText() const;

  /// Learning: the class the next marked object is learnt as (typed, or one of `known`).
  QString learnClass() const;
  void setKnownClasses(const QStringList& known);
  bool isLearning() const;
  /// Switches the Learn button (without emitting learnToggled).
  void setLearning(bool on);
  void setLearningText(const QString& text);
  QString learningText() const;
  /// The views collected so far, newest last: a thumbnail and a tooltip each.
  void setViews(const QVector<QImage>& thumbnails, const QStringList& tips);
  int viewCount() const;

 Q_SIGNALS:
  void settingsChanged();
  void loadModelRequested();
  void clearModelRequested();
  void trackRequested();
  void cancelTrackingRequested();
  void exportTracksRequested();
  void showTracksChanged();
  void learnToggled(bool on);
  void rejectViewRequested(int index);
  void saveModelRequested();

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void updateEnabled();
  std::function<void()> rejectOnDelete_;

  QComboBox* components_ = nullptr;
  QComboBox* plane_ = nullptr;
  QDoubleSpinBox* bandMin_ = nullptr;
  QDoubleSpinBox* bandMax_ = nullptr;
  QDoubleSpinBox* tray_ = nullptr;
  QDoubleSpinBox* tolerance_ = nullptr;  // plane-grid: the cell; organized: the neighbour distance
  QLabel* toleranceLabel_ = nullptr;
  QDoubleSpinBox* maxSize_ = nullptr;
  QSpinBox* minPoints_ = nullptr;
  QLabel* model_ = nullptr;
  QPushButton* loadModel_ = nullptr;
  QPushButton* clearModel_ = nullptr;
  QTableWidget* table_ = nullptr;
  QLabel* summary_ = nullptr;
  QPushButton* track_ = nullptr;
  QPushButton* exportTracks_ = nullptr;
  QCheckBox* showTracks_ = nullptr;
  QLabel* tracking_ = nullptr;
  bool trackingBusy_ = false;
  QComboBox* learnClass_ = nullptr;
  QPushButton* learn_ = nullptr;
  QLabel* learning_ = nullptr;
  QListWidget* views_ = nullptr;
  QPushButton* reject_ = nullptr;
  QPushButton* saveModel_ = nullptr;
  QString lastSummary_;
  objects::SegmentationSettings base_;  // the settings the panel does not show, kept as set
};

}  // namespace tof::widgets
