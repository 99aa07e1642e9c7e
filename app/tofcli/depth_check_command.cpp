// tofcli depth-check: ToF depth against the board planes of a calibrated rig, and a fitted
// distance-dependent correction.
#include <cmath>
#include <cstdio>

#include "app/tofcli/cli_common.h"
#include "core/calib/depth_check.h"
#include "core/error/errors.h"
#include "core/imaging/colour_map.h"
#include "core/io/image_io.h"

namespace tofcli {

void registerDepthCheck(CLI::App& app) {
  struct Options {
    std::string recording, rig, out, heatmap, board = "9x6";
    double squareMm = 40;
    int degree = 2, camera = 0, threads = 0;
    bool quiet = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("depth-check", "Compare ToF depth with the board planes a calibrated colour camera sees");
  cmd->footer(
      "For every checkerboard view the colour camera's corners give the board's plane; the ToF depths inside\n"
      "the board are compared with it. Prints the offset per distance, fits a polynomial of measured depth,\n"
      "and with -o writes the rig with that correction (recordings using it then read corrected depth).");
  cmd->add_option("recording", o->recording, "Checkerboard recording folder")->required();
  cmd->add_option("--rig", o->rig, "Calibrated rig JSON (default: the recording's own calibration)");
  cmd->add_option("--board", o->board, "Inner corners, COLSxROWS")->capture_default_str();
  cmd->add_option("--square", o->squareMm, "Square size in mm")->check(CLI::Range(1.0, 500.0))->capture_default_str();
  cmd->add_option("--degree", o->degree, "Degree of the correction polynomial")->check(CLI::Range(0, 4))->capture_default_str();
  cmd->add_option("--camera", o->camera, "Colour camera whose corners define the planes")->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--heatmap", o->heatmap, "Write the per-pixel mean residual as a PNG (blue short, red long, +-2 cm)");
  cmd->add_option("-o,--out", o->out, "Write the rig with the fitted correction here");
  cmd->add_flag("-q,--quiet", o->quiet, "No progress on stderr");
  addThreadsOption(cmd, o->threads);
  cmd->callback([o] {
    ThreadLimit limit(o->threads);
    const tof::calib::CheckerboardSpec spec = parseBoard(o->board, o->squareMm);
    tof::Rig rig = tof::readRig(o->rig.empty() ? o->recording + "/calibration.json" : o->rig);
    tof::JobControl job;
    job.progress = stderrProgress(o->quiet);
    const tof::calib::DepthCheckResult r =
        tof::calib::checkToFDepth(o->recording, rig, spec, o->degree, static_cast<size_t>(o->camera), job);
    std::printf("%d views, %ld ToF pixels on boards (weighted by amplitude squared)\n", r.views, r.samples);
    std::printf("  distance   offset    RMS       pixels\n");
    for (const auto& b : r.bins)
      std::printf("  %.2f m   %+6.1f mm  %5.1f mm  %ld\n", b.distance, 1000 * b.meanOffset, 1000 * b.rms, b.samples);
    std::printf("before: mean %+.2f mm, RMS %.2f mm\nafter:  mean %+.2f mm, RMS %.2f mm\ncorrection (subtract, z in m):",
                1000 * r.meanBefore, 1000 * r.rmsBefore, 1000 * r.meanAfter, 1000 * r.rmsAfter);
    for (size_t k = 0; k < r.correction.size(); ++k) std::printf(" %+.6g z^%zu", r.correction[k], k);
    std::printf("\n");
    if (!o->heatmap.empty()) {
      tof::io::writeImageAtomic(o->heatmap, tof::imaging::renderDepth(r.meanResidual, {-0.02, 0.02}, cv::Vec3b(40, 40, 40)));
      std::printf("wrote %s\n", o->heatmap.c_str());
    }
    if (!o->out.empty()) {
      rig.tofDepthCorrection = r.correction;
      tof::writeRig(rig, o->out);
      std::printf("wrote the rig with the correction to %s\n", o->out.c_str());
    }
  });
}

}  // namespace tofcli
