#pragma once
// File > Export ...: the reactions that write what the workbench made to files others can use.
#include "app/workbench/reactions/reaction.h"

namespace tof::workbench {

/// File > Export Model: the model shown as a .tofforest file and a Markdown model card beside it
/// (same name + .md).
class ExportModelReaction : public Reaction {
  Q_OBJECT
 public:
  using Reaction::Reaction;
  /// False, with a message, if there is no model or the file cannot be written.
  bool exportTo(const QString& path);

 protected:
  void onTriggered() override;
};

/// File > Export Predictions: the model over every frame of the recording, in the background
/// with progress and cancel (labels PNG, posteriors and entropy .npy, classes.json).
class ExportPredictionsReaction : public Reaction {
  Q_OBJECT
 public:
  using Reaction::Reaction;
  void exportTo(const QString& folder);

 protected:
  void onTriggered() override;
};

/// File > Export Labels: the painted labels of the recording as palette PNGs and a class file.
class ExportLabelsReaction : public Reaction {
  Q_OBJECT
 public:
  using Reaction::Reaction;
  void exportTo(const QString& folder);

 protected:
  void onTriggered() override;
};

/// File > Export Frame Cloud: the shown frame's cloud as .ply or .pcd with the registered
/// colour, labels (the forest's prediction if one is shown, else painted, else ground truth)
/// and the posterior per class when there is a prediction.
class ExportFrameCloudReaction : public Reaction {
  Q_OBJECT
 public:
  using Reaction::Reaction;
  bool exportTo(const QString& path);

 protected:
  void onTriggered() override;
};

}  // namespace tof::workbench
