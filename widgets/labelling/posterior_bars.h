#pragma once
// The hover inspector's bar chart: the forest's full posterior at the pixel under the cursor,
// one bar per class in the class's colour.
#include <QWidget>
#include <vector>

#include "core/labels/class_table.h"

namespace tof::widgets {

class PosteriorBars : public QWidget {
  Q_OBJECT

 public:
  explicit PosteriorBars(QWidget* parent = nullptr);
  /// One probability per class, in `classes`' order; empty clears the chart.
  void setPosterior(const std::vector<float>& probabilities, const std::vector<labels::ClassInfo>& classes);
  const std::vector<float>& probabilities() const { return p_; }
  QSize sizeHint() const override;

 protected:
  void paintEvent(QPaintEvent* e) override;

 private:
  std::vector<float> p_;
  std::vector<labels::ClassInfo> classes_;
};

}  // namespace tof::widgets
