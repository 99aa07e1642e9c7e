#include "widgets/forest/model_info_view.h"

#include <QBarCategoryAxis>
#include <QBarSeries>
#include <QBarSet>
#include <QChart>
#include <QChartView>
#include <QGridLayout>
#include <QHorizontalBarSeries>
#include <QLabel>
#include <QStackedBarSeries>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>

#include "core/forest/model_info.h"
#include "core/forest/pixel_forest.h"
#include "widgets/common/chart_reset.h"

namespace tof::widgets {

namespace {

QChartView* makeChartView(QWidget* parent) {
  auto* view = new QChartView(new QChart(), parent);
  view->setRenderHint(QPainter::Antialiasing);
  view->setMinimumSize(280, 220);
  view->chart()->legend()->setAlignment(Qt::AlignBottom);
  view->chart()->setMargins(QMargins(4, 4, 4, 4));
  return view;
}

/// Replaces the chart's series and axes: `series` over the categories, counts on the value axis.
void fill(QChartView* view, const QString& title, QAbstractBarSeries* series, const QStringList& categories,
          const QString& categoryTitle, const QString& valueTitle, bool horizontal, double largest) {
  QChart* chart = view->chart();
  clearChart(chart);
  chart->setTitle(title);
  chart->addSeries(series);
  auto* cats = new QBarCategoryAxis(chart);
  cats->append(categories);
  cats->setTitleText(categoryTitle);
  auto* values = new QValueAxis(chart);
  values->setRange(0, std::max(4.0, largest));
  values->applyNiceNumbers();  // ticks at round counts
  values->setLabelFormat("%d");
  values->setTitleText(valueTitle);
  chart->addAxis(cats, horizontal ? Qt::AlignLeft : Qt::AlignBottom);
  chart->addAxis(values, horizontal ? Qt::AlignBottom : Qt::AlignLeft);
  series->attachAxis(cats);
  series->attachAxis(values);
  chart->legend()->setVisible(series->count() > 1);
}

}  // namespace

ModelInfoView::ModelInfoView(QWidget* parent) : QWidget(parent), info_(std::make_unique<forest::ModelInfo>()) {
  auto* layout = new QVBoxLayout(this);
  summary_ = new QLabel(this);
  summary_->setWordWrap(true);
  layout->addWidget(summary_);
  auto* grid = new QGridLayout();
  channel_ = makeChartView(this);
  function_ = makeChartView(this);
  depth_ = makeChartView(this);
  leaf_ = makeChartView(this);
  leafPixels_ = makeChartView(this);
  grid->addWidget(channel_, 0, 0, 1, 2);
  grid->addWidget(function_, 0, 2);
  grid->addWidget(depth_, 1, 0);
  grid->addWidget(leaf_, 1, 1);
  grid->addWidget(leafPixels_, 1, 2);
  layout->addLayout(grid, 1);
  clear();
}

ModelInfoView::~ModelInfoView() = default;

void ModelInfoView::setModel(const forest::PixelModel& model) { setInfo(forest::modelInfo(model)); }

void ModelInfoView::setInfo(const forest::ModelInfo& info) {
  *info_ = info;
  rebuild();
}

void ModelInfoView::clear() {
  *info_ = forest::ModelInfo{};
  rebuild();
}

void ModelInfoView::rebuild() {
  const forest::ModelInfo& info = *info_;
  if (info.trees == 0)
    summary_->setText(tr("No model: train one or choose one to see which node functions its trees use."));
  else if (info.hasGain)
    summary_->setText(tr("%1 trees (maximum depth %2): %3 split nodes, %4 leaves, the deepest at depth %5. "
                         "The splits bring %6 bits of information gain per tree (each split's gain times its share "
                         "of the tree's training pixels).")
                          .arg(info.trees)
                          .arg(info.maxDepthSetting)
                          .arg(info.splitNodes)
                          .arg(info.leaves)
                          .arg(info.deepestLeaf)
                          .arg(info.totalGain, 0, 'f', 3));
  else
    summary_->setText(tr("%1 trees (maximum depth %2): %3 split nodes, %4 leaves, the deepest at depth %5. "
                         "This model was trained before models kept the information gain of a split and the training "
                         "pixels of a leaf, so the charts count split nodes.")
                          .arg(info.trees)
                          .arg(info.maxDepthSetting)
                          .arg(info.splitNodes)
                          .arg(info.leaves)
                          .arg(info.deepestLeaf));

  // Shares in per cent: of the split nodes, and (when kept) of the information gain.
  auto shares = [&](const std::vector<forest::UsageRow>& table, const char* name, QChartView* view, const QString& title) {
    QStringList cats;
    double largest = 0;
    auto* series = new QHorizontalBarSeries();
    series->setObjectName(name);
    auto* splits = new QBarSet(tr("split nodes"));
    auto* gain = new QBarSet(tr("information gain"));
    for (auto r = table.rbegin(); r != table.rend(); ++r) {  // top to bottom in the table's order
      cats.append(QString::fromStdString(r->key));
      const double s = info.splitNodes ? 100.0 * static_cast<double>(r->splits) / static_cast<double>(info.splitNodes) : 0.0;
      const double g = info.totalGain > 0 ? 100.0 * r->gain / info.totalGain : 0.0;
      splits->append(s), gain->append(g);
      largest = std::max({largest, s, info.hasGain ? g : 0.0});
    }
    series->append(splits);
    if (info.hasGain)
      series->append(gain);
    else
      delete gain;
    fill(view, title, series, cats, QString(), tr("% of the forest"), true, largest);
  };
  shares(info.byChannel, "channelSeries", channel_, tr("Split nodes and information gain by channel"));
  shares(info.byFunction, "functionSeries", function_, tr("By node function"));
  {  // per depth, stacked by feature group
    QStringList cats;
    for (size_t d = 0; d < info.splitsPerDepth.size(); ++d) cats.append(QString::number(d));
    auto* series = new QStackedBarSeries();
    series->setObjectName("depthSeries");
    for (const forest::UsageRow& r : info.byGroup) {
      auto* set = new QBarSet(QString::fromStdString(r.key));
      for (long n : r.perDepth) set->append(static_cast<double>(n));
      series->append(set);
    }
    double largest = 0;
    for (long n : info.splitsPerDepth) largest = std::max(largest, static_cast<double>(n));
    fill(depth_, tr("Split nodes per depth, by feature group"), series, cats, tr("depth"), tr("split nodes"), false, largest);
  }
  {
    QStringList cats;
    auto* series = new QBarSeries();
    series->setObjectName("leafSeries");
    auto* set = new QBarSet(tr("leaves"));
    double largest = 0;
    for (size_t d = 0; d < info.leafDepths.size() && info.trees > 0; ++d) {
      cats.append(QString::number(d));
      set->append(static_cast<double>(info.leafDepths[d]));
      largest = std::max(largest, static_cast<double>(info.leafDepths[d]));
    }
    series->append(set);
    fill(leaf_, tr("Depth at which leaves end"), series, cats, tr("depth"), tr("leaves"), false, largest);
  }
  {
    QStringList cats;
    auto* series = new QBarSeries();
    series->setObjectName("leafPixelSeries");
    auto* set = new QBarSet(tr("leaves"));
    double largest = 0;
    for (size_t k = 0; k < info.leafPixelHistogram.size(); ++k) {
      const long from = 1L << k;
      cats.append(from >= 1024 ? QString::number(from / 1024) + "k" : QString::number(from));
      set->append(static_cast<double>(info.leafPixelHistogram[k]));
      largest = std::max(largest, static_cast<double>(info.leafPixelHistogram[k]));
    }
    series->append(set);
    fill(leafPixels_, info.hasLeafPixels ? tr("Training pixels per leaf") : tr("Training pixels per leaf: not kept"), series,
         cats, tr("pixels (from)"), tr("leaves"), false, largest);
    for (QAbstractAxis* a : leafPixels_->chart()->axes(Qt::Horizontal)) a->setLabelsAngle(-90);
  }
}

}  // namespace tof::widgets
