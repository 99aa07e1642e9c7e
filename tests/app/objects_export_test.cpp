// The Objects workspace's exports (app/workbench/reactions/objects_export_reactions), under Xvfb:
// Export Object Crops writes, for a synthetic object-views recording made here (14 frames; no
// data file), exactly the files core's exportObjectCrops writes (one folder per class of the
// object model given through the reaction's model function, 'object' without one), each crop with
// a mask of its size; a cancelled export leaves no folder and no staging folder; Export Descriptor
// Table writes ARFF (its header: @relation, one numeric attribute per column, instance, fold,
// class last) and CSV byte-identical to core's table for the same views; bad input is named and
// writes nothing. The Tools menu lists the three entries after Export Tracks; Compare Object
// Classifiers opens its dialog (once), and its runs show in the main window's status bar.
#include <QAction>
#include <QDir>
#include <QMenu>
#include <QMenuBar>
#include <QProgressBar>
#include <QPushButton>
#include <QStatusBar>
#include <QRegularExpression>
#include <QSettings>
#include <QSignalSpy>
#include <QTranslator>
#include <QTemporaryDir>
#include <QtTest/QtTest>
#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>

#include "app/workbench/main_window.h"
#include "app/workbench/reactions/objects_export_reactions.h"
#include "tests/app/gui_test_support.h"
#include "app/workbench/workbench_state.h"
#include "core/io/recording.h"
#include "core/objects/descriptor_table.h"
#include "core/objects/labelled_views.h"
#include "core/objects/object_crops.h"
#include "core/objects/object_crossval.h"
#include "core/objects/object_model_file.h"
#include "core/serial/atomic_file.h"
#include "core/synth/generator.h"
#include "widgets/common/task_runner.h"
#include "widgets/common/task_scheduler.h"
#include "widgets/objects/classifier_comparison.h"
#include "tests/support/timeouts.h"

using namespace tof::workbench;
namespace ob = tof::objects;
namespace fs = std::filesystem;

namespace {

/// Every file under `root`, relative, sorted.
QStringList filesUnder(const QString& root) {
  QStringList out;
  if (!fs::exists(root.toStdString())) return out;
  for (const auto& e : fs::recursive_directory_iterator(root.toStdString()))
    if (e.is_regular_file()) out << QString::fromStdString(fs::relative(e.path(), root.toStdString()).generic_string());
  out.sort();
  return out;
}

/// Names in `parent` that start with `prefix` (staging folders left behind).
QStringList siblings(const QString& parent, const QString& prefix) {
  return QDir(parent).entryList({prefix + "*"}, QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot);
}

}  // namespace

class ObjectsExportTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase();
  void cropsOneFolderPerClassOfTheModel();
  void cropsWithoutAModelAndCancelled();
  void descriptorTableArffAndCsv();
  void toolsMenuListsTheEntries();
  void comparisonProgressInTheStatusBar();
  void comparisonInGerman();

 private:
  struct Context {
    explicit Context(const QString& recording) {
      state.recording = std::make_unique<tof::io::RecordingReader>(recording.toStdString());
    }
    WorkbenchState state;
    QWidget window;
    tof::widgets::TaskScheduler tasks;
    QStringList errors;
    ReactionContext ctx{state,   &window, &tasks, nullptr, nullptr, nullptr, [this](const QString&, const QString& m) { errors << m; },
                        [](const QString&, int) {}, nullptr};
    QAction action{"export"};
  };

  QTemporaryDir dir_;
  QString views_;
  std::shared_ptr<ob::ObjectModel> model_;
};

void ObjectsExportTest::initTestCase() {
  tof::test::usePrivateSettings();  // every function a process of its own, two at a time
  qApp->setProperty("tof_no_dialogs", true);
  QSettings("ToFWorkbench", "tofworkbench").remove("objects");  // segmentation settings an earlier session kept
  QVERIFY(dir_.isValid());
  // An object-views recording (14 frames, seed 4) and the k-NN learnt from its truth masks, made
  // once per run by the fixture test_recordings (tests/app/test_recordings.h).
  views_ = dir_.filePath("views");
  QVERIFY(tof::test::writeTestRecording("views-14-seed4", views_));
  model_ = std::make_shared<ob::ObjectModel>(ob::readObjectModel(tof::test::knnModelPathBeside(views_.toStdString())));
}

void ObjectsExportTest::cropsOneFolderPerClassOfTheModel() {
  Context c(views_);
  auto model = model_;
  ExportObjectCropsReaction r(&c.action, c.ctx, [model]() -> const ob::ObjectModel* { return model.get(); });
  QSignalSpy finished(&r, &Reaction::finished);
  const QString out = dir_.filePath("crops-model");
  QVERIFY(r.exportTo(out));
  QVERIFY(finished.wait(tof::test::scaledMs(120000)));
  QVERIFY2(finished.last().at(0).toBool(), qPrintable(finished.last().at(1).toString()));
  QVERIFY(finished.last().at(1).toString().contains(out));

  // The same files as core writes with the same model and settings.
  const QString core = dir_.filePath("crops-core");
  ob::CropsExportOptions o;
  o.classifier = &model_->classifier;
  const ob::CropsExportSummary sum = ob::exportObjectCrops(tof::io::RecordingReader(views_.toStdString()), core.toStdString(), o);
  const QStringList files = filesUnder(out);
  QCOMPARE(files, filesUnder(core));
  QCOMPARE(files.size(), 2 * sum.objects + 1);
  QStringList classes;
  for (const auto& n : model_->classifier.classes()) classes << QString::fromStdString(n);
  classes << "undecided";
  int crops = 0;
  for (const QString& f : files) {
    if (f == "crops.csv" || f.endsWith("_mask.png")) continue;
    const QString cls = f.section('/', 0, 0);
    QVERIFY2(classes.contains(cls), qPrintable(f));
    const cv::Mat crop = cv::imread(QDir(out).filePath(f).toStdString(), cv::IMREAD_UNCHANGED);
    const cv::Mat mask = cv::imread(QDir(out).filePath(f.chopped(4) + "_mask.png").toStdString(), cv::IMREAD_UNCHANGED);
    QVERIFY2(!crop.empty() && !mask.empty(), qPrintable(f));
    QCOMPARE(crop.size(), mask.size());
    QCOMPARE(crop.type(), CV_8UC3);
    QCOMPARE(mask.type(), CV_8UC1);
    ++crops;
  }
  QCOMPARE(crops, sum.objects);
  // A few of them beside the screenshots, for a person to look at.
  QDir shots(QStringLiteral(TOF_SCREENSHOT_DIR "/object_crops"));
  shots.removeRecursively();
  QDir().mkpath(shots.path());
  for (int i = 0; i < std::min<int>(8, static_cast<int>(files.size())); ++i)
    QFile::copy(QDir(out).filePath(files[i]), shots.filePath(QString(files[i]).replace('/', '_')));
  QVERIFY(sum.perClass.size() >= 5);  // 14 frames of 7 categories, named by the k-NN
  QVERIFY(c.errors.isEmpty());
}

void ObjectsExportTest::cropsWithoutAModelAndCancelled() {
  Context c(views_);
  ExportObjectCropsReaction r(&c.action, c.ctx);  // no model function: one folder 'object'
  QSignalSpy finished(&r, &Reaction::finished);
  const QString out = dir_.filePath("crops-plain");
  QVERIFY(r.exportTo(out));
  QVERIFY(finished.wait(tof::test::scaledMs(120000)));
  QVERIFY(finished.last().at(0).toBool());
  for (const QString& f : filesUnder(out)) QVERIFY2(f == "crops.csv" || f.startsWith("object/"), qPrintable(f));
  QVERIFY(filesUnder(out).size() > 1);

  // Into a folder that has files: refused, nothing of it touched.
  QVERIFY(r.exportTo(out));
  QVERIFY(finished.wait(tof::test::scaledMs(30000)));
  QCOMPARE(finished.last().at(0).toBool(), false);
  QVERIFY2(finished.last().at(1).toString().contains("not empty"), qPrintable(finished.last().at(1).toString()));

  // Cancelled right after it starts: no folder, no staging folder beside it.
  const QString cancelled = dir_.filePath("crops-cancelled");
  QVERIFY(r.exportTo(cancelled));
  QVERIFY2(!r.exportTo(dir_.filePath("crops-second")), "one export at a time");
  c.tasks.cancel(tof::widgets::TaskScheduler::Lane::Foreground);
  QVERIFY(finished.wait(tof::test::scaledMs(60000)));
  QCOMPARE(finished.last().at(0).toBool(), false);
  QVERIFY(!QFileInfo::exists(cancelled));
  QVERIFY(!QFileInfo::exists(dir_.filePath("crops-second")));
  QCOMPARE(siblings(dir_.path(), "crops-cancelled"), QStringList());
}

void ObjectsExportTest::descriptorTableArffAndCsv() {
  Context c(views_);
  ExportDescriptorTableReaction r(&c.action, c.ctx);
  QSignalSpy finished(&r, &Reaction::finished);
  const QString arff = dir_.filePath("table.arff"), csv = dir_.filePath("table.csv");
  QVERIFY(r.exportTo(views_, arff));
  QVERIFY(finished.wait(tof::test::scaledMs(120000)));
  QVERIFY2(finished.last().at(0).toBool(), qPrintable(finished.last().at(1).toString()));
  QVERIFY(r.exportTo(views_, csv));
  QVERIFY(finished.wait(tof::test::scaledMs(120000)));
  QVERIFY(finished.last().at(0).toBool());

  // Core's tables for the same views (every kind, default settings, 10 folds by instance).
  const auto labelled = ob::loadLabelledViews(views_.toStdString(), {});
  const ob::ObjectDatabase db = ob::describeObjects(labelled, ob::allDescriptorKinds(), {}, nullptr, 1);
  const ob::FoldPlan plan = ob::assignFolds(db, 10, ob::FoldGrouping::Instance, 1);
  const std::string arffText = tof::serial::readFileBytes(arff.toStdString());
  QCOMPARE(arffText, ob::descriptorTableArff(db, plan.foldOf));
  QCOMPARE(tof::serial::readFileBytes(csv.toStdString()), ob::descriptorTableCsv(db, plan.foldOf));
  // The ARFF header: relation, one numeric attribute per descriptor column, then instance, fold
  // and the class, last.
  QVERIFY(QString::fromStdString(arffText).contains(QRegularExpression("^@relation .?tofworkbench-objects.?$", QRegularExpression::MultilineOption)));
  const QStringList lines = QString::fromStdString(arffText).split('\n');
  int numeric = 0;
  QString lastAttribute;
  for (const QString& l : lines)
    if (l.startsWith("@attribute")) {
      if (l.endsWith(" numeric") && !l.startsWith("@attribute fold")) ++numeric;
      lastAttribute = l;
    }
  QCOMPARE(numeric, static_cast<int>(db.columnNames().size()));
  QVERIFY2(lastAttribute.startsWith("@attribute class {"), qPrintable(lastAttribute));
  QVERIFY(QString::fromStdString(arffText).contains("@attribute 'hod_0' numeric"));
  QVERIFY(QString::fromStdString(arffText).contains("@data"));
  QVERIFY(finished.last().at(1).toString().contains("14"));

  // A table that is neither .arff nor .csv, views that are not there: named, nothing written.
  const QString txt = dir_.filePath("table.txt");
  QVERIFY(!r.exportTo(views_, txt));
  QVERIFY(c.errors.last().contains(txt));
  QVERIFY(!QFileInfo::exists(txt));
  const QString missing = dir_.filePath("no-views");
  QVERIFY(!r.exportTo(missing, dir_.filePath("t2.csv")));
  QVERIFY(c.errors.last().contains(missing));
  QVERIFY(!QFileInfo::exists(dir_.filePath("t2.csv")));
  // A folder that is no labelled views: the job fails, naming it, and writes nothing.
  const QString notViews = dir_.filePath("empty-folder");
  QDir().mkpath(notViews);
  QVERIFY(r.exportTo(notViews, dir_.filePath("t3.csv")));
  QVERIFY(finished.wait(tof::test::scaledMs(30000)));
  QCOMPARE(finished.last().at(0).toBool(), false);
  QVERIFY2(finished.last().at(1).toString().contains(notViews), qPrintable(finished.last().at(1).toString()));
  QVERIFY(!QFileInfo::exists(dir_.filePath("t3.csv")));
}

void ObjectsExportTest::toolsMenuListsTheEntries() {
  MainWindow w;
  QMenu* tools = nullptr;
  for (QAction* a : w.menuBar()->actions())
    if (a->menu() && a->text().remove('&') == "Tools") tools = a->menu();
  QVERIFY(tools);
  QStringList texts;
  for (QAction* a : tools->actions()) texts << a->text().remove('&');
  const int tracks = texts.indexOf("Export Tracks...");
  QVERIFY2(tracks >= 0, qPrintable(texts.join(", ")));
  QCOMPARE(texts.mid(tracks + 1, 3), (QStringList{"Compare Object Classifiers...", "Export Object Crops...", "Export Descriptor Table..."}));
  QCOMPARE(w.findChildren<ExportObjectCropsReaction*>().size(), 1);
  QVERIFY2(!w.findChildren<ExportObjectCropsReaction*>().first()->action()->isEnabled(), "no recording open");
  auto compare = w.findChildren<CompareObjectClassifiersReaction*>();
  QCOMPARE(compare.size(), 1);
  // The menu entry opens the comparison dialog, once.
  compare.first()->action()->trigger();
  auto* dialog = compare.first()->dialog();
  QVERIFY(dialog);
  QVERIFY(dialog->isVisible());
  compare.first()->action()->trigger();
  QCOMPARE(compare.first()->dialog(), dialog);
  QCOMPARE(w.findChildren<tof::widgets::ClassifierComparison*>().size(), 1);
}

void ObjectsExportTest::comparisonProgressInTheStatusBar() {
  // Run, then the dialog closed: the main window's status bar shows the run's progress and its
  // steps; a click on its bar brings the dialog back; the result is said when it ends.
  MainWindow w;
  w.resize(1400, 860);
  w.show();
  QVERIFY(QTest::qWaitForWindowExposed(&w));
  auto* compare = w.findChildren<CompareObjectClassifiersReaction*>().first();
  compare->action()->trigger();
  auto* dialog = compare->dialog();
  dialog->setSource(views_);
  dialog->setFolds(4);
  dialog->setCheckedSets({"HOD", "3D", "SH"});
  auto* bar = w.statusBar()->findChild<QProgressBar*>("comparisonStatusProgress");
  QVERIFY(bar);
  QVERIFY(!bar->isVisible());
  QSignalSpy progress(dialog->runner(), &tof::widgets::TaskRunner::progress);
  QSignalSpy finished(dialog, &tof::widgets::ClassifierComparison::finished);
  QTest::mouseClick(dialog->findChild<QPushButton*>("comparisonRun"), Qt::LeftButton);
  QVERIFY(dialog->isRunning());
  dialog->close();
  QVERIFY(!dialog->isVisible());
  QVERIFY(bar->isVisible());
  QVERIFY2(bar->format().startsWith("Comparing object classifiers"), qPrintable(bar->format()));
  QVERIFY(progress.wait(tof::test::scaledMs(60000)) || !finished.isEmpty());
  if (finished.isEmpty()) {
    // A step under way: the status bar says which, the bar how far.
    QTRY_VERIFY_WITH_TIMEOUT(w.statusBar()->currentMessage().startsWith("Compare Object Classifiers: ") || !finished.isEmpty(),
        tof::test::scaledMs(5000));
    qInfo("%s (%d of %d)", qPrintable(w.statusBar()->currentMessage()), bar->value(), bar->maximum());
    QDir().mkpath(QStringLiteral(TOF_SCREENSHOT_DIR));
    w.grab().save(QStringLiteral(TOF_SCREENSHOT_DIR "/classifier_comparison_status_bar.png"));
    QTest::mouseClick(bar, Qt::LeftButton);
    QVERIFY(dialog->isVisible());
  }
  if (finished.isEmpty()) QVERIFY(finished.wait(tof::test::scaledMs(120000)));
  QVERIFY(finished.last().at(0).toBool());
  QTRY_VERIFY(!bar->isVisible());
  QVERIFY2(w.statusBar()->currentMessage().startsWith("Classifiers compared: "), qPrintable(w.statusBar()->currentMessage()));
  QCOMPARE(w.statusBar()->currentMessage(), "Classifiers compared: " + dialog->statusText().section('\n', 0, 0));
  // Stopped: said so, and the bar goes.
  QTest::mouseClick(dialog->findChild<QPushButton*>("comparisonRun"), Qt::LeftButton);
  QVERIFY(dialog->isRunning());
  QVERIFY(bar->isVisible());
  dialog->cancel();
  QVERIFY(finished.wait(tof::test::scaledMs(60000)));
  QCOMPARE(finished.last().at(0).toBool(), false);
  QTRY_VERIFY(!bar->isVisible());
  QVERIFY2(w.statusBar()->currentMessage().startsWith("Compare Object Classifiers stopped"), qPrintable(w.statusBar()->currentMessage()));
}

void ObjectsExportTest::comparisonInGerman() {
  // The comparison dialog in German (the workbench's translation), for a person to look at:
  // screenshots/classifier_comparison_de.png.
  QTranslator de;
  QVERIFY(de.load(QLocale(QLocale::German), "tofworkbench", "_", ":/i18n"));
  qApp->installTranslator(&de);
  {
    tof::widgets::ClassifierComparison w;
    w.resize(1280, 760);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QCOMPARE(w.windowTitle(), QString::fromUtf8("Objektklassifikatoren vergleichen"));
    w.setSource(views_);
    w.setFolds(4);
    w.setCheckedSets({"HOD", "3D", "SH"});
    QSignalSpy finished(&w, &tof::widgets::ClassifierComparison::finished);
    QVERIFY(w.run());
    QVERIFY(finished.wait(tof::test::scaledMs(120000)));
    QVERIFY(finished.last().at(0).toBool());
    w.showCell(2, 0);
    QCoreApplication::processEvents();  // the cell's chart laid out for the screenshot (a person looks at it)
    QDir().mkpath(QStringLiteral(TOF_SCREENSHOT_DIR));
    w.grab().save(QStringLiteral(TOF_SCREENSHOT_DIR "/classifier_comparison_de.png"));
  }
  qApp->removeTranslator(&de);
}

QTEST_MAIN(ObjectsExportTest)
#include "objects_export_test.moc"
