#pragma once
// The Objects workspace's actions: loading the object model that names what is found.
#include "app/workbench/reactions/reaction.h"

namespace tof::workbench {

/// Tools > Load Object Model (and the Objects panel's Load Model button): a model from
/// `tofcli objects train`, read in the background; the objects of the frame shown are named by
/// it from then on.
class LoadObjectModelReaction : public Reaction {
  Q_OBJECT
 public:
  using Reaction::Reaction;
  /// False, with a message, if it could not start (a job is running).
  bool loadFrom(const QString& path);

 protected:
  void onTriggered() override;
};

}  // namespace tof::workbench
