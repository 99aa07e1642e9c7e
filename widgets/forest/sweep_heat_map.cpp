#include "widgets/forest/sweep_heat_map.h"

#include <QMouseEvent>
#include <QPainter>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tof::widgets {

namespace {

/// A perceptually ordered ramp (close to matplotlib's viridis at five stops), t in [0, 1].
QColor ramp(double t) {
  static const double stops[5][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  t = std::clamp(t, 0.0, 1.0) * 4;
  const int i = std::min(3, static_cast<int>(t));
  const double f = t - i;
  auto mix = [&](int c) { return static_cast<int>(std::lround(stops[i][c] + f * (stops[i + 1][c] - stops[i][c]))); };
  return QColor(mix(0), mix(1), mix(2));
}

}  // namespace

SweepHeatMap::SweepHeatMap(QWidget* parent) : QWidget(parent) {
  setObjectName("sweepHeatMap");
  setMouseTracking(false);
}

void SweepHeatMap::setAxes(const QString& columnTitle, const QStringList& columns, const QString& rowTitle, const QStringList& rows) {
  columnTitle_ = columnTitle, columns_ = columns, rowTitle_ = rowTitle, rows_ = rows;
  values_.assign(static_cast<size_t>(columns.size() * rows.size()), NAN);
  selected_ = best_ = -1;
  update();
}

void SweepHeatMap::setValues(const std::vector<double>& values, const QString& measure, const char* format) {
  values_ = values;
  measure_ = measure;
  format_ = format;
  update();
}

void SweepHeatMap::setSelected(int index) {
  selected_ = index;
  update();
}

void SweepHeatMap::setBest(int index) {
  best_ = index;
  update();
}

QRect SweepHeatMap::grid() const {
  const QFontMetrics fm(font());
  int labelWidth = fm.horizontalAdvance(rowTitle_);
  for (const QString& r : rows_) labelWidth = std::max(labelWidth, fm.horizontalAdvance(r));
  const int left = labelWidth + 12, top = 2 * fm.height() + 8, bottom = 2 * fm.height() + 8;
  return QRect(left, top, std::max(10, width() - left - 8), std::max(10, height() - top - bottom));
}

QRect SweepHeatMap::cellRect(int index) const {
  const int nc = static_cast<int>(columns_.size()), nr = static_cast<int>(rows_.size());
  if (nc == 0 || nr == 0 || index < 0 || index >= nc * nr) return {};
  const QRect g = grid();
  const int col = index / nr, row = index % nr;  // the first parameter outer (core's spec order)
  const int x0 = g.left() + g.width() * col / nc, x1 = g.left() + g.width() * (col + 1) / nc;
  const int y0 = g.top() + g.height() * row / nr, y1 = g.top() + g.height() * (row + 1) / nr;
  return QRect(x0, y0, x1 - x0, y1 - y0);
}

void SweepHeatMap::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), palette().base());
  if (columns_.isEmpty() || rows_.isEmpty()) return;
  const QFontMetrics fm(font());
  double lo = INFINITY, hi = -INFINITY;
  for (double v : values_)
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  const QRect g = grid();
  // Title: the measure, and the range its colours span.
  QString title = measure_;
  if (std::isfinite(lo)) {
    char a[32], b[32];
    std::snprintf(a, sizeof a, format_, lo);
    std::snprintf(b, sizeof b, format_, hi);
    title += tr("  (dark %1, bright %2)").arg(a, b);
  }
  p.setPen(palette().text().color());
  p.drawText(QRect(0, 2, width(), fm.height()), Qt::AlignHCenter, title);
  for (int i = 0; i < static_cast<int>(values_.size()); ++i) {
    const QRect c = cellRect(i);
    if (c.isEmpty()) continue;
    const double v = values_[static_cast<size_t>(i)];
    const bool known = std::isfinite(v);
    const QColor fill = known ? ramp(hi > lo ? (v - lo) / (hi - lo) : 1.0) : QColor(200, 200, 200);
    p.fillRect(c.adjusted(1, 1, -1, -1), fill);
    if (known) {
      char t[32];
      std::snprintf(t, sizeof t, format_, v);
      p.setPen(fill.lightness() > 140 ? Qt::black : Qt::white);
      p.drawText(c, Qt::AlignCenter, QString::fromLatin1(t) + (i == best_ ? QStringLiteral(" \u2605") : QString()));
    }
    if (i == selected_) {
      p.setPen(QPen(palette().highlight().color(), 3));
      p.drawRect(c.adjusted(2, 2, -2, -2));
    }
  }
  p.setPen(palette().text().color());
  const int nr = static_cast<int>(rows_.size());
  for (int c = 0; c < columns_.size(); ++c) {
    const QRect cell = cellRect(c * nr);
    p.drawText(QRect(cell.left(), g.bottom() + 4, cell.width(), fm.height()), Qt::AlignHCenter, columns_[c]);
  }
  for (int r = 0; r < nr; ++r) {
    const QRect cell = cellRect(r);
    p.drawText(QRect(0, cell.top(), g.left() - 6, cell.height()), Qt::AlignRight | Qt::AlignVCenter, rows_[r]);
  }
  p.drawText(QRect(g.left(), g.bottom() + 4 + fm.height(), g.width(), fm.height()), Qt::AlignHCenter, columnTitle_);
  p.drawText(QRect(0, g.top() - fm.height() - 4, g.left() + 40, fm.height()), Qt::AlignLeft, rowTitle_);
}

void SweepHeatMap::mousePressEvent(QMouseEvent* e) {
  for (int i = 0; i < static_cast<int>(values_.size()); ++i)
    if (cellRect(i).contains(e->position().toPoint())) {
      Q_EMIT cellClicked(i);
      return;
    }
  QWidget::mousePressEvent(e);
}

}  // namespace tof::widgets
