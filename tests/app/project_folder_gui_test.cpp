// A project the workbench cannot own (issue 21's bad input), under Xvfb:
// - a read-only project folder opens, says its folder cannot be written and why, keeps painting
//   off (nothing painted could be kept), changes no file; Save Project As makes a copy to paint in;
// - a project another program holds (its lock, core/project/project_lock.h) is refused naming the
//   holder, and the project shown stays open as it was; let go, it opens;
// - a project and a recording on a path with spaces and non-ASCII characters open, paint, train
//   (the model kept in the project's models/) and export the model there.
// Two workbench processes and a SIGKILLed holder: tests/app/project_bad_input_test.sh (lock).
#include <QApplication>
#include <QLabel>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QtTest/QtTest>
#include <filesystem>
#include <unistd.h>

#include "app/workbench/main_window.h"
#include "core/forest/model_file.h"
#include "core/forest/model_history.h"
#include "core/project/project.h"
#include "core/project/project_lock.h"
#include "core/project/project_setup.h"
#include "core/synth/generator.h"
#include "tests/app/gui_test_support.h"
#include "tests/support/read_only_folder.h"
#include "widgets/browser/frame_browser.h"
#include "widgets/labelling/label_panel.h"
#include "widgets/views/frame_image_view.h"
#include "tests/support/timeouts.h"

using tof::workbench::MainWindow;
namespace fs = std::filesystem;

namespace {

/// Every file under `root` with its bytes, for "nothing changed".
std::map<std::string, QByteArray> contents(const fs::path& root) {
  std::map<std::string, QByteArray> all;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    QFile f(QString::fromStdString(e.path().string()));
    if (f.open(QIODevice::ReadOnly)) all[e.path().lexically_relative(root).string()] = f.readAll();
  }
  return all;
}

/// The label panel's note saying why painting is off (empty when it is on).
QString paintingOffNote(tof::widgets::LabelPanel* panel) {
  for (QLabel* l : panel->findChildren<QLabel*>())
    if (l->isVisibleTo(panel) && l->text().contains("cannot be written")) return l->text();
  return {};
}

}  // namespace

class ProjectFolderGuiTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase();
  void readOnlyProjectOpensWithPaintingOffAndSaveAsMakesACopyToPaintIn();
  void projectAnotherProgramHoldsIsRefusedNamingItAndTheShownOneStays();
  void projectOnAPathWithSpacesAndNonAsciiCharactersPaintsTrainsAndExports();
  void cleanupTestCase();

 private:
  /// A project with the synthetic recording in `folder`.
  QString makeProject(const QString& name) {
    const std::string folder = dir_.filePath(name).toStdString();
    tof::project::Project p = tof::project::createProject(folder, name.toStdString(), tof::project::classesFromNames({"background", "cup", "box"}));
    tof::project::addRecording(p, recording_.toStdString());
    return QString::fromStdString(folder);
  }
  bool open(const QString& folder) {
    QSignalSpy shown(window_, &MainWindow::frameShown);
    if (!window_->openPath(folder)) return false;
    if (shown.isEmpty() && !shown.wait(tof::test::scaledMs(20000))) return false;
    window_->frameBrowser()->setCurrentFrame(0);
    window_->openLabelling();
    return true;
  }
  QTemporaryDir dir_;
  QString recording_;
  MainWindow* window_ = nullptr;
};

void ProjectFolderGuiTest::initTestCase() {
  QVERIFY(dir_.isValid());
  qApp->setProperty("tof_no_dialogs", true);
  recording_ = dir_.filePath("mix");
  QVERIFY(tof::test::writeMixRecording(recording_, "mix-2"));  // 2 frames; made once per run (fixture test_recordings)
  window_ = new MainWindow;
  window_->resize(1400, 900);
  window_->show();
  QVERIFY(QTest::qWaitForWindowExposed(window_));
}

void ProjectFolderGuiTest::readOnlyProjectOpensWithPaintingOffAndSaveAsMakesACopyToPaintIn() {
  const QString project = makeProject("read-only");
  const fs::path folder = project.toStdString();
  const auto before = contents(folder);
  tof::test::ReadOnlyFolder ro(folder);
  if (!ro.ok()) QSKIP(ro.why().c_str());

  QVERIFY(open(project));
  const QString said = window_->statusBar()->currentMessage();
  QVERIFY2(said.contains("Its folder cannot be written (") && said.contains("Save Project As makes a copy"), qPrintable(said));
  QVERIFY2(said.contains("Read-only file system") || said.contains("Permission denied"), qPrintable(said));
  QVERIFY(!window_->imageView()->paintMode());
  const QString note = paintingOffNote(window_->labelPanel());
  QVERIFY2(note.contains("This project's folder cannot be written") && note.contains("Save Project As"), qPrintable(note));
  // A drag over the view paints nothing (it would be lost), and no file changed.
  window_->labelPanel()->chooseClassRow(1);
  tof::test::dragThrough(window_->imageView(), {QPoint(20, 60), QPoint(60, 64), QPoint(100, 60)});
  QCOMPARE(cv::countNonZero(window_->labels()), 0);
  QTRY_VERIFY(!window_->isWriting());
  QVERIFY(contents(folder) == before);
  QVERIFY(!fs::exists(folder / ".project.lock") && !fs::exists(folder / ".journal"));

  // A copy where it can be written: painting is on there and saved there.
  const QString copy = dir_.filePath("copy of read-only");
  QSignalSpy saved(window_, &MainWindow::projectSaved);
  QVERIFY(window_->saveProjectAs(copy));
  QVERIFY(saved.wait(tof::test::scaledMs(30000)));
  QVERIFY(saved.takeFirst().at(0).toBool());
  QCOMPARE(QString::fromStdString(window_->project()->folder), copy);
  window_->openLabelling();
  QVERIFY(window_->imageView()->paintMode());
  QVERIFY(paintingOffNote(window_->labelPanel()).isEmpty());
  window_->labelPanel()->chooseClassRow(1);
  const std::uint16_t cls = window_->labelPanel()->currentClass();
  tof::test::dragThrough(window_->imageView(), {QPoint(20, 60), QPoint(60, 64), QPoint(100, 60)});
  QVERIFY(cv::countNonZero(window_->labels() == cls) > 20);
  const tof::project::Project p = tof::project::loadProject(copy.toStdString());
  const std::string id = p.recordings.front().id;
  QTRY_VERIFY_WITH_TIMEOUT(tof::project::hasLabels(p, id, 0) && cv::countNonZero(tof::project::loadPaintedLabels(p, id, 0) == cls) > 20,
      tof::test::scaledMs(10000));
  QVERIFY(contents(folder) == before);
}

void ProjectFolderGuiTest::projectAnotherProgramHoldsIsRefusedNamingItAndTheShownOneStays() {
  const QString mine = makeProject("mine"), held = makeProject("held elsewhere");
  QVERIFY(open(mine));
  QVERIFY(window_->imageView()->paintMode());
  const auto before = contents(held.toStdString());
  {
    // Another program's lock: taken here, so the holder is this process under another name
    // (the lock is per open file, so this process's window is refused like any other).
    tof::project::ProjectLock other(held.toStdString(), "tofcli project add");
    QVERIFY(other.held());
    QVERIFY(!window_->openPath(held));
    const QString error = window_->lastError();
    QVERIFY2(error.contains(held + " is open in another program: tofcli project add (pid " + QString::number(::getpid()) + " on host ") &&
                 error.contains("Nothing was changed"),
             qPrintable(error));
    // The project shown stays open, and paintable.
    QCOMPARE(QString::fromStdString(window_->project()->folder), mine);
    QVERIFY(window_->imageView()->paintMode());
    QVERIFY(contents(held.toStdString()).at("project.json") == before.at("project.json"));
  }
  // Let go: it opens, and this window holds it now.
  QVERIFY(open(held));
  QCOMPARE(QString::fromStdString(window_->project()->folder), held);
  tof::project::ProjectLock after(held.toStdString(), "tofcli project add");
  QCOMPARE(static_cast<int>(after.outcome()), static_cast<int>(tof::project::ProjectLock::Outcome::InUse));
  QCOMPARE(after.holder().program, std::string("tofworkbench"));
  // And "mine", given up, can be taken by another program.
  tof::project::ProjectLock mineNow(mine.toStdString(), "tofcli project add");
  QVERIFY(mineNow.held());
}

void ProjectFolderGuiTest::projectOnAPathWithSpacesAndNonAsciiCharactersPaintsTrainsAndExports() {
  const fs::path where = fs::path(dir_.filePath("Daten mit Leerzeichen äöü ß 日本語 (2)").toStdString());
  tof::synth::SynthSettings s;
  s.kind = tof::synth::SceneKind::ObjectMix;
  s.frames = 2;
  const std::string recording = (where / "Aufnahme é ñ").string();
  tof::synth::writeSyntheticRecording(s, recording);
  const std::string folder = (where / "Projekt à la carte").string();
  tof::project::Project made = tof::project::createProject(folder, "Küche", tof::project::classesFromNames({"background", "cup", "box"}));
  tof::project::addRecording(made, recording);
  const QString project = QString::fromStdString(folder);
  QVERIFY(open(project));
  QVERIFY(window_->imageView()->paintMode());
  QVERIFY2(window_->windowTitle().contains("Küche"), qPrintable(window_->windowTitle()));
  // Two classes painted, saved in the project's label folder on that path.
  window_->labelPanel()->chooseClassRow(0);
  tof::test::dragThrough(window_->imageView(), {QPoint(10, 10), QPoint(60, 12), QPoint(120, 10)});
  window_->labelPanel()->chooseClassRow(1);
  tof::test::dragThrough(window_->imageView(), {QPoint(10, 120), QPoint(60, 124), QPoint(120, 120)});
  const tof::project::Project p = tof::project::loadProject(folder);
  const std::string id = p.recordings.front().id;
  QTRY_VERIFY_WITH_TIMEOUT(tof::project::hasLabels(p, id, 0) && cv::countNonZero(tof::project::loadPaintedLabels(p, id, 0)) > 40,
      tof::test::scaledMs(10000));
  // Trained: the model is kept in models/ on that path, and exported beside it.
  QSignalSpy trained(window_, &MainWindow::trainingFinished);
  window_->train();
  QVERIFY2(trained.wait(tof::test::scaledMs(120000)), "training did not finish");
  QVERIFY(trained.front().front().toBool());
  const fs::path models = tof::forest::ModelHistory::modelsFolder(folder);
  QTRY_VERIFY_WITH_TIMEOUT(fs::is_directory(models) && !fs::is_empty(models), tof::test::scaledMs(10000));
  const QString exported = QString::fromStdString((where / "Modell ß.tofforest").string());
  QVERIFY2(window_->exportModel(exported), qPrintable(window_->lastError()));
  const tof::forest::PixelModel model = tof::forest::readPixelModel(exported.toStdString());
  QVERIFY(model.classes.size() >= 2);
  QVERIFY(fs::exists(exported.toStdString() + ".md"));
}

void ProjectFolderGuiTest::cleanupTestCase() {
  delete window_;
  window_ = nullptr;
}

QTEST_MAIN(ProjectFolderGuiTest)
#include "project_folder_gui_test.moc"
