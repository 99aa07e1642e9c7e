#pragma once
// File menu: projects and recordings opened, made, copied, added and removed, the demo, imports,
// screenshots; and the frame memory limit (View menu).
#include "app/workbench/reactions/reaction.h"

namespace tof::workbench {

/// File > New Project: the New Project dialog.
class NewProjectReaction : public Reaction {
  Q_OBJECT
 public:
  using Reaction::Reaction;

 protected:
  void onTriggered() override;
};

/// File > Open Project or Recording: a folder with project.json or recording.json.
class OpenReaction : public Reaction {
  Q_OBJECT
 public:
  using Reaction::Reaction;

 protected:
  void onTriggered() override;
};

/// File > Save Project As: a copy of the project in a new folder, which is then the one open.
class SaveProjectAsReaction : public Reaction {
  Q_OBJECT
 public:
  using Reaction::Reaction;
  void updateEnableState() override;

 protected:
  void onTriggered() override;
};

/// File > Open Demo Project: made in the background on first use, then opened.
class DemoReaction : public Reaction {
  Q_OBJECT
 public:
  using Reaction::Reaction;
  void run();

 protected:
  void onTriggered() override { run(); }
};

/// File > Import Recording: the import dialog.
class ImportReaction : public Reaction {
  Q_OBJECT
 public:
  using Reaction::Reaction;

 protected:
  void onTriggered() override;
};

/// File > Add Recording to Project: a recording folder joins the project (others go to Import).
class AddRecordingReaction : public Reaction {
  Q_OBJECT
 public:
  using Reaction::Reaction;
  void updateEnableState() override;

 protected:
  void onTriggered() override;
};

/// File > Remove Recording from Project: after a question; the labels stay on disk.
class RemoveRecordingReaction : public Reaction {
  Q_OBJECT
 public:
  using Reaction::Reaction;
  void updateEnableState() override;

 protected:
  void onTriggered() override;
};

/// File > Save Screenshot: the whole window (its 3D views drawn in) as a PNG.
class ScreenshotReaction : public Reaction {
  Q_OBJECT
 public:
  using Reaction::Reaction;
  /// Written atomically: the PNG appears whole or not at all.
  static bool save(QWidget* window, const QString& file);

 protected:
  void onTriggered() override;
};

/// View > Frame Memory Limit: resident memory the frame cache keeps the workbench under.
class MemoryLimitReaction : public Reaction {
  Q_OBJECT
 public:
  using Reaction::Reaction;

 protected:
  void onTriggered() override;
};

}  // namespace tof::workbench
