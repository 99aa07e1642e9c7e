#pragma once
// What a model's forest uses (issue 26, item 2), as charts: its split nodes by channel and by
// node function, per depth by feature group (kind and radius), and the depths at which its leaves
// end. The numbers are core's forest::modelInfo tables (core/forest/model_info.h), unchanged.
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

  /// For tests: each chart holds one bar series (objectName "channelSeries", "functionSeries",
  /// "depthSeries" (stacked, one set per feature group), "leafSeries") on a category axis.
  QChartView* channelChart() const { return channel_; }
  QChartView* functionChart() const { return function_; }
  QChartView* depthChart() const { return depth_; }
  QChartView* leafChart() const { return leaf_; }
  QLabel* summaryLabel() const { return summary_; }

 private:
  void rebuild();

  std::unique_ptr<forest::ModelInfo> info_;
  QLabel* summary_;
  QChartView *channel_, *function_, *depth_, *leaf_;
};

}  // namespace tof::widgets
