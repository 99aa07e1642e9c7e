#include "widgets/common/chart_reset.h"

#include <QAbstractAxis>
#include <QChart>

namespace tof::widgets {

void clearChart(QChart* chart) {
  chart->removeAllSeries();
  for (QAbstractAxis* a : chart->axes()) {
    chart->removeAxis(a);
    delete a;
  }
}

}  // namespace tof::widgets
