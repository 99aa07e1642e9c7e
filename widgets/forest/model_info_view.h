#pragma once
// What a model's forest uses (issue 26, item 2), as charts: the shares of its split nodes and of
// the information gain they bring by channel and by node function, split nodes per depth by
// feature group (kind and radius), the depths at which its leaves end and the training pixels
// that reach them (gain and pixels only for models that keep them: trained since 2026-12-24). The numbers are core's forest::modelInfo tables (core/forest/model_info.h), unchanged.
// Not wired into a window here: a caller embeds it (a dock, a dialog) and calls setModel.
#include <QWidget>
#include <memory>

class QChartView;
class QLabel;

namespace tof::forest {
struct PixelModel;
struct ModelInfo;
}  // namespace tof::forest

namespace tof::widgets {

class ModelInfoView : public QWidget {
  Q_OBJECT

 public:
  explicit ModelInfoView(QWidget* parent = nullptr);
  ~ModelInfoView() override;

  /// Computes the tables in the caller's thread (a walk over the stored nodes: well under a
  /// millisecond for the demo's model) and shows them.
  void setModel(const forest::PixelModel& model);
  /// Shows tables computed elsewhere.
  void setInfo(const forest::ModelInfo& info);
  /// No model: empty charts and a line saying so.
  void clear();

  /// The tables shown (empty before setModel / setInfo).
  const forest::ModelInfo& info() const { return *info_; }

  /// For tests: each chart holds one bar series on a category axis, objectName "channelSeries" and
  /// "functionSeries" (set 0: % of split nodes, set 1 when the model keeps gains: % of the gain),
  /// "depthSeries" (stacked, one set per feature group: split nodes), "leafSeries" (leaves per
  /// depth), "leafPixelSeries" (leaves per 2^k .. 2^(k+1) - 1 training pixels; empty when not kept).
  QChartView* channelChart() const { return channel_; }
  QChartView* functionChart() const { return function_; }
  QChartView* depthChart() const { return depth_; }
  QChartView* leafChart() const { return leaf_; }
  QChartView* leafPixelChart() const { return leafPixels_; }
  QLabel* summaryLabel() const { return summary_; }

 private:
  void rebuild();

  std::unique_ptr<forest::ModelInfo> info_;
  QLabel* summary_;
  QChartView *channel_, *function_, *depth_, *leaf_, *leafPixels_;
};

}  // namespace tof::widgets
