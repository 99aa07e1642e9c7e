// tofcli import: recordings from sensors and public datasets into recording format v1.
#include <cstdio>
#include <sstream>

#include "app/tofcli/cli_common.h"
#include "core/error/errors.h"
#include "core/importers/import_plan.h"

namespace tofcli {
namespace {

struct ImportArgs {
  std::string source, out, format = "auto", intrinsicsFile, intrinsics, classFile, name;
  std::string depth, amplitude, confidence, colour, labels;
  double maxGapMs = 20, depthScale = 0, fps = 30;
  int maxFrames = 0;
  bool byIndex = false, radial = false, dryRun = false, overwrite = false, quiet = false;
};

tof::Intrinsics parseIntrinsics(const std::string& text) {
  std::istringstream s(text);
  tof::Intrinsics k;
  char c1 = 0, c2 = 0, c3 = 0;
  if (!(s >> k.fx >> c1 >> k.fy >> c2 >> k.cx >> c3 >> k.cy) || c1 != ',' || c2 != ',' || c3 != ',' || !(k.fx > 0) ||
      !(k.fy > 0))
    throw tof::InvalidArgumentError("--fx-fy-cx-cy expects four numbers \"fx,fy,cx,cy\" in pixels, got \"" + text + "\"");
  return k;
}

void run(const ImportArgs& a) {
  tof::importers::ImportOptions o;
  o.format = a.format;
  o.maxTimeGapS = a.maxGapMs / 1000.0;
  if (a.depthScale > 0) o.depthScale = a.depthScale;
  o.depthPattern = a.depth;
  o.amplitudePattern = a.amplitude;
  o.confidencePattern = a.confidence;
  o.radialDistance = a.radial;
  o.colourPattern = a.colour;
  o.labelPattern = a.labels;
  o.matchByIndex = a.byIndex;
  o.intrinsicsFile = a.intrinsicsFile;
  if (!a.intrinsics.empty()) o.intrinsics = parseIntrinsics(a.intrinsics);
  o.classFile = a.classFile;
  o.framesPerSecond = a.fps;
  o.maxFrames = a.maxFrames;
  o.name = a.name;
  const tof::importers::ImportPlan plan = tof::importers::planImport(a.source, o);
  std::fputs(tof::importers::describePlan(plan).c_str(), stdout);
  // Decode the first frame now: a wrong convention shows before anything is written.
  const tof::io::Frame first = tof::importers::loadImportedFrame(plan, 0);
  const int valid = tof::io::countValidDepth(first.depth);
  std::printf("first frame: %d of %d depth pixels valid\n", valid, first.depth.rows * first.depth.cols);
  if (a.dryRun) return;
  if (a.out.empty()) throw tof::InvalidArgumentError("give -o OUTPUT (the recording folder to write), or --dry-run");
  checkWritable(a.out);
  tof::importers::importRecording(plan, a.out, a.overwrite, {stderrProgress(a.quiet), nullptr});
  std::printf("wrote %s (%zu frames)\n", a.out.c_str(), plan.frames.size());
}

}  // namespace

void registerImport(CLI::App& app) {
  auto a = std::make_shared<ImportArgs>();
  std::string formats, ids = "auto";
  for (const auto& f : tof::importers::importFormats()) {
    formats += "\n  " + f.id + ": " + f.description;
    ids += ", " + f.id;
  }
  CLI::App* cmd = app.add_subcommand(
      "import", "Import a recording from a sensor's or dataset's files into recording format v1. Formats (default: "
                "detected):" + formats);
  cmd->add_option("source", a->source, "folder (or a PCD file, or an Azure Kinect .mkv recording) to import")->required();
  cmd->add_option("-o,--output", a->out, "recording folder to write (written only when every frame converted)");
  cmd->add_option("--format", a->format, ids)->capture_default_str();
  cmd->add_option("--max-gap-ms", a->maxGapMs, "TUM: largest depth-colour time gap that still pairs them")->capture_default_str();
  cmd->add_option("--depth-scale", a->depthScale, "metres per unit of 16-bit depth (default: the format's, mm for images)");
  cmd->add_option("--depth", a->depth, "image folders: depth file pattern, '*' marks the frame part (\"depth/*.png\")");
  cmd->add_option("--amplitude", a->amplitude, "amplitude / IR file pattern");
  cmd->add_option("--confidence", a->confidence, "confidence file pattern (ToF cameras that write one)");
  cmd->add_flag("--radial", a->radial, "depth images hold distance along each pixel's ray (SwissRanger, pmd), not z");
  cmd->add_option("--colour,--color", a->colour, "colour file pattern");
  cmd->add_option("--labels", a->labels, "label image pattern (palette PNG or 8/16-bit class indices)");
  cmd->add_option("--classes", a->classFile, "class names of label values: JSON {\"255\": \"apple\"} or lines \"255 apple\"");
  cmd->add_flag("--by-index", a->byIndex, "pair streams by position after sorting, not by name");
  cmd->add_option("--intrinsics", a->intrinsicsFile,
                  "intrinsics file: Open3D JSON, Azure Kinect calibration.json, PCL grabber XML, 3x3 K text, rig JSON");
  cmd->add_option("--fx-fy-cx-cy", a->intrinsics, "depth camera intrinsics in pixels, \"fx,fy,cx,cy\"");
  cmd->add_option("--fps", a->fps, "frame rate for timestamps when the source has none")->capture_default_str();
  cmd->add_option("--max-frames", a->maxFrames, "import only the first N frames (0: all)");
  cmd->add_option("--name", a->name, "recording name (default: the source folder's)");
  cmd->add_flag("--dry-run", a->dryRun, "show what would be imported, write nothing");
  cmd->add_flag("--overwrite", a->overwrite, "replace an existing recording at OUTPUT");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress on stderr");
  cmd->callback([a] { run(*a); });
}

}  // namespace tofcli
