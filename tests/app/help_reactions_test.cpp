// Help > About and Help > User Guide under Xvfb: the About box opened through its action names
// the version, the build commit and the Qt version (run-time and built with) and every library;
// the guide's index is found in the source tree of a build that is not installed; core's most
// common errors, thrown by core itself, reach the GUI in German with their paths kept; so do
// core's descriptive texts (tof::Text: an import plan, a board not found), with no English left.
#include <QAction>
#include <QDir>
#include <QApplication>
#include <QFileInfo>
#include <QMessageBox>
#include <QTemporaryDir>
#include <QTimer>
#include <QTranslator>
#include <QWidget>
#include <QtTest/QtTest>
#include <opencv2/core.hpp>

#include "app/workbench/reactions/help_reactions.h"
#include "app/workbench/workbench_state.h"
#include "core/calib/checkerboard.h"
#include "core/error/errors.h"
#include "core/importers/import_plan.h"
#include "core/io/recording.h"
#include "core/serial/atomic_file.h"
#include "tof_build_info.h"
#include "widgets/common/core_error_text.h"
#include "widgets/importing/import_dialog.h"
#include "tests/support/timeouts.h"

namespace {

/// Every template in `t` (nested ones too) that the German catalogue leaves in English; a
/// template of placeholders and punctuation only ("%1 (%2)") needs no translation.
void untranslated(const tof::Text& t, QStringList& out) {
  if (t.literal) return;
  const QString english = QString::fromStdString(t.id);
  if (english.contains(QRegularExpression("[A-Za-z]{2}")) &&
      QCoreApplication::translate("tof::CoreTexts", t.id.c_str()) == english)
    out << english;
  for (const auto& a : t.args) untranslated(a, out);
}

}  // namespace

using tof::widgets::coreErrorText;
using tof::workbench::AboutReaction;
using tof::workbench::ReactionContext;
using tof::workbench::UserGuideReaction;
using tof::workbench::WorkbenchState;

class HelpReactionsTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void aboutNamesVersionAndLibraries() {
    WorkbenchState state;
    QWidget window;
    QStringList errors;
    ReactionContext ctx{state, &window, nullptr, nullptr, nullptr, nullptr,
                        [&](const QString&, const QString& m) { errors << m; }, [](const QString&, int) {}};
    QAction action("About", &window);
    new AboutReaction(&action, ctx);
    // The box is modal: read and close it from inside its event loop.
    QString shown;
    QDir().mkpath(TOF_SCREENSHOT_DIR);
    QTimer::singleShot(0, [&] {
      for (QWidget* w : QApplication::topLevelWidgets())
        if (auto* box = qobject_cast<QMessageBox*>(w)) {
          shown = box->text();
          box->grab().save(QString(TOF_SCREENSHOT_DIR) + "/about_box.png");  // to look at
          box->accept();
        }
    });
    action.trigger();
    QVERIFY2(!shown.isEmpty(), "no About box");
    QVERIFY(shown.contains(TOF_VERSION));
    QVERIFY(shown.contains(TOF_BUILD_COMMIT));
    QVERIFY2(shown.contains(QString("Licence: %1").arg(TOF_LICENSE)), "the project's own licence");
    QVERIFY(shown.contains(qVersion()));
    QVERIFY(shown.contains(QT_VERSION_STR));
    for (const char* lib : {"VTK", "PCL", "OpenCV", "Eigen", "oneTBB", "LGPL-3.0", "BSD-3-Clause", "Apache-2.0", "MPL-2.0"})
      QVERIFY2(shown.contains(lib), lib);
    QVERIFY(shown.contains(QRegularExpression("VTK</td><td>9\\.\\d+")));
    QVERIFY(errors.isEmpty());
  }

  void userGuideIsFound() {
    const QString index = UserGuideReaction::guideIndex();
    QVERIFY2(!index.isEmpty(), "docs/guide/README.md not found");
    qInfo().noquote() << "the guide:" << index;
    QVERIFY(index.endsWith("guide/README.md"));
    QVERIFY(QFileInfo(index).size() > 0);
  }

  // The table's mechanics, with a translator of its own: the fixed part is looked up, the
  // variable parts kept in place (and a "%2" in a path is not taken for a placeholder).
  void coreErrorTemplatesKeepTheVariableParts() {
    struct Upper : QTranslator {
      bool isEmpty() const override { return false; }
      QString translate(const char* context, const char* source, const char*, int) const override {
        return QByteArray(context) == "tof::CoreErrors" ? QString::fromUtf8(source).toUpper() : QString();
      }
    } upper;
    QCoreApplication::installTranslator(&upper);
    QCOMPARE(coreErrorText(std::string("/a/b%2: cannot create folder: Permission denied")),
             QString("/a/b%2: CANNOT CREATE FOLDER: Permission denied"));
    QCOMPARE(coreErrorText(std::string("/x/project.json: written by a newer ToF Workbench (tof.project version 9; this build reads up to 2)")),
             QString("/x/project.json: WRITTEN BY A NEWER TOF WORKBENCH (tof.project VERSION 9; THIS BUILD READS UP TO 2)"));
    QCOMPARE(coreErrorText(std::string("/x: file not found")), QString("/x: FILE NOT FOUND"));
    // Not core's template at the end of a "where: ": left alone.
    QCOMPARE(coreErrorText(std::string("/x: the list file not found")), QString("/x: the list file not found"));
    QCOMPARE(coreErrorText(std::string("something else entirely")), QString("something else entirely"));
    QCoreApplication::removeTranslator(&upper);
  }

  // The real German catalogue on errors core throws itself: a missing recording folder (file not
  // found) and a file that cannot be written.
  void coreErrorsInGerman() {
    QTranslator de;
    QVERIFY(de.load(":/i18n/tofworkbench_de.qm"));
    QCoreApplication::installTranslator(&de);
    QTemporaryDir dir;
    const std::string missing = (dir.path() + "/no-such-recording").toStdString();
    QString text;
    try {
      tof::io::RecordingReader reader(missing);
    } catch (const tof::Error& e) {
      text = coreErrorText(e);
    }
    QCOMPARE(text, QString::fromStdString(missing) + ": Aufnahmeordner nicht gefunden");
    text.clear();
    const std::string unwritable = (dir.path() + "/no-such-folder/model.json").toStdString();
    try {
      tof::serial::writeFileAtomic(unwritable, std::string("{}"));
    } catch (const tof::Error& e) {
      text = coreErrorText(e);
    }
    QVERIFY2(text.startsWith(QString::fromStdString(unwritable) + ": Datei kann nicht angelegt werden: "), qPrintable(text));
    QCoreApplication::removeTranslator(&de);
  }

  // A text with nested templates and data: the templates translated, the data as it came (a
  // "%2" in a path is not a placeholder); in English, str().
  void coreTextsNestAndKeepTheirData() {
    const tof::Text t("%1; otherwise %2 saw no board",
                      {tof::Text("no usable %1 board: %2", {tof::Text::verbatim("9x6"), tof::Text::verbatim("a%2b")}),
                       tof::Text("OpenCV's classic detector at %1", {tof::Text::verbatim("1x")})});
    QCOMPARE(t.str(), std::string("no usable 9x6 board: a%2b; otherwise OpenCV's classic detector at 1x saw no board"));
    QCOMPARE(tof::widgets::coreText(t), QString::fromStdString(t.str()));  // no translator: English
    QTranslator de;
    QVERIFY(de.load(":/i18n/tofworkbench_de.qm"));
    QCoreApplication::installTranslator(&de);
    QCOMPARE(tof::widgets::coreText(t),
             QString("kein brauchbares 9x6-Brett: a%2b; sonst sahen OpenCVs klassischer Detektor bei 1x kein Brett"));
    // A board not found in a blank image, as core says it.
    const tof::calib::BoardDetection d = tof::calib::detectCheckerboard(cv::Mat(120, 160, CV_8UC1, cv::Scalar(128)), {9, 6, 0.04});
    QVERIFY(!d.found);
    QCOMPARE(d.failureText.str(), d.failure);
    QStringList english;
    untranslated(d.failureText, english);
    QVERIFY2(english.isEmpty(), qPrintable(english.join(" | ")));
    const QString german = tof::widgets::coreText(d.failureText);
    qInfo().noquote() << "no board, in German:" << german;
    QVERIFY2(german.startsWith("kein 9x6-Brett gefunden"), qPrintable(german));
    QCoreApplication::removeTranslator(&de);
  }

  // The import dialog's plan of a real recording (University of Washington RGB-D Scenes,
  // table_1) in German: its labels, the intrinsics' source and the notes; no English template
  // left. The dialog is saved to look at (screenshots/import_dialog_de.png).
  void importPlanInGerman() {
    const QString source = QStringLiteral(TOF_SOURCE_DIR "/../shared/data/washington_rgbd_samples/rgbd-scenes/table/table_1");
    if (!QFileInfo::exists(source)) QSKIP("needs ../shared/data/washington_rgbd_samples/rgbd-scenes/table/table_1");
    QTranslator de;
    QVERIFY(de.load(":/i18n/tofworkbench_de.qm"));
    QCoreApplication::installTranslator(&de);
    const tof::importers::ImportPlan plan = tof::importers::planImport(source.toStdString());
    QStringList english;
    auto check = [&](const tof::importers::ImportPlan& p) {
      QCOMPARE(p.intrinsicsFrom.str(), p.intrinsicsSource);
      untranslated(tof::Text(p.formatDescription), english);
      untranslated(p.intrinsicsFrom, english);
      QCOMPARE(p.noteTexts.size(), p.notes.size());
      for (size_t i = 0; i < p.notes.size(); ++i) {
        QCOMPARE(p.noteTexts[i].str(), p.notes[i]);
        untranslated(p.noteTexts[i], english);
      }
    };
    check(plan);
    // The Azure Kinect recording too (the guide's import picture), when it is there.
    const QString mkv = QStringLiteral(TOF_SOURCE_DIR "/../shared/data/azure_kinect_pyk4a/recording.mkv");
    if (QFileInfo::exists(mkv)) check(tof::importers::planImport(mkv.toStdString()));
    QVERIFY2(english.isEmpty(), qPrintable(english.join(" | ")));

    tof::widgets::ImportDialog dialog({}, false);
    dialog.resize(1100, 560);
    dialog.show();
    QVERIFY(QTest::qWaitForWindowExposed(&dialog));
    dialog.setSource(source);
    QTRY_VERIFY_WITH_TIMEOUT(dialog.hasPlan(), tof::test::scaledMs(20000));
    const QString text = dialog.planText();
    qInfo().noquote() << "the plan, in German:\n" << text;
    for (const char* want : {"Format:", "Quelle:", "Bilder:      125", "Tiefe:       640x480, Millimeter",
                             "RGB-D-Datensatz der University of Washington", "Farbe:       640x480, fx 570.30, auf die Tiefe registriert",
                             "Hinweis:     die Dateinamen enthalten keine Zeitstempel"})
      QVERIFY2(text.contains(QString::fromUtf8(want)), want);
    for (const char* label : {"format:", "frames:", "depth:", "intrinsics:", "colour:", "note:", "registered to depth"})
      QVERIFY2(!text.contains(QString(label)), label);
    QCoreApplication::processEvents();  // the plan's text laid out for the screenshot (a person looks at it)
    QDir().mkpath(TOF_SCREENSHOT_DIR);
    QVERIFY(dialog.grab().save(QString(TOF_SCREENSHOT_DIR) + "/import_dialog_de.png"));
    QCoreApplication::removeTranslator(&de);
  }
};

QTEST_MAIN(HelpReactionsTest)
#include "help_reactions_test.moc"
