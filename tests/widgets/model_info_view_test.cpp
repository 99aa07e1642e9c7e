// ModelInfoView (widgets/forest/model_info_view): on a forest trained here on synthetic
// object-mix frames, every chart's bars equal core's forest::modelInfo tables (channels and
// functions as shares of split nodes and gain, split nodes per depth by feature group, leaves per
// depth, leaves by training pixels); setModel's time is printed; clear() empties the charts.
// Screenshot model_info.png under TOF_SCREENSHOT_DIR.
#include <QAbstractBarSeries>
#include <QBarCategoryAxis>
#include <QBarSet>
#include <QChart>
#include <QChartView>
#include <QDir>
#include <QElapsedTimer>
#include <QLabel>
#include <QtTest/QtTest>
#include <cmath>

#include "core/features/frame_features.h"
#include "core/forest/model_info.h"
#include "core/forest/pixel_forest.h"
#include "core/synth/generator.h"
#include "core/synth/objects.h"
#include "core/synth/renderer.h"
#include "core/synth/synthetic_rig.h"
#include "widgets/forest/model_info_view.h"

using tof::widgets::ModelInfoView;
namespace fo = tof::forest;

namespace {

QString screenshotDir() {
#ifdef TOF_SCREENSHOT_DIR
  return QStringLiteral(TOF_SCREENSHOT_DIR);
#else
  return QDir::temp().filePath("screenshots");
#endif
}

QAbstractBarSeries* seriesOf(QChartView* view, const QString& name) {
  for (QAbstractSeries* s : view->chart()->series())
    if (s->objectName() == name) return qobject_cast<QAbstractBarSeries*>(s);
  return nullptr;
}

QStringList categoriesOf(QChartView* view) {
  for (QAbstractAxis* a : view->chart()->axes())
    if (auto* c = qobject_cast<QBarCategoryAxis*>(a)) return c->categories();
  return {};
}

/// A forest of the default's shape (5 trees, depth 10, texture + shape + FPFH) on two synthetic frames.
const fo::PixelModel& trainedModel() {
  static const fo::PixelModel model = [] {
    const tof::Rig rig = tof::synth::syntheticRig();
    tof::synth::Renderer renderer(rig);
    tof::synth::SynthSettings s;
    s.kind = tof::synth::SceneKind::ObjectMix;
    s.seed = 3;
    tof::features::FeatureSpec spec = tof::features::presetSpec("texture-depth-0.1");
    spec.poolSize = 600;
    std::vector<tof::features::FrameFeatures> frames;
    std::vector<cv::Mat> labels;
    for (int i = 0; i < 2; ++i) {
      const tof::io::Frame f = tof::synth::renderFrame(renderer, s, i);
      frames.push_back(tof::features::prepareFrame(f, rig, spec, tof::preprocess::PreprocessSettings{}));
      labels.push_back(f.groundTruth);
    }
    fo::ForestSettings fs;
    fs.candidateFeatures = 200;
    return fo::trainPixelModel(frames, labels, tof::synth::tabletopClasses(), spec, tof::preprocess::PreprocessSettings{}, fs);
  }();
  return model;
}

void expectRows(QAbstractBarSeries* series, const QStringList& categories, const std::vector<fo::UsageRow>& rows,
                const fo::ModelInfo& info) {
  QVERIFY(series);
  QCOMPARE(series->count(), 2);  // split nodes, gain
  const QBarSet* splits = series->barSets().at(0);
  const QBarSet* gain = series->barSets().at(1);
  QCOMPARE(splits->count(), static_cast<int>(rows.size()));
  QCOMPARE(gain->count(), static_cast<int>(rows.size()));
  QCOMPARE(categories.size(), static_cast<int>(rows.size()));
  double splitSum = 0, gainSum = 0;
  // Drawn bottom to top: the table's first row is the chart's last bar.
  for (size_t i = 0; i < rows.size(); ++i) {
    const int bar = static_cast<int>(rows.size() - 1 - i);
    QCOMPARE(categories.at(bar), QString::fromStdString(rows[i].key));
    QCOMPARE(splits->at(bar), 100.0 * static_cast<double>(rows[i].splits) / static_cast<double>(info.splitNodes));
    QCOMPARE(gain->at(bar), 100.0 * rows[i].gain / info.totalGain);
    splitSum += splits->at(bar), gainSum += gain->at(bar);
  }
  QVERIFY(std::abs(splitSum - 100) < 1e-9);
  QVERIFY(std::abs(gainSum - 100) < 1e-9);
}

}  // namespace

class ModelInfoViewTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void chartsShowCoresTables() {
    const fo::PixelModel& model = trainedModel();
    ModelInfoView view;
    view.resize(1300, 780);
    QElapsedTimer timer;
    timer.start();
    view.setModel(model);
    const qint64 ms = timer.elapsed();
    // Printed, not asserted: a timed assertion fails on a loaded or instrumented machine (it took
    // 3 ms in ci and 50 under ASan + UBSan).
    qInfo("setModel: %lld ms for %zu node functions", static_cast<long long>(ms), model.functions.size());
    const fo::ModelInfo info = fo::modelInfo(model);
    QCOMPARE(view.info().splitNodes, info.splitNodes);
    QVERIFY(info.splitNodes > 20);

    QVERIFY(info.hasGain && info.hasLeafPixels);
    expectRows(seriesOf(view.channelChart(), "channelSeries"), categoriesOf(view.channelChart()), info.byChannel, info);
    expectRows(seriesOf(view.functionChart(), "functionSeries"), categoriesOf(view.functionChart()), info.byFunction, info);

    QAbstractBarSeries* depth = seriesOf(view.depthChart(), "depthSeries");
    QVERIFY(depth);
    QCOMPARE(depth->count(), static_cast<int>(info.byGroup.size()));
    QCOMPARE(categoriesOf(view.depthChart()).size(), static_cast<int>(info.splitsPerDepth.size()));
    for (int g = 0; g < depth->count(); ++g) {
      const QBarSet* set = depth->barSets().at(g);
      QCOMPARE(set->label(), QString::fromStdString(info.byGroup[static_cast<size_t>(g)].key));
      QCOMPARE(set->count(), static_cast<int>(info.splitsPerDepth.size()));
      for (int d = 0; d < set->count(); ++d)
        QCOMPARE(set->at(d), static_cast<double>(info.byGroup[static_cast<size_t>(g)].perDepth[static_cast<size_t>(d)]));
    }
    for (size_t d = 0; d < info.splitsPerDepth.size(); ++d) {  // the stack's height is the depth's split count
      double sum = 0;
      for (const QBarSet* set : depth->barSets()) sum += set->at(static_cast<int>(d));
      QCOMPARE(sum, static_cast<double>(info.splitsPerDepth[d]));
    }

    QAbstractBarSeries* leaves = seriesOf(view.leafChart(), "leafSeries");
    QVERIFY(leaves);
    const QBarSet* leafSet = leaves->barSets().at(0);
    QCOMPARE(leafSet->count(), static_cast<int>(info.leafDepths.size()));
    for (int d = 0; d < leafSet->count(); ++d) QCOMPARE(leafSet->at(d), static_cast<double>(info.leafDepths[static_cast<size_t>(d)]));
    QAbstractBarSeries* pixels = seriesOf(view.leafPixelChart(), "leafPixelSeries");
    QVERIFY(pixels);
    const QBarSet* pixelSet = pixels->barSets().at(0);
    QCOMPARE(pixelSet->count(), static_cast<int>(info.leafPixelHistogram.size()));
    for (int k = 0; k < pixelSet->count(); ++k)
      QCOMPARE(pixelSet->at(k), static_cast<double>(info.leafPixelHistogram[static_cast<size_t>(k)]));
    QCOMPARE(categoriesOf(view.leafPixelChart()).at(0), QString("1"));
    QVERIFY(view.summaryLabel()->text().contains(QString::number(info.splitNodes)));
    QVERIFY(view.summaryLabel()->text().contains(QString::number(info.totalGain, 'f', 3)));

    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    QCoreApplication::processEvents();  // the charts' scenes settle in the event loop (for the screenshot only)
    QCoreApplication::processEvents();
    QDir().mkpath(screenshotDir());
    QVERIFY(view.grab().save(QDir(screenshotDir()).filePath("model_info.png")));
  }

  void clearEmptiesTheCharts() {
    ModelInfoView view;
    view.setModel(trainedModel());
    view.clear();
    QCOMPARE(view.info().splitNodes, 0L);
    QCOMPARE(seriesOf(view.channelChart(), "channelSeries")->barSets().at(0)->count(), 0);
    QCOMPARE(seriesOf(view.leafChart(), "leafSeries")->barSets().at(0)->count(), 0);
    QVERIFY(!view.summaryLabel()->text().isEmpty());
  }
};

QTEST_MAIN(ModelInfoViewTest)
#include "model_info_view_test.moc"
