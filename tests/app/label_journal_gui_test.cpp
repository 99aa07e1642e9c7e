// The label journal in the workbench (issue 21 item 2) under Xvfb: a stroke is journaled while it
// is painted, before it ends; the project as a kill at that moment leaves it (a copy of its folder
// then) opens with the stroke recovered, said in the status bar, saved, and the journal emptied;
// a project whose journal cannot be made says so and paints as before. Screenshot:
// screenshots/label_journal_recovered.png.
#include <QApplication>
#include <QDir>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QtTest/QtTest>
#include <filesystem>
#include <fstream>

#include "app/workbench/main_window.h"
#include "core/labels/label_journal.h"
#include "core/project/project.h"
#include "core/synth/generator.h"
#include "tests/app/gui_test_support.h"
#include "widgets/browser/frame_browser.h"
#include "widgets/labelling/label_panel.h"
#include "widgets/views/frame_image_view.h"
#include "tests/support/timeouts.h"

using tof::test::screenshotPath;
using tof::workbench::MainWindow;
namespace fs = std::filesystem;

namespace {

/// The project folder `from` as a kill would leave it on the disk: every file as it is now.
void copyFolder(const fs::path& from, const fs::path& to) {
  fs::remove_all(to);
  fs::copy(from, to, fs::copy_options::recursive);
}

}  // namespace

class LabelJournalGuiTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase();
  void strokeInProgressIsRecoveredFromTheJournal();
  void journalThatCannotBeMadeIsSaidAndPaintingGoesOn();
  void cleanupTestCase();

 private:
  bool openProject(const QString& folder) {
    QSignalSpy shown(window_, &MainWindow::frameShown);
    if (!window_->openPath(folder)) return false;
    if (shown.isEmpty() && !shown.wait(tof::test::scaledMs(20000))) return false;
    window_->frameBrowser()->setCurrentFrame(0);
    window_->openLabelling();
    return window_->imageView()->paintMode();
  }
  QTemporaryDir dir_;
  MainWindow* window_ = nullptr;
  QString project_;
};

void LabelJournalGuiTest::initTestCase() {
  tof::test::usePrivateSettings();  // every function a process of its own, two at a time
  QVERIFY(dir_.isValid());
  qApp->setProperty("tof_no_dialogs", true);
  QVERIFY(tof::test::writeMixRecording(dir_.filePath("mix"), "mix-2"));  // 2 frames; made once per run (fixture test_recordings)
  window_ = new MainWindow;
  window_->resize(1400, 900);
  window_->show();
  QVERIFY(QTest::qWaitForWindowExposed(window_));
  QSignalSpy shown(window_, &MainWindow::frameShown);
  QVERIFY(window_->openPath(dir_.filePath("mix")));
  if (shown.isEmpty()) QVERIFY(shown.wait(tof::test::scaledMs(20000)));
  QVERIFY(window_->createProjectForShownRecording());
  project_ = QString::fromStdString(window_->project()->folder);
}

void LabelJournalGuiTest::strokeInProgressIsRecoveredFromTheJournal() {
  QVERIFY(openProject(project_));
  const std::string journal = tof::labels::labelJournalPath(project_.toStdString());
  QVERIFY(fs::exists(journal));
  const std::string id = window_->project()->recordings.front().id;
  window_->labelPanel()->chooseClassRow(1);
  const std::uint16_t cls = window_->labelPanel()->currentClass();
  QVERIFY(cls != 0);
  // A stroke across the frame, the button still down.
  auto* view = window_->imageView();
  auto at = [&](QPoint p) { return view->imageToWidget(QPointF(p)).toPoint(); };
  QTest::mousePress(view, Qt::LeftButton, {}, at(QPoint(30, 40)));
  for (int x = 32; x <= 120; x += 4) QTest::mouseMove(view, at(QPoint(x, 40 + x / 8)));
  const cv::Mat painted = window_->labels().clone();
  const int pixels = cv::countNonZero(painted == cls);
  QVERIFY2(pixels > 50, qPrintable(QString::number(pixels)));
  // Nothing of it is in a label file yet; all of it is in the journal.
  QVERIFY(!tof::project::hasLabels(*window_->project(), id, 0));
  const tof::labels::JournalContents c = tof::labels::readLabelJournal(journal);
  QCOMPARE(static_cast<int>(c.end), static_cast<int>(tof::labels::JournalEnd::Clean));
  QVERIFY(c.edits.size() > 5);  // one record per piece of the stroke
  std::size_t journaled = 0;
  for (const auto& e : c.edits) {
    QCOMPARE(e.recordingId, id);
    QCOMPARE(e.frame, 0);
    journaled += e.pixelCount();
  }
  QCOMPARE(static_cast<int>(journaled), pixels);
  // The workbench killed now: its project folder as it is.
  const QString killed = dir_.filePath("killed");
  copyFolder(project_.toStdString(), killed.toStdString());
  QTest::mouseRelease(view, Qt::LeftButton, {}, at(QPoint(120, 55)));

  QVERIFY(openProject(killed));
  const QString said = window_->statusBar()->currentMessage();
  // "... %n edit(s) on frame(s) 0 of ID": how many pieces of the stroke, and where.
  QVERIFY2(said.contains("Recovered painting") && said.contains(QString(" 0 of %1").arg(QString::fromStdString(id))), qPrintable(said));
  QVERIFY2(said.contains(QString(": %1 edit").arg(c.edits.size())), qPrintable(said));
  QCOMPARE(cv::countNonZero(window_->labels() != painted), 0);  // shown as painted
  const tof::project::Project opened = tof::project::loadProject(killed.toStdString());
  QVERIFY(tof::project::hasLabels(opened, id, 0));  // and saved
  QCOMPARE(cv::countNonZero(tof::project::loadPaintedLabels(opened, id, 0) != painted), 0);
  QVERIFY(tof::labels::readLabelJournal(tof::labels::labelJournalPath(killed.toStdString())).edits.empty());
  QVERIFY(window_->grab().save(screenshotPath("label_journal_recovered.png")));

  // Opened again, nothing more to recover: the usual message.
  QVERIFY(openProject(killed));
  QVERIFY2(!window_->statusBar()->currentMessage().contains("Recovered"), qPrintable(window_->statusBar()->currentMessage()));
}

void LabelJournalGuiTest::journalThatCannotBeMadeIsSaidAndPaintingGoesOn() {
  const QString blocked = dir_.filePath("blocked");
  copyFolder(project_.toStdString(), blocked.toStdString());
  fs::remove_all(fs::path(blocked.toStdString()) / ".journal");
  std::ofstream(fs::path(blocked.toStdString()) / ".journal") << "a file where the journal's folder goes";
  QVERIFY(openProject(blocked));
  const QString said = window_->statusBar()->currentMessage();
  QVERIFY2(said.contains("Crash-safe labelling is off") && said.contains(".journal"), qPrintable(said));
  const std::string id = window_->project()->recordings.front().id;
  window_->labelPanel()->chooseClassRow(2);
  tof::test::dragThrough(window_->imageView(), {QPoint(20, 100), QPoint(60, 104), QPoint(100, 100)});
  const std::uint16_t cls = window_->labelPanel()->currentClass();
  QVERIFY(cv::countNonZero(window_->labels() == cls) > 20);
  const tof::project::Project p = tof::project::loadProject(blocked.toStdString());
  QTRY_VERIFY_WITH_TIMEOUT(tof::project::hasLabels(p, id, 0) && cv::countNonZero(tof::project::loadPaintedLabels(p, id, 0) == cls) > 20,
      tof::test::scaledMs(10000));
}

void LabelJournalGuiTest::cleanupTestCase() {
  delete window_;
  window_ = nullptr;
}

QTEST_MAIN(LabelJournalGuiTest)
#include "label_journal_gui_test.moc"
