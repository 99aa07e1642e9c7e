#pragma once
// The heat map of a two-parameter sweep: one cell per setting, the first parameter across, the
// second down, coloured by a measure (class-average accuracy unless told) from its lowest value
// in the sweep (dark blue) to its highest (yellow), the value written in the cell. Settings not
// finished yet are grey. A click on a cell emits cellClicked with its setting's spec index.
#include <QStringList>
#include <QWidget>
#include <vector>

namespace tof::widgets {

class SweepHeatMap : public QWidget {
  Q_OBJECT

 public:
  explicit SweepHeatMap(QWidget* parent = nullptr);

  /// The axes: `columns` (first parameter) and `rows` (second), their names for the titles.
  void setAxes(const QString& columnTitle, const QStringList& columns, const QString& rowTitle, const QStringList& rows);
  /// The measure of each setting in spec order (row-major: the first parameter outer, as
  /// core's SweepSpec::valueIndices); NaN for one not finished. `format` prints a value.
  void setValues(const std::vector<double>& values, const QString& measure, const char* format = "%.3f");
  void setSelected(int index);
  void setBest(int index);
  /// The cell of spec index `index` in widget coordinates (empty if there is none).
  QRect cellRect(int index) const;

  QSize sizeHint() const override { return {420, 260}; }
  QSize minimumSizeHint() const override { return {220, 140}; }

 Q_SIGNALS:
  void cellClicked(int index);

 protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent* e) override;

 private:
  QRect grid() const;

  QString columnTitle_, rowTitle_, measure_;
  QStringList columns_, rows_;
  std::vector<double> values_;
  const char* format_ = "%.3f";
  int selected_ = -1, best_ = -1;
};

}  // namespace tof::widgets
