#include "app/workbench/workspaces.h"

#include <QAction>
#include <QActionGroup>
#include <QDockWidget>
#include <QMainWindow>
#include <QMenu>
#include <QSettings>
#include <QToolBar>
#include <algorithm>

namespace tof::workbench {
namespace {

QSettings settings() { return QSettings("ToFWorkbench", "tofworkbench"); }

}  // namespace

Workspaces::Workspaces(QMainWindow* window, Panels panels, QObject* parent)
    : QObject(parent), window_(window), panels_(std::move(panels)) {}

QString Workspaces::name(Workspace w) {
  switch (w) {
    case Workspace::Browse: return tr("Browse");
    case Workspace::LabelAndTrain: return tr("Label && Train");
    case Workspace::Calibrate: return tr("Calibrate");
    case Workspace::EvaluateAndTune: return tr("Evaluate && Tune");
    case Workspace::Objects: return tr("Objects");
  }
  return {};
}

QString Workspaces::key(Workspace w) { return QString("workspaces/layout%1").arg(static_cast<int>(w)); }

void Workspaces::addActions(QMenu* view, QToolBar* bar) {
  initial_ = window_->saveState();
  QMenu* menu = view->addMenu(tr("&Workspace"));
  group_ = new QActionGroup(this);
  group_->setExclusive(true);
  static const char* tips[] = {
      QT_TR_NOOP("The frames, the timeline and the two views: looking through a recording"),
      QT_TR_NOOP("Painting classes and training the per-pixel forest"),
      QT_TR_NOOP("Calibrating the rig from the checkerboard recording shown"),
      QT_TR_NOOP("Two models side by side, and the forest's settings"),
      QT_TR_NOOP("The whole objects on the table: found, named, learnt and tracked"),
  };
  for (int i = 0; i < kWorkspaces; ++i) {
    const auto w = static_cast<Workspace>(i);
    QAction* a = menu->addAction(name(w));
    a->setObjectName(QString("workspace%1").arg(i + 1));
    a->setCheckable(true);
    a->setShortcut(QKeySequence(Qt::CTRL | static_cast<Qt::Key>(Qt::Key_1 + i)));
    a->setToolTip(QString("%1 (%2)").arg(tr(tips[i]), a->shortcut().toString(QKeySequence::NativeText)));
    group_->addAction(a);
    bar->addAction(a);
    actions_[static_cast<size_t>(i)] = a;
    connect(a, &QAction::triggered, this, [this, w] { switchTo(w); });
  }
  menu->addSeparator();
  menu->addAction(tr("&Reset Layouts"), this, &Workspaces::resetLayouts)
      ->setToolTip(tr("Every workspace back to its own panels at their first sizes"));
}

void Workspaces::remember() {
  if (entered_) settings().setValue(key(current_), window_->saveState());
}

void Workspaces::switchTo(Workspace w) {
  remember();
  current_ = w;
  entered_ = true;
  panels_.open(w);
  // Its own docks and nothing else; then as the user arranged it, if they did (a dock made
  // after that arrangement was saved keeps the first choice).
  const QList<QDockWidget*> own = panels_.docks(w);
  for (QDockWidget* d : panels_.allDocks())
    if (!own.contains(d)) d->hide();
  for (QDockWidget* d : own) d->show();
  const QByteArray saved = settings().value(key(w)).toByteArray();
  if (!saved.isEmpty()) {
    window_->restoreState(saved);
  } else {
    // First sizes that leave the views most of the window: a side dock at most a quarter of its
    // width, a dock under the views its own height but at most a third of the window's (the
    // panels scroll; the timeline does not grow into room another workspace's dock left).
    QList<QDockWidget*> side, below;
    QList<int> widths, heights;
    for (QDockWidget* d : own) {
      if (d->isFloating()) continue;
      const Qt::DockWidgetArea area = window_->dockWidgetArea(d);
      if ((area == Qt::LeftDockWidgetArea || area == Qt::RightDockWidgetArea) && d->width() > window_->width() / 4)
        side << d, widths << window_->width() / 4;
      if (area == Qt::BottomDockWidgetArea || area == Qt::TopDockWidgetArea)
        below << d, heights << std::min(window_->height() / 3, std::max(d->sizeHint().height(), d->minimumSizeHint().height()));
    }
    if (!side.isEmpty()) window_->resizeDocks(side, widths, Qt::Horizontal);
    if (!below.isEmpty()) window_->resizeDocks(below, heights, Qt::Vertical);
  }
  for (QDockWidget* d : own)
    if (d->isVisible()) d->raise();  // tabbed with another: its tab in front
  actions_[static_cast<size_t>(w)]->setChecked(true);
  Q_EMIT switched(w);
}

void Workspaces::resetLayouts() {
  QSettings s = settings();
  for (int i = 0; i < kWorkspaces; ++i) s.remove(key(static_cast<Workspace>(i)));
  entered_ = false;  // the arrangement shown now is not kept as the current one's
  window_->restoreState(initial_);  // the docks' first sizes and places
  switchTo(current_);
}

}  // namespace tof::workbench
