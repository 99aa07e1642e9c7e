#pragma once
// Emptying a QChart before it is filled again: removeAllSeries() deletes the series, but
// removeAxis() only hands the axis back (the chart releases its ownership), so the axes are
// deleted here. Every panel that redraws a chart goes through this (one axis pair leaked per
// redraw before: LeakSanitizer, docs/reliability.md).

#include <QtGlobal>

QT_BEGIN_NAMESPACE
class QChart;
QT_END_NAMESPACE

namespace tof::widgets {

/// Removes and deletes every series and axis of `chart`.
void clearChart(QChart* chart);

}  // namespace tof::widgets
