#pragma once
// The Objects workspace's actions: loading the object model that names what is found, and
// exporting the tracks.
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

/// Tools > Save Object Model (and the Objects panel's button): the model in use, loaded or learnt
/// from the views collected, as a file tofcli objects predict and track read.
class SaveObjectModelReaction : public Reaction {
  Q_OBJECT
 public:
  using Reaction::Reaction;
  bool saveTo(const QString& path);

 protected:
  void onTriggered() override;
};

/// Tools > Export Tracks (and the Objects panel's button): the tracks of the recording shown as
/// CSV or JSON (frame, time, id, class, confidence, box, 3D centroid and axes, state).
class ExportTracksReaction : public Reaction {
  Q_OBJECT
 public:
  using Reaction::Reaction;
  bool exportTo(const QString& path);

 protected:
  void onTriggered() override;
};

}  // namespace tof::workbench
