#pragma once
// The reactions the main window's API also runs without their dialogs (private to MainWindow:
// main_window.cpp builds them, main_window_api.cpp drives them).
#include <memory>

#include "app/workbench/main_window.h"
#include "app/workbench/menu_builders.h"

namespace tof::workbench {

struct MainWindow::Reactions {
  std::unique_ptr<ReactionContext> context;
  MenuBuilders::FileMenu file;
  MenuBuilders::ObjectsMenu objects;
};

}  // namespace tof::workbench
