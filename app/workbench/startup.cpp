#include "app/workbench/startup.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QLibraryInfo>
#include <QLocale>
#include <QTimer>
#include <QTranslator>
#include <cstdio>

#include "app/workbench/main_window.h"
#include "widgets/browser/frame_browser.h"

namespace tof::workbench {
namespace {

bool parseStream(const QString& name, StreamChoice& s) {
  const std::optional<StreamChoice> c = StreamRegistry::parse(name);
  if (c) s = *c;
  return c.has_value();
}

bool parseColouring(const QString& name, CloudColouring& c) {
  if (name == "colour") c = CloudColouring::RegisteredColour;
  else if (name == "depth") c = CloudColouring::Depth;
  else if (name == "amplitude") c = CloudColouring::Amplitude;
  else if (name == "ground-truth") c = CloudColouring::GroundTruth;
  else return false;
  return true;
}

}  // namespace

void installTranslations(QApplication& app) {
  const QString forced = qEnvironmentVariable("TOFWORKBENCH_LANG");
  const QLocale locale = forced.isEmpty() ? QLocale() : QLocale(forced);
  auto* ours = new QTranslator(&app);
  if (ours->load(locale, "tofworkbench", "_", ":/i18n"))
    app.installTranslator(ours);
  auto* qt = new QTranslator(&app);
  if (qt->load(locale, "qtbase", "_", QLibraryInfo::path(QLibraryInfo::TranslationsPath)))
    app.installTranslator(qt);
}

bool parseStartup(QApplication& app, StartupOptions& o, int& exitCode) {
  QCommandLineParser p;
  p.setApplicationDescription(QApplication::translate(
      "startup", "ToF Workbench: label Time-of-Flight and colour recordings and train per-pixel random forests."));
  p.addHelpOption();
  p.addVersionOption();
  p.addPositionalArgument("path", QApplication::translate("startup", "Project or recording folder to open."), "[path]");
  QCommandLineOption demo("demo", QApplication::translate("startup", "Open the demo project (generated on first use)."));
  QCommandLineOption shot("screenshot", QApplication::translate("startup", "Render the main window to <file> (PNG) and exit."), "file");
  QCommandLineOption frame("frame", QApplication::translate("startup", "Frame to show first."), "index", "0");
  QCommandLineOption stream("stream",
                            QApplication::translate("startup", "2D stream: %1 (colourN: colour camera N).").arg(StreamRegistry::cliNames()),
                            "name", "depth");
  QCommandLineOption colouring("colour-by", QApplication::translate("startup", "3D colouring: colour, depth, amplitude, ground-truth."),
                               "name", "colour");
  p.addOptions({demo, shot, frame, stream, colouring});
  if (!p.parse(app.arguments())) {
    std::fprintf(stderr, "tofworkbench: %s\n", qPrintable(p.errorText()));
    exitCode = 2;
    return false;
  }
  if (p.isSet("help")) {
    std::printf("%s", qPrintable(p.helpText()));
    exitCode = 0;
    return false;
  }
  if (p.isSet("version")) {
    std::printf("tofworkbench %s\n", qPrintable(QApplication::applicationVersion()));
    exitCode = 0;
    return false;
  }
  o.demo = p.isSet(demo);
  o.screenshot = p.value(shot);
  bool ok = false;
  o.frame = p.value(frame).toInt(&ok);
  StreamChoice s;
  CloudColouring c;
  if (!ok || o.frame < 0 || !parseStream(p.value(stream), s) || !parseColouring(p.value(colouring), c)) {
    std::fprintf(stderr, "tofworkbench: bad --frame, --stream or --colour-by value (see --help)\n");
    exitCode = 2;
    return false;
  }
  o.stream = p.value(stream);
  o.colouring = p.value(colouring);
  if (!p.positionalArguments().isEmpty()) o.path = p.positionalArguments().first();
  if (o.demo && !o.path.isEmpty()) {
    std::fprintf(stderr, "tofworkbench: give either --demo or a path, not both\n");
    exitCode = 2;
    return false;
  }
  return true;
}

int runWorkbench(QApplication& app, const StartupOptions& o) {
  const bool screenshot = !o.screenshot.isEmpty();
  if (screenshot) app.setProperty("tof_no_dialogs", true);
  MainWindow window;
  StreamChoice s;
  CloudColouring c = CloudColouring::RegisteredColour;
  parseStream(o.stream, s);
  parseColouring(o.colouring, c);
  window.setStream(s.kind, s.camera);
  window.setCloudColouring(c);
  window.show();

  int exitCode = 0;
  if (screenshot) {
    // Wait for the requested frame, give the views a moment to paint, then save and quit.
    QObject::connect(&window, &MainWindow::frameShown, &window, [&](int index) {
      if (index < o.frame && o.frame < window.frameCount()) {
        window.frameBrowser()->setCurrentFrame(o.frame);
        return;
      }
      auto shoot = [&] {
        QTimer::singleShot(400, &window, [&] {
          if (!window.saveScreenshot(o.screenshot)) {
            std::fprintf(stderr, "tofworkbench: cannot write %s\n", qPrintable(o.screenshot));
            exitCode = 1;
          } else {
            std::printf("tofworkbench: wrote %s\n", qPrintable(o.screenshot));
          }
          app.quit();
        });
      };
      // A big frame's colour is registered in the background: the picture waits for it.
      if (window.colourRegistrationPending())
        QObject::connect(&window, &MainWindow::colourRegistered, &window, shoot, Qt::SingleShotConnection);
      else
        shoot();
    });
    QObject::connect(&window, &MainWindow::openFailed, &window, [&](const QString& message) {
      std::fprintf(stderr, "tofworkbench: %s\n", qPrintable(message));
      exitCode = 1;
      app.quit();
    });
    if (!o.demo && o.path.isEmpty()) {
      QTimer::singleShot(400, &window, [&] {
        exitCode = window.saveScreenshot(o.screenshot) ? 0 : 1;
        app.quit();
      });
    }
  }
  if (o.demo)
    QTimer::singleShot(0, &window, [&window] { window.openDemo(); });
  else if (!o.path.isEmpty())
    QTimer::singleShot(0, &window, [&window, &o] {
      if (window.openPath(o.path) && o.frame > 0) window.frameBrowser()->setCurrentFrame(o.frame);
    });
  const int rc = app.exec();
  return exitCode != 0 ? exitCode : rc;
}

}  // namespace tof::workbench
