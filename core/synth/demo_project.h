#pragma once
// The demo project the workbench opens with --demo: synthetic recordings generated on first
// use (nothing large is committed), with the table-top class table.
#include <string>

#include "core/task/progress.h"

namespace tof::synth {

/// Creates the demo project in `folder` unless a readable one is already there, and returns
/// the folder. A broken or partial demo there is regenerated.
std::string ensureDemoProject(const std::string& folder, const JobControl& job = {});

/// Where the demo lives by default: $TOFWORKBENCH_DEMO_DIR, else $XDG_DATA_HOME/tofworkbench/demo,
/// else ~/.local/share/tofworkbench/demo.
std::string defaultDemoFolder();

}  // namespace tof::synth
