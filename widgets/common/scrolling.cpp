#include "widgets/common/scrolling.h"

#include <QFrame>
#include <QScrollArea>
#include <QScrollBar>
#include <algorithm>

namespace tof::widgets {

QScrollArea* scrolling(QWidget* panel, const char* name, int minHeight, QWidget* parent) {
  auto* scroll = new QScrollArea(parent);
  scroll->setObjectName(name);
  scroll->setWidget(panel);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  scroll->setMinimumWidth(panel->minimumSizeHint().width() + scroll->verticalScrollBar()->sizeHint().width());
  scroll->setMinimumHeight(std::min(minHeight, panel->minimumSizeHint().height()));
  return scroll;
}

}  // namespace tof::widgets
