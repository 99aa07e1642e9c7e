// Help > About and Help > User Guide under Xvfb: the About box opened through its action names
// the version, the build commit and the Qt version (run-time and built with) and every library;
// the guide's index is found in the source tree of a build that is not installed; core's most
// common errors, thrown by core itself, reach the GUI in German with their paths kept.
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

#include "app/workbench/reactions/help_reactions.h"
#include "app/workbench/workbench_state.h"
#include "core/error/errors.h"
#include "core/io/recording.h"
#include "core/serial/atomic_file.h"
#include "tof_build_info.h"
#include "widgets/common/core_error_text.h"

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
      tof::RecordingReader reader(missing);
    } catch (const tof::Error& e) {
      text = coreErrorText(e);
    }
    QCOMPARE(text, QString::fromStdString(missing) + ": Aufnahmeordner nicht gefunden");
    text.clear();
    const std::string unwritable = (dir.path() + "/no-such-folder/model.json").toStdString();
    try {
      tof::writeFileAtomic(unwritable, std::string("{}"));
    } catch (const tof::Error& e) {
      text = coreErrorText(e);
    }
    QVERIFY2(text.startsWith(QString::fromStdString(unwritable) + ": Datei kann nicht angelegt werden: "), qPrintable(text));
    QCoreApplication::removeTranslator(&de);
  }
};

QTEST_MAIN(HelpReactionsTest)
#include "help_reactions_test.moc"
