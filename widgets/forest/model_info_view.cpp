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
  chart->removeAllSeries();
  for (QAbstractAxis* a : chart->axes()) {
    chart->removeAxis(a);
    delete a;
  }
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
  grid->addWidget(channel_, 0, 0);
  grid->addWidget(function_, 0, 1);
  grid->addWidget(depth_, 1, 0);
  grid->addWidget(leaf_, 1, 1);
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
  else
    summary_->setText(tr("%1 trees (maximum depth %2): %3 split nodes, %4 leaves, the deepest at depth %5. "
                         "Model files keep neither the information gain of a split nor the training pixels of a leaf, "
                         "so the charts count split nodes.")
                          .arg(info.trees)
                          .arg(info.maxDepthSetting)
                          .arg(info.splitNodes)
                          .arg(info.leaves)
                          .arg(info.deepestLeaf));

  auto oneSet = [](const QString& name, const std::vector<forest::UsageRow>& rows, QStringList* categories, double* largest) {
    auto* set = new QBarSet(name);
    for (const forest::UsageRow& r : rows) {
      categories->append(QString::fromStdString(r.key));
      set->append(static_cast<double>(r.splits));
      *largest = std::max(*largest, static_cast<double>(r.splits));
    }
    return set;
  };
  {  // channels, top to bottom in the table's order
    QStringList cats;
    double largest = 0;
    std::vector<forest::UsageRow> rows(info.byChannel.rbegin(), info.byChannel.rend());
    auto* series = new QHorizontalBarSeries();
    series->setObjectName("channelSeries");
    series->append(oneSet(tr("split nodes"), rows, &cats, &largest));
    fill(channel_, tr("Split nodes by channel"), series, cats, QString(), tr("split nodes"), true, largest);
  }
  {
    QStringList cats;
    double largest = 0;
    std::vector<forest::UsageRow> rows(info.byFunction.rbegin(), info.byFunction.rend());
    auto* series = new QHorizontalBarSeries();
    series->setObjectName("functionSeries");
    series->append(oneSet(tr("split nodes"), rows, &cats, &largest));
    fill(function_, tr("Split nodes by node function"), series, cats, QString(), tr("split nodes"), true, largest);
  }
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
}

}  // namespace tof::widgets
