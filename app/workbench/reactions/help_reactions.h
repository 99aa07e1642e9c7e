#pragma once
// Help > About and Help > User Guide.
#include <QString>

#include "app/workbench/reactions/reaction.h"

namespace tof::workbench {

/// Help > About ToF Workbench: version, build commit and date, the libraries' versions (Qt at
/// run time and as built with, VTK, PCL, OpenCV, Eigen, oneTBB) and their licences.
class AboutReaction : public Reaction {
  Q_OBJECT
 public:
  using Reaction::Reaction;
  /// The dialog's text (rich text), also for the tests.
  static QString aboutText();

 protected:
  void onTriggered() override;
};

/// Help > User Guide: the guide's index (docs/guide/README.md) in the system's browser, from the
/// installed share/doc/tofworkbench/guide or, in a build tree, from the sources.
class UserGuideReaction : public Reaction {
  Q_OBJECT
 public:
  using Reaction::Reaction;
  /// The guide's index file that exists, installed first; empty if neither is there.
  static QString guideIndex();

 protected:
  void onTriggered() override;
};

}  // namespace tof::workbench
