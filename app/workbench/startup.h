#pragma once
// What tofworkbench does when it starts: parse the command line, load translations, open what
// was asked for, and (with --screenshot) render the window to a PNG and quit.
#include <QString>

class QApplication;

namespace tof::workbench {

struct StartupOptions {
  QString path;             ///< project or recording folder to open
  bool demo = false;        ///< open the demo project
  QString screenshot;       ///< render to this PNG and exit
  int frame = 0;            ///< frame to show first
  QString stream;           ///< 2D stream to show first (depth, amplitude, ...)
  QString colouring;        ///< 3D colouring to show first
};

/// Loads the German (or other) translation matching the system locale, or $TOFWORKBENCH_LANG.
void installTranslations(QApplication& app);

/// Parses argv; on --help / bad options prints and returns false with exitCode set.
bool parseStartup(QApplication& app, StartupOptions& options, int& exitCode);

/// Shows the main window and runs the event loop; returns the exit code.
int runWorkbench(QApplication& app, const StartupOptions& options);

}  // namespace tof::workbench
