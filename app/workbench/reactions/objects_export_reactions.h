#pragma once
// The Objects workspace's comparison and exports (issue 23 items 4 and 5): Tools > Compare Object
// Classifiers (the cross-validation table of widgets/objects/classifier_comparison), Tools >
// Export Object Crops (the recording's objects as an image dataset, core/objects/object_crops.h)
// and Tools > Export Descriptor Table (labelled views described as ARFF or CSV,
// core/objects/descriptor_table.h). The exports run in the scheduler's foreground lane with
// progress and cancel; each has a dialog-free exportTo for tests.
#include <QString>
#include <functional>

#include "app/workbench/reactions/reaction.h"

namespace tof::objects {
struct ObjectModel;
struct SegmentationSettings;
}  // namespace tof::objects

namespace tof::widgets {
class ClassifierComparison;
}

namespace tof::workbench {

/// Tools > Compare Object Classifiers: opens (once made, raises) the comparison dialog, its views
/// source set to the recording shown when it has none yet.
class CompareObjectClassifiersReaction : public Reaction {
  Q_OBJECT
 public:
  using Reaction::Reaction;
  /// The dialog (made and shown on the first call).
  widgets::ClassifierComparison* open();
  widgets::ClassifierComparison* dialog() const { return dialog_; }

 protected:
  void onTriggered() override;
  /// A click on the status bar's progress bar shows the dialog again.
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  /// The dialog's runs in the main window's status bar too: a progress bar with the run's title
  /// and its steps as the message while it runs (the dialog may be closed meanwhile), and how it
  /// ended when it ends.
  void showRunsInStatusBar();
  widgets::ClassifierComparison* dialog_ = nullptr;  ///< a child of the window, kept when closed
  QWidget* statusProgress_ = nullptr;
};

/// Tools > Export Object Crops: every frame of the recording shown segmented (the settings given,
/// by default segmentObjects' defaults), each object's colour crop and mask as PNGs in one folder
/// per class: the object model's (when `model` gives one), else 'object'.
class ExportObjectCropsReaction : public Reaction {
  Q_OBJECT
 public:
  using ModelSource = std::function<const objects::ObjectModel*()>;
  using SettingsSource = std::function<objects::SegmentationSettings()>;
  ExportObjectCropsReaction(QAction* action, ReactionContext& context, ModelSource model = {}, SettingsSource settings = {});
  /// Starts the export into `folder` (new or empty). False, with a message, if it could not start;
  /// finished() follows a start.
  bool exportTo(const QString& folder);
  void updateEnableState() override;

 protected:
  void onTriggered() override;

 private:
  ModelSource model_;
  SettingsSource settings_;
};

/// Tools > Export Descriptor Table: the labelled views of a folder (as tofcli objects describe reads
/// them) described with every descriptor kind, written as ARFF (.arff) or CSV (.csv) with
/// 10 cross-validation folds by instance in the fold column.
class ExportDescriptorTableReaction : public Reaction {
  Q_OBJECT
 public:
  using Reaction::Reaction;
  /// Starts writing `table` from the views in `views`. False, with a message, if it could not
  /// start (no such folder, neither .arff nor .csv, busy); finished() follows a start.
  bool exportTo(const QString& views, const QString& table);

 protected:
  void onTriggered() override;
};

}  // namespace tof::workbench
