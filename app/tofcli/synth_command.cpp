// tofcli synth: writes a synthetic recording with ground truth.
#include <chrono>
#include <cstdio>
#include <string>

#include "app/tofcli/cli_common.h"
#include "core/error/errors.h"
#include "core/synth/generator.h"

namespace tofcli {
namespace {

/// "640x480" -> 640, 480; InvalidArgumentError naming the option otherwise (the sizes themselves
/// are checked by SynthSettings::validate).
void parseTofSize(const std::string& text, int& width, int& height) {
  const size_t x = text.find_first_of("xX");
  try {
    size_t used = 0;
    if (x != std::string::npos && x > 0 && x + 1 < text.size()) {
      width = std::stoi(text.substr(0, x), &used);
      if (used == x) {
        const std::string h = text.substr(x + 1);
        height = std::stoi(h, &used);
        if (used == h.size()) return;
      }
    }
  } catch (const std::exception&) {
  }
  throw tof::InvalidArgumentError("--tof-size '" + text + "' is not WIDTHxHEIGHT (176x144, 640x480 or 1280x720)");
}

}  // namespace

void registerSynth(CLI::App& app) {
  struct Options {
    std::string out, kind = "object-mix", board = "9x6", depth = "float32", tofSize = "176x144", lighting = "1";
    int frames = 30, threads = 0, trackObjects = 2;
    std::uint64_t seed = 1;
    double squareMm = 40, intervalMs = 100;
    bool overwrite = false, noNoise = false, quiet = false, trackLeaving = false, trackMerging = false;
    std::vector<double> distance{0.9, 1.3};
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("synth", "Render a synthetic ToF + colour recording with ground-truth labels");
  cmd->footer(
      "Scene kinds:\n"
      "  object-views   one object (7 categories x 4 instances) at the table centre, yaw in 45-degree steps\n"
      "  object-mix     two or three objects at random places and yaws\n"
      "  checkerboard   a calibration board at varied poses (--board, --square)\n"
      "  tabletop-objects  three objects of 11 categories (the 7 above + bowl, bottle, can, ball; 4 instances\n"
      "                 each) at random places; slot j = 3 x frame + k shows category j % 11, instance (j / 11) % 4;\n"
      "                 per-object instance masks in instances/NNNNNN.png, listed in instances.json\n"
      "  object-track   one camera pose, 0..3 objects (--track-objects) sliding and turning across the table over the\n"
      "                 frames (--track-leaving: the last one slides out of view; --track-merging: the first two touch\n"
      "                 at mid-recording, then part); instance masks as tabletop-objects, and instances.json holds each\n"
      "                 object's visible-surface centroid, pixel count and pose per frame (the tracker's truth)\n"
      "--lighting 1|2|3 (daylight, dim evening light, artificial light at night: seed 002's three conditions)\n"
      "changes the colour images only; depth, amplitude, confidence and the scene are the same at every level.\n"
      "The rig is the built-in SR4000-like ToF camera with two 640x480 colour cameras; --tof-size 640x480 or\n"
      "1280x720 gives it a Kinect / Azure Kinect-like depth camera instead (colour camera 0's field of view).\n"
      "Output is recording format v1; the same settings and seed always give the same files.");
  cmd->add_option("-o,--out", opt->out, "Recording folder to create")->required();
  cmd->add_option("-k,--kind", opt->kind, "Scene kind")
      ->check(CLI::IsMember({"object-views", "object-mix", "checkerboard", "tabletop-objects", "object-track"}))
      ->capture_default_str();
  cmd->add_option("-n,--frames", opt->frames, "Number of frames")->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("-s,--seed", opt->seed, "Random seed (same seed, same recording)")->capture_default_str();
  cmd->add_option("--board", opt->board, "Checkerboard inner corners, COLSxROWS")->capture_default_str();
  cmd->add_option("--square", opt->squareMm, "Checkerboard square size in mm")->check(CLI::Range(5.0, 200.0))->capture_default_str();
  cmd->add_option("--depth-encoding", opt->depth, "float32 (lossless TIFF, metres) or mm16 (16-bit PNG, millimetres)")
      ->check(CLI::IsMember({"float32", "mm16"}))
      ->capture_default_str();
  cmd->add_option("--interval-ms", opt->intervalMs, "ToF frame period in ms")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--camera-distance", opt->distance, "Tabletop scenes: rig-to-table distance range in m, MIN,MAX")
      ->delimiter(',')
      ->expected(2)
      ->capture_default_str();
  cmd->add_option("--tof-size", opt->tofSize, "ToF camera resolution WxH: 176x144 (SR4000-like), 640x480 or 1280x720")
      ->capture_default_str();
  cmd->add_option("--lighting", opt->lighting, "Colour cameras' light: 1 (daylight), 2 (dim), 3 (night, tungsten); or the names")
      ->capture_default_str();
  cmd->add_option("--track-objects", opt->trackObjects, "object-track: moving objects")->check(CLI::Range(0, 3))->capture_default_str();
  cmd->add_flag("--track-leaving", opt->trackLeaving, "object-track: the last object slides out of the camera's view");
  cmd->add_flag("--track-merging", opt->trackMerging, "object-track: the first two objects slide together, touch, and part");
  cmd->add_flag("--no-noise", opt->noNoise, "Exact depths and colours (no sensor noise)");
  cmd->add_flag("--overwrite", opt->overwrite, "Replace an existing recording at --out");
  cmd->add_flag("-q,--quiet", opt->quiet, "No progress on stderr");
  addThreadsOption(cmd, opt->threads);
  cmd->callback([opt] {
    tof::synth::SynthSettings s;
    s.kind = tof::synth::parseSceneKind(opt->kind);
    s.frames = opt->frames;
    s.seed = opt->seed;
    s.frameIntervalS = opt->intervalMs / 1000.0;
    const tof::calib::CheckerboardSpec board = parseBoard(opt->board, opt->squareMm);
    s.board.innerCols = board.cols;
    s.board.innerRows = board.rows;
    s.board.square = board.square;
    s.depthEncoding = opt->depth == "mm16" ? tof::io::DepthEncoding::Uint16PngMm : tof::io::DepthEncoding::Float32Tiff;
    s.tof.noise = !opt->noNoise;
    s.cameraDistanceMin = opt->distance[0];
    s.cameraDistanceMax = opt->distance[1];
    parseTofSize(opt->tofSize, s.tofWidth, s.tofHeight);
    s.lighting = tof::synth::parseLightingLevel(opt->lighting);
    s.trackObjects = opt->trackObjects;
    s.trackLeaving = opt->trackLeaving;
    s.trackMerging = opt->trackMerging;
    ThreadLimit limit(opt->threads);
    tof::JobControl job;
    job.progress = stderrProgress(opt->quiet);
    const auto t0 = std::chrono::steady_clock::now();
    tof::synth::writeSyntheticRecording(s, opt->out, job, opt->overwrite);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("wrote %d frames (%s, %dx%d ToF, seed %llu, lighting %d) to %s in %.1f s\n", s.frames, opt->kind.c_str(), s.tofWidth,
                s.tofHeight, static_cast<unsigned long long>(s.seed), s.lighting, opt->out.c_str(), secs);
  });
}

}  // namespace tofcli
