// tofcli: ToF Workbench without a display. Every subcommand has --help.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <functional>
#include <string>

#include "app/tofcli/cli_common.h"
#include "app/tofcli/version.h"
#include "core/error/errors.h"
#include "core/memory/allocator.h"

int main(int argc, char** argv) {
  tof::memory::keepFreedFrameBuffers();
  CLI::App app{"tofcli: ToF Workbench on the command line (synthetic data, recordings, projects, calibration, forests)", "tofcli"};
  app.set_version_flag("--version", std::function<std::string()>(tofcli::versionText));
  app.require_subcommand(1);
  tofcli::registerSynth(app);
  tofcli::registerRecordingCommands(app);
  tofcli::registerImport(app);
  tofcli::registerExport(app);
  tofcli::registerProject(app);
  tofcli::registerModels(app);
  tofcli::registerModelInfo(app);
  tofcli::registerLabels(app);
  tofcli::registerDemo(app);
  tofcli::registerCalibrate(app);
  tofcli::registerApplyRig(app);
  tofcli::registerDepthCheck(app);
  tofcli::registerForestBench(app);
  tofcli::registerForestCommands(app);
  tofcli::registerSweep(app);
  tofcli::registerBench(app);
  tofcli::registerExperiment(app);
  tofcli::registerObjects(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; usage mistakes exit 2, as for most command-line tools.
    const int rc = app.exit(e);
    return rc == 0 ? 0 : (dynamic_cast<const CLI::RuntimeError*>(&e) ? rc : 2);
  } catch (const tof::CancelledError&) {
    std::fprintf(stderr, "tofcli: cancelled; nothing was written\n");
    return 130;
  } catch (const tof::Error& e) {
    std::fprintf(stderr, "tofcli: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tofcli: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}
