// tofworkbench: the desktop workbench.
#include <QApplication>
#include <QtGlobal>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <opencv2/core/utility.hpp>

#include "app/workbench/startup.h"
#include "core/memory/allocator.h"
#include "tof_build_info.h"
#include "widgets/views/point_cloud_view.h"

namespace {

bool haveDisplay() {
  const char* platform = std::getenv("QT_QPA_PLATFORM");
  if (platform && *platform) return true;  // the user chose a platform (offscreen, xcb, ...)
  const char* x = std::getenv("DISPLAY");
  const char* w = std::getenv("WAYLAND_DISPLAY");
  return (x && *x) || (w && *w);
}

bool wantsHelpOnly(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help" || a == "--help-all" || a == "-v" || a == "--version") return true;
  }
  return false;
}

/// --version (without --help) is answered before Qt starts: it needs no display and no
/// QApplication (about 30 ms of a start that is mostly loading Qt's and VTK's libraries).
bool versionOnly(int argc, char** argv) {
  bool version = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help" || a == "--help-all") return false;
    version = version || a == "-v" || a == "--version";
  }
  return version;
}

}  // namespace

int main(int argc, char** argv) {
  if (versionOnly(argc, argv)) {
    // The version and build commit (cmake/TofBuildInfo.cmake), as tofcli --version has them.
    std::printf("tofworkbench %s\ncommit %s%s%s%s\nQt %s (built with %s), OpenCV %s\n", TOF_VERSION, TOF_BUILD_COMMIT,
                *TOF_BUILD_COMMIT_DATE ? " (" : "", TOF_BUILD_COMMIT_DATE, *TOF_BUILD_COMMIT_DATE ? ")" : "", qVersion(),
                QT_VERSION_STR, cv::getVersionString().c_str());
    return 0;
  }
  tof::memory::keepFreedFrameBuffers();
  if (!haveDisplay() && !wantsHelpOnly(argc, argv)) {
    std::fprintf(stderr,
                 "tofworkbench: no display found (DISPLAY is not set).\n"
                 "  To run the workbench on a machine without a screen, start it under Xvfb:\n"
                 "    xvfb-run -a -s \"-screen 0 1600x1000x24\" tofworkbench --demo --screenshot demo.png\n"
                 "  or use the headless tools: tofcli demo, tofcli synth, tofcli info (tofcli --help).\n");
    return 2;
  }
  if (!haveDisplay()) qputenv("QT_QPA_PLATFORM", "offscreen");  // --help needs no screen
  tof::widgets::setDefaultSurfaceFormatForVtk();  // before the QApplication exists
  QApplication app(argc, argv);
  QApplication::setApplicationName("ToF Workbench");
  QApplication::setOrganizationName("ToF Workbench");
  QApplication::setApplicationVersion(TOF_VERSION);
  tof::workbench::installTranslations(app);
  tof::workbench::StartupOptions options;
  int exitCode = 0;
  if (!tof::workbench::parseStartup(app, options, exitCode)) return exitCode;
  return tof::workbench::runWorkbench(app, options);
}
