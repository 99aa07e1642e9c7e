// LabelPanel: the class rows (numbered as keys 1-9 pick them, ticks hide a class), the tools and
// the brush size the [ and ] keys step (the keys themselves are the workbench's, in
// app/workbench/controllers/labelling_controller.cpp: they call setBrushRadius(brushRadius() +- 1)),
// and the feature and forest settings read back from the panel's controls.
#include <QAbstractButton>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QListWidget>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QtTest/QtTest>

#include "core/labels/seed_classes.h"
#include "tests/widgets/widget_test_support.h"
#include "widgets/labelling/label_panel.h"

using tof::widgets::LabelPanel;
using tof::widgets::LabelTool;

using tof::widgets::test::child;

class LabelPanelTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void classRowsAreNumberedAndChosenByRow() {
    LabelPanel p;
    p.setClasses(tof::labels::seedClasses());
    auto* list = child<QListWidget>(p, "classList");
    QCOMPARE(list->count(), 8);
    QCOMPARE(list->item(0)->text(), QString("1  background"));
    QCOMPARE(list->item(6)->text(), QString("7  puncher"));
    QCOMPARE(p.currentClass(), std::uint16_t{1});  // the first row is chosen
    QSignalSpy display(&p, &LabelPanel::displayChanged);
    p.chooseClassRow(2);
    QCOMPARE(p.currentClass(), std::uint16_t{3});  // apple
    QCOMPARE(display.count(), 1);  // the class probability map follows the chosen class
    p.chooseClassRow(42);  // no such row: nothing changes
    QCOMPARE(p.currentClass(), std::uint16_t{3});
    // A new table keeps the chosen class where it still exists.
    tof::labels::ClassTable fewer = tof::labels::seedClasses(3);
    p.setClasses(fewer);
    QCOMPARE(list->count(), 4);
    QCOMPARE(p.currentClass(), std::uint16_t{3});
    p.setClasses(tof::labels::ClassTable{});
    QCOMPARE(p.currentClass(), std::uint16_t{0});
  }

  void untickingAClassHidesIt() {
    LabelPanel p;
    p.setClasses(tof::labels::seedClasses());
    auto* list = child<QListWidget>(p, "classList");
    QSignalSpy display(&p, &LabelPanel::displayChanged);
    list->item(1)->setCheckState(Qt::Unchecked);
    QCOMPARE(p.hiddenClasses(), (std::set<std::uint16_t>{2}));
    QCOMPARE(display.count(), 1);
    p.setClasses(tof::labels::seedClasses());  // rebuilt: still hidden, and no change announced
    QCOMPARE(list->item(1)->checkState(), Qt::Unchecked);
    QCOMPARE(display.count(), 1);
    p.setClassVisible(2, true);
    QVERIFY(p.hiddenClasses().empty());
    QCOMPARE(display.count(), 2);
  }

  void upAndDownAskToMoveTheChosenClass() {
    LabelPanel p;
    p.setClasses(tof::labels::seedClasses());
    QSignalSpy moved(&p, &LabelPanel::moveClassRequested);
    p.chooseClassRow(2);
    child<QPushButton>(p, "classUp")->click();
    QCOMPARE(moved.count(), 1);
    QCOMPARE(moved[0][0].value<std::uint16_t>(), std::uint16_t{3});
    QCOMPARE(moved[0][1].toInt(), 1);
    p.chooseClassRow(0);
    child<QPushButton>(p, "classUp")->click();  // the first row goes no higher
    p.chooseClassRow(7);
    child<QPushButton>(p, "classDown")->click();  // nor the last lower
    QCOMPARE(moved.count(), 1);
  }

  void toolButtonsChooseTheTool() {
    LabelPanel p;
    QCOMPARE(p.tool(), LabelTool::Brush);
    QSignalSpy changed(&p, &LabelPanel::toolChanged);
    child<QAbstractButton>(p, "eraserTool")->click();
    QCOMPARE(p.tool(), LabelTool::Eraser);
    child<QAbstractButton>(p, "fillTool")->click();
    QCOMPARE(p.tool(), LabelTool::Fill);
    child<QAbstractButton>(p, "polygonTool")->click();
    QCOMPARE(p.tool(), LabelTool::Polygon);
    QCOMPARE(changed.count(), 3);
    child<QDoubleSpinBox>(p, "fillTolerance")->setValue(25);
    QCOMPARE(p.fillToleranceM(), 0.025);
  }

  void brushSizeStepsWithinItsRangeInPixelsAndCentimetres() {
    LabelPanel p;
    QSignalSpy changed(&p, &LabelPanel::toolChanged);
    QCOMPARE(p.brushRadius(), 2);
    // What [ and ] do: one step down or up, never below 0 px or above 40 px.
    p.setBrushRadius(p.brushRadius() + 1);
    QCOMPARE(p.brushRadius(), 3);
    QCOMPARE(changed.count(), 1);
    for (int i = 0; i < 10; ++i) p.setBrushRadius(p.brushRadius() - 1);
    QCOMPARE(p.brushRadius(), 0);
    p.setBrushRadius(100);
    QCOMPARE(p.brushRadius(), 40);
    QCOMPARE(p.brushRadiusMetres(), 0.0);  // pixels
    // Centimetres on the surface: 1..50, starting at 3 cm.
    child<QComboBox>(p, "brushUnit")->setCurrentIndex(1);
    QCOMPARE(p.brushRadius(), 3);
    QCOMPARE(p.brushRadiusMetres(), 0.03);
    p.setBrushRadius(0);
    QCOMPARE(p.brushRadius(), 1);
    p.setBrushRadius(p.brushRadius() + 1);
    QCOMPARE(p.brushRadiusMetres(), 0.02);
  }

  void brushIsSuggestedForTheSensorUntilTheUserChoosesOne() {
    LabelPanel p;
    QSignalSpy changed(&p, &LabelPanel::toolChanged);
    p.suggestBrushFor(176, 144);
    QCOMPARE(p.brushRadius(), 2);
    p.suggestBrushFor(640, 480);
    QCOMPARE(p.brushRadius(), 7);
    p.suggestBrushFor(1280, 720);
    QCOMPARE(p.brushRadius(), 10);
    QCOMPARE(changed.count(), 3);
    child<QSpinBox>(p, "brushRadius")->setValue(4);  // the user's size
    p.suggestBrushFor(640, 480);
    QCOMPARE(p.brushRadius(), 4);
  }

  void forestSettingsComeFromTheControls() {
    LabelPanel p;
    const tof::forest::ForestSettings defaults;
    const tof::forest::ForestSettings shown = p.forestSettings();
    QCOMPARE(shown.trees, defaults.trees);
    QCOMPARE(shown.maxDepth, defaults.maxDepth);
    QCOMPARE(shown.sampleFraction, defaults.sampleFraction);
    QCOMPARE(shown.candidateFeatures, defaults.candidateFeatures);
    QCOMPARE(shown.thresholds, defaults.thresholds);
    QCOMPARE(shown.thresholdSearch, defaults.thresholdSearch);
    child<QSpinBox>(p, "forestTrees")->setValue(7);
    child<QSpinBox>(p, "forestDepth")->setValue(12);
    child<QDoubleSpinBox>(p, "forestFraction")->setValue(0.5);
    child<QSpinBox>(p, "forestCandidates")->setValue(100);
    child<QSpinBox>(p, "forestThresholds")->setValue(3);
    child<QSpinBox>(p, "forestBins")->setValue(32);
    child<QSpinBox>(p, "forestMinLeaf")->setValue(4);
    auto* search = child<QComboBox>(p, "forestThresholdSearch");
    QVERIFY(child<QSpinBox>(p, "forestThresholds")->isVisibleTo(&p));
    QVERIFY(!child<QSpinBox>(p, "forestBins")->isVisibleTo(&p));
    search->setCurrentIndex(1);
    QVERIFY(!child<QSpinBox>(p, "forestThresholds")->isVisibleTo(&p));  // histogram: bins instead
    QVERIFY(child<QSpinBox>(p, "forestBins")->isVisibleTo(&p));
    const tof::forest::ForestSettings f = p.forestSettings();
    QCOMPARE(f.trees, 7);
    QCOMPARE(f.maxDepth, 12);
    QCOMPARE(f.sampleFraction, 0.5);
    QCOMPARE(f.candidateFeatures, 100);
    QCOMPARE(f.thresholds, 3);
    QCOMPARE(f.thresholdSearch, tof::forest::ThresholdSearch::Histogram);
    QCOMPARE(f.histogramBins, 32);
    QCOMPARE(f.minSamplesLeaf, 4);
    f.validate();
  }

  void featureSpecIsThePresetWithThePanelsPoolSubsamplingAndLargeFrames() {
    LabelPanel p;
    child<QComboBox>(p, "featurePreset")->setCurrentText("texture-0.1");
    child<QSpinBox>(p, "forestPool")->setValue(500);
    child<QSpinBox>(p, "forestSubsampling")->setValue(3);
    const tof::features::FeatureSpec preset = tof::features::presetSpec("texture-0.1");
    tof::features::FeatureSpec s = p.featureSpec();
    QCOMPARE(s.describe(), preset.describe());
    QCOMPARE(s.poolSize, 500);
    QCOMPARE(s.subsampling, 3);
    QVERIFY(s.largeFrames == preset.largeFrames);  // "fast", the preset's own
    child<QComboBox>(p, "forestLargeFrames")->setCurrentIndex(1);  // exact
    QVERIFY(p.featureSpec().largeFrames == tof::features::largeFramesFromParts("off"));
    const auto surfaceOnly = tof::features::largeFramesFromParts("surface");
    p.setLargeFrames(surfaceOnly);
    QVERIFY(p.featureSpec().largeFrames == surfaceOnly);
  }

  void trainAndLiveAreAskedFor() {
    LabelPanel p;
    QSignalSpy train(&p, &LabelPanel::trainRequested);
    QSignalSpy live(&p, &LabelPanel::liveToggled);
    child<QPushButton>(p, "trainButton")->click();
    QCOMPARE(train.count(), 1);
    child<QCheckBox>(p, "liveTraining")->click();
    QCOMPARE(live.count(), 1);
    QCOMPARE(live[0][0].toBool(), true);
    QVERIFY(p.liveTraining());
    p.setTraining(true);
    QCOMPARE(child<QPushButton>(p, "trainButton")->text(), QString("Training..."));
    QVERIFY(p.isTraining());
  }

  void withoutAProjectPaintingIsOffAndAProjectIsOffered() {
    LabelPanel p;
    p.setClasses(tof::labels::seedClasses());
    p.setEnabledForPainting(false, "Open a project to paint", true, true);
    auto* create = child<QPushButton>(p, "createProjectForRecording");
    QVERIFY(create->isVisibleTo(&p));
    QVERIFY(create->isEnabled());
    QVERIFY(!child<QSpinBox>(p, "brushRadius")->isEnabled());
    QVERIFY(!child<QPushButton>(p, "trainButton")->isEnabled());
    QVERIFY(child<QListWidget>(p, "classList")->isEnabled());  // classes stay editable
    QVERIFY(child<QPushButton>(p, "addClass")->isEnabled());
    QSignalSpy requested(&p, &LabelPanel::createProjectRequested);
    create->click();
    QCOMPARE(requested.count(), 1);
    p.setEnabledForPainting(true, {});
    QVERIFY(!create->isVisibleTo(&p));
    QVERIFY(child<QSpinBox>(p, "brushRadius")->isEnabled());
  }
};

QTEST_MAIN(LabelPanelTest)
#include "label_panel_test.moc"
