// Workspaces (app/workbench/workspaces) under Xvfb with real key events: Ctrl+1..5 switch the
// panels shown, each workspace's arrangement is remembered when the user leaves it, and in each
// one the 2D and 3D views keep most of the window. On a synthetic object-mix recording (core/synth,
// made here) in a project made for it. Screenshots of every workspace at 1400x900 and 1920x1080
// land in the build tree (screenshots/workspace_*.png).
#include <QApplication>
#include <QDir>
#include <QDockWidget>
#include <QLabel>
#include <QTabBar>
#include <QTabWidget>
#include <QSettings>
#include <QSignalSpy>
#include <QSplitter>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest/QtTest>

#include "app/workbench/main_window.h"
#include "tests/app/gui_test_support.h"
#include "core/synth/generator.h"
#include "widgets/forest/model_info_view.h"
#include "widgets/forest/sweep_panel.h"
#include "widgets/views/frame_image_view.h"
#include "widgets/views/point_cloud_view.h"
#include "tests/support/timeouts.h"

using tof::test::screenshotPath;
using tof::workbench::MainWindow;
using tof::workbench::Workspace;

namespace {

QStringList visibleDocks(MainWindow* w) {
  QStringList names;
  for (QDockWidget* d : w->findChildren<QDockWidget*>())
    if (d->isVisible()) names << d->objectName();
  names.sort();
  return names;
}

}  // namespace

class WorkspacesTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase();
  void keysSwitchThePanels();
  void evaluateAndTuneShowsWhatTheForestUses();
  void anArrangementIsRememberedPerWorkspace();
  void theViewsKeepMostOfTheWindow();
  void cleanupTestCase();

 private:
  void press(int n) {
    window_->activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(window_));
    window_->imageView()->setFocus();
    QTest::keyClick(window_->imageView(), static_cast<Qt::Key>(Qt::Key_0 + n), Qt::ControlModifier);
  }
  QTemporaryDir dir_;
  MainWindow* window_ = nullptr;
};

void WorkspacesTest::initTestCase() {
  QVERIFY(dir_.isValid());
  qApp->setProperty("tof_no_dialogs", true);
  QVERIFY(tof::test::writeMixRecording(dir_.filePath("mix"), "mix-3"));  // 3 frames; made once per run (fixture test_recordings)
  QSettings("ToFWorkbench", "tofworkbench").remove("workspaces");  // no arrangement from an earlier run
  window_ = new MainWindow;
  window_->resize(1400, 900);
  window_->show();
  QVERIFY(QTest::qWaitForWindowExposed(window_));
  QSignalSpy shown(window_, &MainWindow::frameShown);
  QVERIFY(window_->openPath(dir_.filePath("mix")));
  if (shown.isEmpty()) QVERIFY(shown.wait(tof::test::scaledMs(20000)));
  QVERIFY(window_->createProjectForShownRecording());
}

void WorkspacesTest::keysSwitchThePanels() {
  const std::map<int, QStringList> expected = {
      {1, {"framesDock", "timelineDock"}},
      {2, {"framesDock", "labelDock", "timelineDock"}},
      {3, {"calibrationDock", "framesDock"}},
      {4, {"evaluationDock", "labelDock"}},
      {5, {"objectsDock", "timelineDock"}},
  };
  for (const auto& [n, docks] : expected) {
    QSignalSpy switched(window_->workspaces(), &tof::workbench::Workspaces::switched);
    press(n);
    QCOMPARE(switched.size(), 1);
    QCOMPARE(static_cast<int>(window_->workspaces()->current()), n - 1);
    QCOMPARE(visibleDocks(window_).join(","), docks.join(","));
    QVERIFY(window_->findChild<QAction*>(QString("workspace%1").arg(n))->isChecked());
  }
}

void WorkspacesTest::evaluateAndTuneShowsWhatTheForestUses() {
  // The Evaluation dock's second tab: no model in this project yet, and it says so.
  press(4);
  auto* tabs = window_->findChild<QTabWidget*>("evaluationTabs");
  QVERIFY(tabs && tabs->isVisible());
  QCOMPARE(tabs->count(), 3);  // Two Models, What the Forest Uses, Sweep
  QCOMPARE(tabs->widget(2), static_cast<QWidget*>(window_->sweepPanel()));
  QTest::mouseClick(tabs->tabBar(), Qt::LeftButton, {}, tabs->tabBar()->tabRect(1).center());
  QCOMPARE(tabs->currentIndex(), 1);
  QVERIFY(window_->modelInfoView()->isVisible());
  QVERIFY2(window_->modelInfoView()->summaryLabel()->text().startsWith("No model"), qPrintable(window_->modelInfoView()->summaryLabel()->text()));
  tabs->setCurrentIndex(0);
}

void WorkspacesTest::anArrangementIsRememberedPerWorkspace() {
  // In Label & Train the user closes the timeline; in Browse it is there; back in Label & Train
  // it stays closed, and the Labels dock keeps the width it was given.
  press(2);
  auto* timeline = window_->findChild<QDockWidget*>("timelineDock");
  auto* labels = window_->findChild<QDockWidget*>("labelDock");
  timeline->close();
  window_->resizeDocks({labels}, {420}, Qt::Horizontal);
  QApplication::processEvents();
  const int width = labels->width();
  press(1);
  QVERIFY(timeline->isVisible());
  QVERIFY(!labels->isVisible());
  press(2);
  QVERIFY(!timeline->isVisible());
  QVERIFY(labels->isVisible());
  QVERIFY2(std::abs(labels->width() - width) <= 2, qPrintable(QString("%1 vs %2").arg(labels->width()).arg(width)));
  // Reset Layouts: the workspace's own panels again.
  window_->workspaces()->resetLayouts();
  QVERIFY(timeline->isVisible());
}

void WorkspacesTest::theViewsKeepMostOfTheWindow() {
  for (const QSize size : {QSize(1400, 900), QSize(1920, 1080)}) {
    window_->resize(size);
    for (int n = 1; n <= 5; ++n) {
      press(n);
      auto* split = qobject_cast<QSplitter*>(window_->centralWidget());
      QVERIFY(split);
      const auto shareOfViews = [&] { return static_cast<double>(split->width() * split->height()) / (window_->width() * window_->height()); };
      // The views' share of the window, measured: 0.39 (Label & Train and Evaluate & Tune at
      // 1400x900: the panels at their narrowest) to 0.66 (Browse) at 1400x900, 0.49 to 0.72 at
      // 1920x1080; with every panel open at once (printed at the end) 0.22 and 0.32. Waited for:
      // the layout settles in the event loop after the docks' show and hide.
      QTRY_VERIFY2(shareOfViews() > (size.width() < 1900 ? 0.35 : 0.45),
                   qPrintable(QString("%1 at %2x%3: %4").arg(tof::workbench::Workspaces::name(static_cast<Workspace>(n - 1)))
                                  .arg(size.width()).arg(size.height()).arg(shareOfViews())));
      const double share = shareOfViews();
      QVERIFY(window_->saveScreenshot(screenshotPath(QString("workspace_%1_%2x%3.png").arg(n).arg(size.width()).arg(size.height()))));
      qInfo("%s at %dx%d: views %.2f of the window", qPrintable(tof::workbench::Workspaces::name(static_cast<Workspace>(n - 1))),
            size.width(), size.height(), share);
    }
  }
  // What the window was before workspaces, every panel open at once: the views' share, printed.
  for (const QSize size : {QSize(1400, 900), QSize(1920, 1080)}) {
    window_->resize(size);
    window_->openLabelling();
    window_->openCalibration();
    window_->openEvaluation();
    window_->openObjects();
    window_->openPreprocessing();
    for (QDockWidget* d : window_->findChildren<QDockWidget*>()) d->show();
    QVERIFY(tof::test::waitForIdle(window_));  // the panels' jobs and the layout's posted events handled
    auto* split = qobject_cast<QSplitter*>(window_->centralWidget());
    qInfo("every panel open at %dx%d: views %.2f of the window", size.width(), size.height(),
          static_cast<double>(split->width() * split->height()) / (window_->width() * window_->height()));
  }
}

void WorkspacesTest::cleanupTestCase() { delete window_; }

int main(int argc, char** argv) {
  tof::widgets::setDefaultSurfaceFormatForVtk();
  QStandardPaths::setTestModeEnabled(true);  // the remembered layouts stay out of the user's settings
  tof::test::usePrivateSettings();            // and out of every other test process's
  QApplication app(argc, argv);
  WorkspacesTest t;
  return QTest::qExec(&t, argc, argv);
}

#include "workspaces_test.moc"
