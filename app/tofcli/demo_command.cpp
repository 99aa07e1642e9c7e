// tofcli demo: creates (or checks) the demo project the workbench opens with --demo.
#include <cstdio>

#include "app/tofcli/cli_common.h"
#include "core/synth/demo_project.h"

namespace tofcli {

void registerDemo(CLI::App& app) {
  struct Options {
    std::string dir;
    bool quiet = false;
    int threads = 0;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("demo", "Create the demo project (synthetic table-top and checkerboard recordings)");
  cmd->add_option("-d,--dir", opt->dir, "Project folder (default: $TOFWORKBENCH_DEMO_DIR or ~/.local/share/tofworkbench/demo)");
  cmd->add_flag("-q,--quiet", opt->quiet, "No progress on stderr");
  addThreadsOption(cmd, opt->threads);
  cmd->callback([opt] {
    ThreadLimit limit(opt->threads);
    tof::JobControl job;
    job.progress = stderrProgress(opt->quiet);
    const std::string dir = opt->dir.empty() ? tof::synth::defaultDemoFolder() : opt->dir;
    std::printf("demo project: %s\n", tof::synth::ensureDemoProject(dir, job).c_str());
  });
}

}  // namespace tofcli
