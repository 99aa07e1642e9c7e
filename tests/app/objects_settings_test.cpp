// The Objects workspace's segmentation settings are kept from one session to the next (QSettings
// objects/segmentation): set with real key events in one main window, they are the panel's in the
// next one and find what they found before; a kept value that cannot be used (a hand-edited
// settings file) leaves every setting at its default and the status bar says which and where.
#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QSettings>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QtTest/QtTest>

#include "app/workbench/controllers/objects_controller.h"
#include "app/workbench/main_window.h"
#include "tests/app/gui_test_support.h"
#include "core/synth/generator.h"
#include "widgets/objects/objects_panel.h"
#include "widgets/views/frame_image_view.h"
#include "widgets/views/point_cloud_view.h"
#include "tests/support/timeouts.h"

using tof::workbench::MainWindow;
namespace ob = tof::objects;

namespace {

QSettings appSettings() { return QSettings("ToFWorkbench", "tofworkbench"); }

/// Types `text` into a spin box as a user does (all selected, typed, Return).
template <typename SpinBox>
void type(SpinBox* box, const QString& text) {
  box->setFocus();
  box->selectAll();
  QTest::keyClicks(box, text);
  QTest::keyClick(box, Qt::Key_Return);
}

}  // namespace

class ObjectsSettingsTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase();
  void settingsSetInOneSessionAreTheNextOnes();
  void aDamagedKeptValueLeavesTheDefaultsAndSaysSo();
  void cleanupTestCase();

 private:
  /// A main window, showing the recording when `open` (as a session that starts with it).
  MainWindow* openWindow(bool open = true);
  QTemporaryDir dir_;
  QString recording_;
};

void ObjectsSettingsTest::initTestCase() {
  QVERIFY(dir_.isValid());
  qApp->setProperty("tof_no_dialogs", true);
  appSettings().remove("objects");
  recording_ = dir_.filePath("mix");
  QVERIFY(tof::test::writeMixRecording(recording_, "mix-2-seed21"));  // 2 frames; made once per run (fixture test_recordings)
}

MainWindow* ObjectsSettingsTest::openWindow(bool open) {
  auto* w = new MainWindow;
  w->resize(1400, 860);
  w->show();
  if (!QTest::qWaitForWindowExposed(w) || !open) return w;
  QSignalSpy shown(w, &MainWindow::frameShown);
  w->openPath(recording_);
  if (shown.isEmpty()) shown.wait(tof::test::scaledMs(20000));
  return w;
}

void ObjectsSettingsTest::settingsSetInOneSessionAreTheNextOnes() {
  MainWindow* w = openWindow();
  w->openObjects();
  QSignalSpy recognised(w, &MainWindow::objectsRecognised);
  QVERIFY(recognised.wait(tof::test::scaledMs(30000)));
  const ob::SegmentationSettings defaults;
  auto* panel = w->objectsPanel();
  QCOMPARE(panel->settings().bandMin, defaults.bandMin);
  // Connected depth pixels with a 1.5 cm step, the band from 2 cm, nothing under 80 points.
  auto* components = panel->findChild<QComboBox*>("objectsComponents");
  components->setFocus();
  QTest::keyClick(components, Qt::Key_Down);  // plane grid -> connected depth pixels
  QCOMPARE(panel->settings().components, ob::ComponentMethod::OrganizedComponents);
  type(panel->findChild<QDoubleSpinBox*>("objectsTolerance"), "1.5");
  type(panel->findChild<QDoubleSpinBox*>("objectsBandMin"), "2");
  type(panel->findChild<QSpinBox*>("objectsMinPoints"), "80");
  QTRY_VERIFY_WITH_TIMEOUT(!w->objectsController()->isRecognising(), tof::test::scaledMs(30000));
  const ob::SegmentationSettings set = panel->settings();
  QCOMPARE(set.neighbourDistance, 0.015);
  QCOMPARE(set.bandMin, 0.02);
  QCOMPARE(set.minPoints, 80);
  QCOMPARE(set.cellSize, defaults.cellSize);  // the grid's cell is not the tolerance shown now
  const int found = panel->rowCount();
  QVERIFY2(found >= 2, qPrintable(panel->summary()));
  delete w;

  // The next session: the same settings in the panel, the same objects found with them.
  w = openWindow();
  panel = w->objectsPanel();
  const ob::SegmentationSettings restored = panel->settings();
  QCOMPARE(restored.components, ob::ComponentMethod::OrganizedComponents);
  QCOMPARE(restored.neighbourDistance, 0.015);
  QCOMPARE(restored.bandMin, 0.02);
  QCOMPARE(restored.minPoints, 80);
  QCOMPARE(restored.cellSize, defaults.cellSize);
  QCOMPARE(restored.plane, defaults.plane);
  QCOMPARE(restored.bandMax, defaults.bandMax);
  QCOMPARE(panel->findChild<QComboBox*>("objectsComponents")->currentData().toInt(), int(ob::ComponentMethod::OrganizedComponents));
  QCOMPARE(panel->findChild<QDoubleSpinBox*>("objectsTolerance")->value(), 1.5);
  QSignalSpy recognised2(w, &MainWindow::objectsRecognised);
  w->openObjects();
  QVERIFY(recognised2.wait(tof::test::scaledMs(30000)));
  QTRY_VERIFY_WITH_TIMEOUT(!w->objectsController()->isRecognising(), tof::test::scaledMs(30000));
  QCOMPARE(panel->rowCount(), found);
  // Back to the grid: its cell is the one it had, not the 1.5 cm typed for the other method.
  auto* components2 = panel->findChild<QComboBox*>("objectsComponents");
  components2->setFocus();
  QTest::keyClick(components2, Qt::Key_Up);
  QCOMPARE(panel->settings().components, ob::ComponentMethod::PlaneGrid);
  QCOMPARE(panel->findChild<QDoubleSpinBox*>("objectsTolerance")->value(), 100 * defaults.cellSize);
  QCOMPARE(appSettings().value("objects/segmentation/components").toString(), QString("plane-grid"));
  // A cell typed for the grid stays the grid's when the other method is chosen and back.
  type(panel->findChild<QDoubleSpinBox*>("objectsTolerance"), "1.2");
  QTest::keyClick(components2, Qt::Key_Down);
  QCOMPARE(panel->findChild<QDoubleSpinBox*>("objectsTolerance")->value(), 1.5);
  QTest::keyClick(components2, Qt::Key_Up);
  QCOMPARE(panel->findChild<QDoubleSpinBox*>("objectsTolerance")->value(), 1.2);
  QCOMPARE(panel->settings().cellSize, 0.012);
  QCOMPARE(panel->settings().neighbourDistance, 0.015);
  delete w;
}

void ObjectsSettingsTest::aDamagedKeptValueLeavesTheDefaultsAndSaysSo() {
  // A band whose top is below its bottom, then a method this version does not know, as a hand
  // edit (or another version) leaves them.
  {
    QSettings q = appSettings();
    q.setValue("objects/segmentation/band_min_m", 0.02);
    q.setValue("objects/segmentation/band_max_m", 0.01);
    q.setValue("objects/segmentation/min_points", 80);
  }
  // At start, before a recording is opened (whose own message would follow it).
  MainWindow* w = openWindow(false);
  const ob::SegmentationSettings defaults, s = w->objectsPanel()->settings();
  QCOMPARE(s.bandMin, defaults.bandMin);
  QCOMPARE(s.bandMax, defaults.bandMax);
  QCOMPARE(s.minPoints, defaults.minPoints);  // valid by itself, but none of a refused set is used
  QTRY_VERIFY_WITH_TIMEOUT(w->statusBar()->currentMessage().contains("not used"), tof::test::scaledMs(5000));
  const QString said = w->statusBar()->currentMessage();
  qInfo("%s", qPrintable(said));
  QVERIFY2(said.contains("band") && said.contains(appSettings().fileName()), qPrintable(said));
  delete w;
  {
    QSettings q = appSettings();
    q.setValue("objects/segmentation/band_max_m", 0.3);
    q.setValue("objects/segmentation/components", "voxel-clusters");
  }
  w = openWindow(false);
  QCOMPARE(w->objectsPanel()->settings().components, defaults.components);
  QCOMPARE(w->objectsPanel()->settings().bandMax, defaults.bandMax);
  QTRY_VERIFY_WITH_TIMEOUT(w->statusBar()->currentMessage().contains("voxel-clusters"), tof::test::scaledMs(5000));
  delete w;
  // Nothing damaged: no message.
  appSettings().remove("objects");
  w = openWindow(false);
  QVERIFY(tof::test::waitForIdle(w));  // what the start posted (the refusal would be) has been handled
  QVERIFY2(!w->statusBar()->currentMessage().contains("not used"), qPrintable(w->statusBar()->currentMessage()));
  delete w;
}

void ObjectsSettingsTest::cleanupTestCase() { appSettings().remove("objects"); }

int main(int argc, char** argv) {
  tof::widgets::setDefaultSurfaceFormatForVtk();
  QStandardPaths::setTestModeEnabled(true);
  tof::test::usePrivateSettings();  // every function a process of its own, two at a time
  QApplication app(argc, argv);
  ObjectsSettingsTest t;
  return QTest::qExec(&t, argc, argv);
}

#include "objects_settings_test.moc"
