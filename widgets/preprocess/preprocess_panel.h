#pragma once
// The ToF preprocessing steps of the per-pixel forest (amplitude threshold, median filter,
// jump-edge removal), each switched on or off with its parameter, and what they removed.
#include <QWidget>

#include "core/preprocess/preprocess.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;

namespace tof::widgets {

class PreprocessPanel : public QWidget {
  Q_OBJECT

 public:
  explicit PreprocessPanel(QWidget* parent = nullptr);

  preprocess::PreprocessSettings settings() const;
  void setSettings(const preprocess::PreprocessSettings& s);
  /// Whether the 3D view should show the preprocessed cloud.
  bool showIn3D() const;
  /// Shows what the last run removed.
  void setResult(const preprocess::PreprocessResult& r, int validBefore);

 Q_SIGNALS:
  void settingsChanged();

 private:
  QCheckBox* amplitude_ = nullptr;
  QDoubleSpinBox* minAmplitude_ = nullptr;
  QCheckBox* median_ = nullptr;
  QComboBox* medianSize_ = nullptr;
  QCheckBox* jumpEdges_ = nullptr;
  QDoubleSpinBox* jumpAngle_ = nullptr;
  QCheckBox* show3D_ = nullptr;
  QLabel* summary_ = nullptr;
};

}  // namespace tof::widgets
