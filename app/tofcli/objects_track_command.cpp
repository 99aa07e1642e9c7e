// tofcli objects track MODEL RECORDING: recognition on the first frame, then CamShift tracking of
// every object through the recording, re-detection when a track is lost (core/objects/tracking.h);
// the tracks as CSV and/or JSON.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "app/tofcli/cli_common.h"
#include "app/tofcli/frame_source.h"
#include "app/tofcli/segmentation_options.h"
#include "core/error/errors.h"
#include "core/importers/import_plan.h"
#include "core/io/recording.h"
#include "core/objects/object_model_file.h"
#include "core/objects/tracking.h"
#include "core/serial/atomic_file.h"

namespace tofcli {
namespace {

namespace ob = tof::objects;

}  // namespace

void registerObjectTrackCommand(CLI::App* objects) {
  struct Args {
    std::string model, recording, csv, json, format = "auto";
    int threads = 2, maxFrames = 0, redetectEvery = -1, maxLost = -1, colourCamera = 0;
    double lostMass = -1, depthMargin = -1;
    bool quiet = false, noNewTracks = false;
    SegmentationArgs segmentation;
  };
  auto a = std::make_shared<Args>();
  CLI::App* c = objects->add_subcommand("track", "Recognise the objects of the first frame, then track them through the recording (CamShift)");
  c->add_option("model", a->model, "Model file (tofcli objects train), or 'none' to track without classes")->required();
  c->add_option("recording", a->recording, "Recording folder or import source")->required();
  c->add_option("--format", a->format, "Import format when RECORDING is not a recording folder (as tofcli import --format)")->capture_default_str();
  c->add_option("--csv", a->csv,
                "Tracks as CSV: frame,time,id,class,confidence,box_x,box_y,box_w,box_h,centroid_x,centroid_y,centroid_z, the three "
                "principal axes (axis0_x..axis2_z), state (tracked, redetected, lost), points, quality; one row per live track and "
                "frame, box and pose empty when lost");
  c->add_option("--json", a->json, "Tracks as JSON (tofworkbench.object-tracks: the summary, per frame its tracks and events)");
  c->add_option("--max-frames", a->maxFrames, "Track the first N frames only (0: all)")->check(CLI::Range(0, 10000000))->capture_default_str();
  c->add_option("--redetect-every", a->redetectEvery, "While a track is lost, segment + recognise every N frames (default 5)")
      ->check(CLI::Range(1, 100000));
  c->add_option("--max-lost", a->maxLost, "A track lost this many frames ends (default 15)")->check(CLI::Range(0, 100000));
  c->add_option("--lost-mass", a->lostMass, "Lost when the back-projection mass falls below this share of its reference (default 0.25)")
      ->check(CLI::Range(0.0, 1.0));
  c->add_option("--depth-margin", a->depthMargin, "Depth band: the object's depth extent plus this margin (m, default 0.04)")
      ->check(CLI::Range(0.001, 2.0));
  c->add_option("--colour-camera", a->colourCamera, "The rig's colour camera the colour histograms come from")
      ->check(CLI::Range(0, 16))
      ->capture_default_str();
  c->add_flag("--no-new-tracks", a->noNewTracks, "Objects found by re-detection that no track holds do not start tracks");
  addSegmentationOptions(c, a->segmentation, true);
  addThreadsOption(c, a->threads);
  c->add_flag("-q,--quiet", a->quiet, "No progress on stderr");
  c->footer("Each track follows one object by CamShift on a back-projection of its colour histogram (hue, and dark / grey / bright\n"
            "for colourless pixels) times a depth band around its predicted depth times the table's height band; its pose is\n"
            "the centroid and principal axes of the window's points in the bands. Lost (window collapsed, mass or points too\n"
            "few, centroid jump): segmentation + recognition look for it again and re-associate by class and 3D distance.\n"
            "Example:\n"
            "  tofcli synth --kind object-track --track-objects 3 --track-leaving --frames 60 -o track\n"
            "  tofcli objects train views -o m.json && tofcli objects track m.json track --csv tracks.csv");
  c->callback([a] {
    if (a->csv.empty() && a->json.empty()) throw tof::InvalidArgumentError("objects track: give --csv and/or --json");
    if (!a->csv.empty()) checkWritable(a->csv);
    if (!a->json.empty()) checkWritable(a->json);
    ThreadLimit limit(a->threads);
    ob::SegmentationSettings seg = segmentationSettings(a->segmentation);
    ob::TrackerSettings ts;
    if (a->redetectEvery > 0) ts.redetectEvery = a->redetectEvery;
    if (a->maxLost >= 0) ts.maxLostFrames = a->maxLost;
    if (a->lostMass >= 0) ts.lostMass = a->lostMass;
    if (a->depthMargin > 0) ts.depthMargin = a->depthMargin;
    ts.colourCamera = seg.colourCamera = a->colourCamera;
    ts.startNewTracks = !a->noNewTracks;
    ts.validate();
    std::shared_ptr<const ob::ObjectClassifier> classifier;
    if (a->model != "none") classifier = std::make_shared<const ob::ObjectClassifier>(ob::readObjectModel(a->model).classifier);
    const FrameSource frames(a->recording, a->format, true);
    const int count = a->maxFrames > 0 ? std::min(a->maxFrames, frames.count()) : frames.count();
    if (count < 1) throw tof::BadInputError(a->recording, "the recording has no frame to track");
    tof::JobControl job;
    job.progress = stderrProgress(a->quiet);
    double readMs = 0;
    const auto frameAt = [&](int i) {
      const auto t0 = std::chrono::steady_clock::now();
      tof::io::Frame f = frames.frame(i);
      readMs += 1000 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return f;
    };
    ob::TrackingRun run;
    try {
      run = ob::trackRecording(frameAt, count, frames.rig(), classifier, seg, ts, job);
    } catch (const tof::InvalidArgumentError& e) {
      throw tof::BadInputError(a->recording, e.what());
    }
    if (!a->csv.empty()) tof::serial::writeFileAtomic(a->csv, ob::tracksToCsv(run));
    if (!a->json.empty()) tof::serial::writeFileAtomic(a->json, ob::tracksToJson(run));
    for (const ob::FrameTracks& f : run.frames)
      for (const std::string& e : f.events) std::printf("frame %d: %s\n", f.frame, e.c_str());
    const ob::TrackSummary& s = run.summary;
    const int tracked = s.frames - 1;
    const double trackMs = tracked > 0 ? s.trackMs / tracked : 0.0;
    std::printf("%d track(s) over %d frame(s): %d lost, %d re-detection(s), %d ended; segmentation + recognition on %d frame(s), "
                "%.2f ms each; tracking %.2f ms a frame (%.0f frames/s; reading frames %.2f ms a frame)%s%s%s%s\n",
                s.tracks, s.frames, s.lost, s.redetections, s.ended, s.detections, s.detections > 0 ? s.detectMs / s.detections : 0.0,
                trackMs, trackMs > 0 ? 1000.0 / trackMs : 0.0, readMs / count, a->csv.empty() ? "" : "; wrote ", a->csv.c_str(),
                a->json.empty() ? "" : "; wrote ", a->json.c_str());
    if (!run.note.empty()) std::printf("note: %s\n", run.note.c_str());
  });
}

}  // namespace tofcli
