#include "app/workbench/controllers/evaluation_tabs.h"

#include <QScrollArea>
#include <QTabWidget>
#include <algorithm>

#include "app/workbench/controllers/sweep_controller.h"
#include "app/workbench/controllers/training_controller.h"
#include "app/workbench/workbench_state.h"
#include "core/forest/pixel_forest.h"
#include "widgets/common/scrolling.h"
#include "widgets/evaluation/evaluation_panel.h"
#include "widgets/forest/model_info_view.h"
#include "widgets/forest/sweep_panel.h"

namespace tof::workbench {

EvaluationTabs::EvaluationTabs(WorkbenchState& state, Parts parts, QWidget* window) : QObject(window), s_(state), parts_(parts) {
  tabs_ = new QTabWidget(window);
  tabs_->setObjectName("evaluationTabs");
  evaluation_ = new widgets::EvaluationPanel(tabs_);
  modelInfo_ = new widgets::ModelInfoView(tabs_);
  for (auto* chart : modelInfo_->findChildren<QWidget*>(QString(), Qt::FindDirectChildrenOnly))
    if (chart->inherits("QChartView")) chart->setMinimumWidth(140);  // three columns; the panel scrolls
  tabs_->addTab(evaluation_, tr("Two Models"));
  tabs_->addTab(widgets::scrolling(modelInfo_, "modelInfoScroll", 200, tabs_), tr("What the Forest Uses"));
  // Not in a scroll area: its charts are drawn by graphics views, which a scrolled area draws twice.
  sweepPanel_ = new widgets::SweepPanel(tabs_);
  tabs_->addTab(sweepPanel_, tr("Sweep"));

  connect(evaluation_, &widgets::EvaluationPanel::evaluateRequested, this, &EvaluationTabs::evaluate);
  connect(parts_.training, &TrainingController::modelChanged, this, &EvaluationTabs::updateModelInfo);
  connect(tabs_, &QTabWidget::currentChanged, this, &EvaluationTabs::updateModelInfo);

  sweep_ = new SweepController(s_, {sweepPanel_, parts_.labelPanel, parts_.preprocess, parts_.tasks, parts_.training, parts_.labelling}, this);
  connect(sweep_, &SweepController::message, this, &EvaluationTabs::message);
  connect(sweep_, &SweepController::modelChosen, this, [this](int a, int b) {
    evaluation_->setModels(parts_.training->historyLabels(), a, b < 0 ? a : b);
  });
  connect(sweep_, &SweepController::evaluateRequested, this, [this](int a, int b) {
    evaluation_->setModels(parts_.training->historyLabels(), a, b < 0 ? a : b);
    tabs_->setCurrentWidget(evaluation_);
    evaluate(a, b);
  });
}

QWidget* EvaluationTabs::widget() const { return tabs_; }

void EvaluationTabs::offerNewestModels() {
  const QStringList names = parts_.training->historyLabels();
  const int n = static_cast<int>(names.size());
  evaluation_->setModels(names, std::max(0, n - 2), std::max(0, n - 1));
}

void EvaluationTabs::showSweep() { tabs_->setCurrentWidget(sweepPanel_); }

void EvaluationTabs::evaluate(int a, int b) { parts_.training->evaluateModels(evaluation_, a, b); }

void EvaluationTabs::updateModelInfo() {
  if (!tabs_->isVisible() || tabs_->currentIndex() != 1) return;
  if (s_.forest.model)
    modelInfo_->setModel(*s_.forest.model);
  else
    modelInfo_->clear();
}

}  // namespace tof::workbench
