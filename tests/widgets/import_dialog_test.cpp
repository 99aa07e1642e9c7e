// ImportDialog's states: nothing offered before a source is inspected; a source that cannot be
// read says why and offers no import; bad intrinsics are refused before anything is read; a
// readable folder is described, previewed and given a target beside it; Import writes the
// recording there (and refuses a folder that exists).
#include <QCheckBox>
#include <QDir>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QRegularExpression>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest/QtTest>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/io/recording.h"
#include "tests/widgets/widget_test_support.h"
#include "widgets/importing/import_dialog.h"
#include "tests/support/timeouts.h"

using tof::widgets::ImportDialog;

using tof::widgets::test::child;

namespace {


/// An image folder: depth/00000{0,1,2}.png, 64 x 48 16-bit millimetres (a slanted plane).
QString writeDepthFolder(const QString& folder) {
  QDir().mkpath(folder + "/depth");
  for (int f = 0; f < 3; ++f) {
    cv::Mat depth(48, 64, CV_16UC1);
    for (int y = 0; y < depth.rows; ++y)
      for (int x = 0; x < depth.cols; ++x) depth.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(800 + 5 * x + 2 * y + f);
    cv::imwrite(QString("%1/depth/%2.png").arg(folder).arg(f, 6, 10, QChar('0')).toStdString(), depth);
  }
  return folder;
}

}  // namespace

class ImportDialogTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void nothingIsOfferedBeforeASourceIsInspected() {
    ImportDialog d({}, false);
    QVERIFY(!d.hasPlan());
    QVERIFY(d.planText().isEmpty());
    QVERIFY(!child<QPushButton>(d, "importButton")->isEnabled());
    QVERIFY(!d.addToProject());  // no project open: not offered
    ImportDialog withProject("/tmp/project/recordings", true);
    withProject.show();
    QVERIFY(QTest::qWaitForWindowExposed(&withProject));
    QVERIFY(withProject.addToProject());  // offered, ticked
  }

  void anUnreadableSourceSaysWhyAndOffersNoImport() {
    QTemporaryDir dir;
    ImportDialog d({}, false);
    QSignalSpy inspected(&d, &ImportDialog::inspected);
    d.setSource(dir.filePath("nothing-here"));
    QVERIFY(inspected.wait(tof::test::scaledMs(10000)));
    QCOMPARE(inspected[0][0].toBool(), false);
    const QString report = child<QPlainTextEdit>(d, "importReport")->toPlainText();
    QVERIFY2(report.startsWith("Cannot import this:") && report.contains("nothing-here"), qPrintable(report));
    QVERIFY(!child<QPushButton>(d, "importButton")->isEnabled());
    QVERIFY(!d.hasPlan());
  }

  void intrinsicsThatAreNotFourNumbersAreRefusedAtOnce() {
    QTemporaryDir dir;
    ImportDialog d({}, false);
    QSignalSpy inspected(&d, &ImportDialog::inspected);
    child<QLineEdit>(d, "importIntrinsics")->setText("525, 525");
    d.setSource(writeDepthFolder(dir.filePath("src")));
    QCOMPARE(inspected.count(), 1);  // at once, nothing read
    QCOMPARE(inspected[0][0].toBool(), false);
    QVERIFY(child<QPlainTextEdit>(d, "importReport")->toPlainText().contains("four numbers"));
    QVERIFY(!child<QPushButton>(d, "importButton")->isEnabled());
  }

  void aReadableFolderIsDescribedPreviewedAndGivenATarget() {
    QTemporaryDir dir;
    ImportDialog d({}, false);
    QSignalSpy inspected(&d, &ImportDialog::inspected);
    child<QLineEdit>(d, "importIntrinsics")->setText("60,60,31.5,23.5");
    d.setSource(writeDepthFolder(dir.filePath("src")));
    QVERIFY(inspected.wait(tof::test::scaledMs(10000)));
    QCOMPARE(inspected[0][0].toBool(), true);
    QVERIFY(d.hasPlan());
    QVERIFY2(d.planText().contains(QRegularExpression("frames:\\s+3\\n")), qPrintable(d.planText()));
    QVERIFY(d.planText().contains("fx 60.00  fy 60.00  cx 31.50  cy 23.50"));  // the intrinsics given
    QVERIFY(d.planText().contains("100.0 % of the depth pixels valid"));
    QVERIFY(child<QPushButton>(d, "importButton")->isEnabled());
    QVERIFY(!child<QLabel>(d, "importDepthPreview")->pixmap().isNull());
    QCOMPARE(d.target(), dir.filePath("src-recording"));  // beside the source, no project
    // Inspecting again with nothing changed reads nothing again.
    d.inspect();
    QCOMPARE(inspected.count(), 1);
  }

  void importWritesTheRecordingAndRefusesAnExistingFolder() {
    QTemporaryDir dir;
    ImportDialog d({}, false);
    QSignalSpy inspected(&d, &ImportDialog::inspected);
    child<QLineEdit>(d, "importIntrinsics")->setText("60,60,31.5,23.5");
    d.setSource(writeDepthFolder(dir.filePath("src")));
    QVERIFY(inspected.wait(tof::test::scaledMs(10000)));
    QSignalSpy finished(&d, &ImportDialog::importFinished);
    d.setTarget(dir.filePath("src"));  // exists: refused before writing
    d.startImport();
    QCOMPARE(finished.count(), 0);
    QVERIFY(child<QPlainTextEdit>(d, "importReport")->toPlainText().contains("exists already"));
    d.setTarget(dir.filePath("imported"));
    child<QPushButton>(d, "importButton")->click();
    QVERIFY(finished.wait(tof::test::scaledMs(20000)));
    QCOMPARE(finished[0][0].toBool(), true);
    QCOMPARE(d.importedFolder(), dir.filePath("imported"));
    const tof::io::RecordingReader reader(dir.filePath("imported").toStdString());
    QCOMPARE(reader.frameCount(), 3);
    QCOMPARE(reader.rig().tof.width(), 64);
    QCOMPARE(reader.rig().tof.height(), 48);
    QCOMPARE(d.result(), static_cast<int>(QDialog::Accepted));
  }
};

QTEST_MAIN(ImportDialogTest)
#include "import_dialog_test.moc"
