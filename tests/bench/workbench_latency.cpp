// The workbench's interactive loop, timed through the real window: strokes are painted with
// mouse events on the 2D view in Live mode, and each is timed from the release of the button to
// the moment the retrained forest's prediction is on screen (stroke committed -> features ready
// -> forest retrained -> posterior of the visible frame drawn). A 2 ms heartbeat timer on the
// GUI thread records the longest gap between its ticks: how long the GUI was ever blocked.
//
// A benchmark, not a test: it prints figures and asserts nothing about time. Run it with
//   xvfb-run -a -s "-screen 0 1600x1000x24" build/ci/tests/tof_workbench_latency [--tof-size 640x480] [--large-frames]
// By default it paints on the demo project (176x144). --tof-size 640x480 (or 1280x720; or the
// environment variable TOF_LATENCY_TOF_SIZE) makes a project from a synthetic recording of that
// ToF size instead (the demo's tabletop settings) and scales the strokes, the brush and the
// labelled-pixel budget to its grid. --large-frames switches the spec's large-frame geometry on
// (FeatureSpec::largeFrames above 50,000 pixels, default spacings) whatever the preset says.
//
// --scrub N steps through N frames instead (issue 19 item 5): each frame asked for as the frame
// browser's next-frame does, timed from the request to its picture drawn in the 2D view (the
// view's paint after the frame is shown) and in the 3D view (its window's render), and to its
// colour registered. --colour-size WxH renders the synthetic recording's colour cameras at that
// size (3840x2160: 4K, cropped to its aspect from the rig's 640x480 cameras' field of view);
// --from-recording DIR makes the N frames from an existing recording's frames instead (an
// imported Azure Kinect capture), their colour resized to --colour-size if given (intrinsics
// scaled with it); --stream depth|colour|registered chooses what the 2D view shows; --labels
// scrubs with the Labels panel open and every other frame labelled (the labels overlay composed
// over each frame's picture);
// --screenshot FILE saves the window after the scrub;
// --distinct K writes K frames of the scrub recording and hard-links them to the N of --scrub (a
// long recording made in seconds: 20,000 frames of 640x480 in K frames' disk space), --every S
// steps S frames at a time, and --memory-limit MIB sets the workbench's memory setting (Settings
// > frames kept in memory, restored at the end) before the project opens; the scrub then also
// prints the process's peak resident memory (VmHWM) against that limit (issue 21 item 5);
// --write-recording DIR only writes that recording (4K synthetic frames take tens of seconds
// each to render: make them once, then scrub them with --from-recording DIR).
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QElapsedTimer>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <QWindow>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <map>
#include <string>
#include <vector>

#include "app/workbench/main_window.h"
#include "core/io/recording.h"
#include "core/memory/allocator.h"
#include "core/project/project.h"
#include "core/project/project_setup.h"
#include "core/serial/atomic_file.h"
#include "core/synth/generator.h"
#include "core/synth/objects.h"
#include "core/synth/renderer.h"
#include "widgets/views/point_cloud_view.h"
#include <opencv2/imgproc.hpp>
#include "widgets/browser/frame_browser.h"
#include "widgets/labelling/label_panel.h"
#include "widgets/views/frame_image_view.h"
#include "tests/core/resource/resident.h"

using tof::workbench::MainWindow;

namespace {

/// Colour camera `k` seen at `width` x `height`: the same horizontal field of view, cropped (or
/// padded) vertically to the new aspect; pixel centres scaled as OpenCV's resize places them.
tof::CameraModel colourCameraAt(const tof::CameraModel& k, int width, int height, bool crop) {
  const tof::Intrinsics& in = k.intrinsics();
  const double s = static_cast<double>(width) / k.width();
  const double sy = crop ? s : static_cast<double>(height) / k.height();
  const double dy = crop ? 0.5 * (k.height() - height / s) : 0.0;  // rows cut at the top
  return tof::CameraModel(k.name(), width, height,
                          tof::Intrinsics{in.fx * s, in.fy * sy, (in.cx + 0.5) * s - 0.5, (in.cy - dy + 0.5) * sy - 0.5}, k.distortion());
}

/// A recording of `frames` frames for scrubbing: the synthetic tabletop at a ToF size with its
/// colour cameras rendered at `colourW` x `colourH` (0: the rig's 640x480), or the frames of
/// `from` in turn (5 fps), their colour resized to `colourW` x `colourH` if given.
void writeScrubRecording(const std::string& rec, const std::string& from, int tofW, int tofH, int colourW, int colourH, int frames) {
  if (!from.empty()) {
    const tof::io::RecordingReader src(from);
    tof::io::RecordingInfo info = src.info();
    if (colourW > 0)
      for (auto& c : info.rig.colour) c.camera = colourCameraAt(c.camera, colourW, colourH, false);
    tof::io::RecordingWriter writer(rec, info);
    std::vector<tof::io::Frame> source;
    for (int i = 0; i < src.frameCount(); ++i) source.push_back(src.readFrame(i));
    for (int i = 0; i < frames; ++i) {
      tof::io::Frame f = source[static_cast<size_t>(i % src.frameCount())];
      f.tofTimestampNs = 200000000LL * i;
      for (size_t c = 0; c < f.colour.size(); ++c) {
        if (colourW > 0) {
          cv::Mat big;
          cv::resize(f.colour[c], big, cv::Size(colourW, colourH), 0, 0, cv::INTER_CUBIC);
          f.colour[c] = big;
        }
        f.colourTimestampNs[c] = f.tofTimestampNs;
      }
      writer.addFrame(f);
    }
    writer.commit();
    return;
  }
  tof::synth::SynthSettings s;
  s.kind = tof::synth::SceneKind::ObjectMix;
  s.frames = frames;
  s.seed = 7;
  s.tofWidth = tofW;
  s.tofHeight = tofH;
  if (colourW <= 0) {
    tof::synth::writeSyntheticRecording(s, rec);
    return;
  }
  tof::io::RecordingInfo info = tof::synth::synthRecordingInfo(s);
  for (auto& c : info.rig.colour) c.camera = colourCameraAt(c.camera, colourW, colourH, true);
  const tof::synth::Renderer renderer(info.rig, s.tof);
  tof::io::RecordingWriter writer(rec, info);
  for (int i = 0; i < frames; ++i) writer.addFrame(tof::synth::renderFrame(renderer, s, i));
  writer.commit();
}

/// Makes the recording at `rec` (of `distinct` frames) `frames` frames long: frame i's files are
/// hard links to frame i % distinct's (copies where the file system has no hard links), its
/// timestamps continue the first ones' rate.
void lengthenRecording(const std::string& rec, int distinct, int frames) {
  namespace fs = std::filesystem;
  for (const auto& sub : fs::directory_iterator(rec)) {
    if (!sub.is_directory()) continue;
    for (int j = 0; j < distinct; ++j)
      for (const char* ext : {".png", ".tiff", ".exr", ".jpg", ".bin"}) {
        const fs::path from = sub.path() / tof::io::frameFileName(j, ext);
        if (!fs::exists(from)) continue;
        for (int i = j + distinct; i < frames; i += distinct) {
          const fs::path to = sub.path() / tof::io::frameFileName(i, ext);
          std::error_code ec;
          fs::create_hard_link(from, to, ec);
          if (ec) fs::copy_file(from, to);
        }
      }
  }
  const std::string manifest = (fs::path(rec) / tof::io::recordingManifestName()).string();
  nlohmann::json j = nlohmann::json::parse(tof::serial::readFileBytes(manifest));
  const nlohmann::json first = j["frames"];
  const long long period = first.size() > 1 ? first[1][0].get<long long>() - first[0][0].get<long long>() : 33333333LL;
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < frames; ++i) {
    const nlohmann::json& like = first[static_cast<size_t>(i % distinct)];
    nlohmann::json row = nlohmann::json::array();
    for (const auto& t : like) row.push_back(t.get<long long>() - like[0].get<long long>() + period * i);
    rows.push_back(row);
  }
  j["frames"] = rows;
  j["frame_count"] = frames;
  tof::serial::writeFileAtomic(manifest, j.dump());
}

/// A project around a synthetic tabletop recording of `width` x `height` ToF pixels (the demo's
/// tabletop settings, three frames; or writeScrubRecording's), made as File > New Project and Add
/// Recording make it.
std::string makeLargeProject(const std::string& folder, int width, int height, int frames = 3, const std::string& from = {},
                             int colourW = 0, int colourH = 0, int distinct = 0) {
  tof::project::Project p = tof::project::createProject(folder, "latency " + std::to_string(width) + "x" + std::to_string(height),
                                                        tof::synth::tabletopClasses());
  const std::string rec = folder + "/recordings/tabletop";
  const bool linked = distinct > 0 && distinct < frames;
  writeScrubRecording(rec, from, width, height, colourW, colourH, linked ? distinct : frames);
  if (linked) lengthenRecording(rec, distinct, frames);
  tof::project::addRecording(p, rec);
  return folder;
}

/// Times every event the GUI thread delivers at the outermost level: what it was doing in a long
/// gap (a paint of the whole window, a training's result, a stroke's mouse move ...).
class TimedApplication : public QApplication {
 public:
  using QApplication::QApplication;
  bool measuring = false;
  struct Slow {
    int count = 0;
    double longest = 0, total = 0;
  };
  std::map<std::string, Slow> slow;  // events over 15 ms, by receiver and event type
  // When the 2D view and the 3D view's window last finished drawing (ns on `clock`).
  QObject* imageView = nullptr;
  QObject* cloudWindow = nullptr;
  QElapsedTimer clock;
  qint64 imagePainted = 0, cloudRendered = 0;

  bool notify(QObject* receiver, QEvent* e) override {
    if (receiver && (receiver == imageView || receiver == cloudWindow) &&
        (e->type() == QEvent::Paint || e->type() == QEvent::UpdateRequest || e->type() == QEvent::Expose)) {
      const bool image = receiver == imageView;
      const bool r = notifyTimed(receiver, e);
      (image ? imagePainted : cloudRendered) = clock.nsecsElapsed();
      return r;
    }
    return notifyTimed(receiver, e);
  }

 private:
  bool notifyTimed(QObject* receiver, QEvent* e) {
    if (depth_ > 0 || !measuring) {
      ++depth_;
      const bool r = QApplication::notify(receiver, e);
      --depth_;
      return r;
    }
    ++depth_;
    QElapsedTimer t;
    t.start();
    const int type = e->type();  // the event may be gone after delivery
    std::string what = receiver->metaObject()->className();
    if (!receiver->objectName().isEmpty()) what += " '" + receiver->objectName().toStdString() + "'";
    const bool r = QApplication::notify(receiver, e);
    --depth_;
    const double ms = static_cast<double>(t.nsecsElapsed()) / 1e6;
    if (ms > 15) {
      Slow& s = slow[what + ", event " + std::to_string(type)];
      ++s.count, s.total += ms, s.longest = std::max(s.longest, ms);
    }
    return r;
  }
  int depth_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  tof::memory::keepFreedFrameBuffers();  // as the workbench starts (app/tofworkbench/main.cpp)
  TimedApplication app(argc, argv);
  app.setProperty("tof_no_dialogs", true);
  int tofWidth = 176, tofHeight = 144;
  bool largeFrames = false;
  int scrubFrames = 0;  // > 0: only time stepping through a recording of that many frames
  int colourW = 0, colourH = 0;
  std::string from, streamName = "depth", writeTo;  // --write-recording: only write the scrub recording there
  bool withLabels = false;  // --labels: scrub with the Labels panel open (the overlay composed over each frame)
  std::string screenshot;   // --screenshot FILE: the window after the scrub, its colour registered
  int distinct = 0, every = 1, memoryLimitMiB = 0;  // --distinct K, --every S, --memory-limit MIB
  std::string size = std::getenv("TOF_LATENCY_TOF_SIZE") ? std::getenv("TOF_LATENCY_TOF_SIZE") : "";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--tof-size") && i + 1 < argc) size = argv[++i];
    else if (!std::strcmp(argv[i], "--large-frames")) largeFrames = true;
    else if (!std::strcmp(argv[i], "--scrub") && i + 1 < argc) scrubFrames = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--colour-size") && i + 1 < argc) {
      if (std::sscanf(argv[++i], "%dx%d", &colourW, &colourH) != 2 || colourW < 16 || colourH < 16) {
        std::fprintf(stderr, "--colour-size '%s' is not WIDTHxHEIGHT\n", argv[i]);
        return 2;
      }
    } else if (!std::strcmp(argv[i], "--from-recording") && i + 1 < argc) from = argv[++i];
    else if (!std::strcmp(argv[i], "--write-recording") && i + 1 < argc) writeTo = argv[++i];
    else if (!std::strcmp(argv[i], "--stream") && i + 1 < argc) streamName = argv[++i];
    else if (!std::strcmp(argv[i], "--labels")) withLabels = true;
    else if (!std::strcmp(argv[i], "--screenshot") && i + 1 < argc) screenshot = argv[++i];
    else if (!std::strcmp(argv[i], "--distinct") && i + 1 < argc) distinct = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--every") && i + 1 < argc) every = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--memory-limit") && i + 1 < argc) memoryLimitMiB = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr,
                   "usage: %s [--tof-size 176x144|640x480|1280x720] [--large-frames] [--scrub FRAMES [--colour-size WxH] "
                   "[--from-recording DIR] [--write-recording DIR] [--stream depth|colour|registered] [--labels] [--screenshot FILE] "
                   "[--distinct K] [--every S] [--memory-limit MIB]]\n",
                   argv[0]);
      return 2;
    }
  }
  if (!from.empty()) {  // the ToF size is the recording's
    try {
      const tof::io::RecordingReader src(from);
      tofWidth = src.rig().tof.width(), tofHeight = src.rig().tof.height();
      size.clear();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "cannot read --from-recording %s: %s\n", from.c_str(), e.what());
      return 2;
    }
  }
  if (distinct < 0 || every < 1 || (memoryLimitMiB != 0 && (memoryLimitMiB < 512 || memoryLimitMiB > (1 << 20)))) {
    std::fprintf(stderr, "--distinct must be 0 or more, --every 1 or more, --memory-limit 512 to 1048576 MiB (the workbench's range)\n");
    return 2;
  }
  if (!size.empty() && std::sscanf(size.c_str(), "%dx%d", &tofWidth, &tofHeight) != 2) {
    std::fprintf(stderr, "--tof-size '%s' is not WIDTHxHEIGHT\n", size.c_str());
    return 2;
  }
  if (!writeTo.empty()) {  // made once, scrubbed by later runs with --from-recording
    try {
      writeScrubRecording(writeTo, from, tofWidth, tofHeight, colourW, colourH, std::max(3, scrubFrames));
      return 0;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "cannot write %s: %s\n", writeTo.c_str(), e.what());
      return 2;
    }
  }
  const bool demo = tofWidth == 176 && tofHeight == 144 && from.empty() && colourW == 0;
  QTemporaryDir dir;
  qputenv("TOFWORKBENCH_DEMO_DIR", dir.filePath("demo").toUtf8());
  std::string projectFolder = dir.filePath("demo").toStdString();
  if (!demo) {
    try {
      QElapsedTimer made;
      made.start();
      projectFolder =
          makeLargeProject(dir.filePath("large").toStdString(), tofWidth, tofHeight, std::max(3, scrubFrames), from, colourW, colourH, distinct);
      if (withLabels && scrubFrames > 0) {
        // Every other frame (and the last) labelled, as in a project being labelled: its middle third of rows
        // with the first class, so that the overlay has pixels to compose.
        const tof::project::Project p = tof::project::loadProject(projectFolder);
        cv::Mat labels(tofHeight, tofWidth, CV_16UC1, cv::Scalar(0));
        labels.rowRange(tofHeight / 3, 2 * tofHeight / 3).setTo(p.classes.classes().front().id);
        const int frames = std::max(3, scrubFrames);
        for (int f = 0; f < frames; f += 2) tof::project::saveLabels(p, p.recordings[0].id, f, labels);
        tof::project::saveLabels(p, p.recordings[0].id, frames - 1, labels);  // the last one, which the screenshot shows
      }
      std::printf("made a %dx%d project%s in %.1f s\n", tofWidth, tofHeight,
                  colourW ? (" (colour " + std::to_string(colourW) + "x" + std::to_string(colourH) + ")").c_str() : "",
                  static_cast<double>(made.elapsed()) / 1000);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "cannot make the %dx%d project: %s\n", tofWidth, tofHeight, e.what());
      return 2;
    }
  }
  MainWindow w;
  w.resize(1400, 860);
  w.show();
  if (!QTest::qWaitForWindowExposed(&w)) return 1;
  // --memory-limit: the user's setting, put back however the bench ends
  struct RestoredLimit {
    MainWindow& w;
    int mib;
    ~RestoredLimit() {
      if (mib) w.setMemoryLimitMiB(mib);
    }
  } restoredLimit{w, memoryLimitMiB ? w.memoryLimitMiB() : 0};
  if (memoryLimitMiB) w.setMemoryLimitMiB(memoryLimitMiB);
  {
    QSignalSpy shown(&w, &MainWindow::frameShown);
    if (demo) w.openDemo();
    else if (!w.openPath(QString::fromStdString(projectFolder))) return 1;
    if (shown.isEmpty() && !shown.wait(300000)) return 1;  // a project's first frame may be shown at once
  }
  w.selectRecording(0);
  w.setStream(tof::workbench::Stream::Depth);
  if (scrubFrames > 0) {
    // Scrubbing: each frame in turn as next-frame asks for it, timed from the request to the
    // frame shown (frameShown), to its picture drawn in the 2D view and in the 3D view (the
    // first paint of each after it was shown) and to its colour registered onto the grid
    // (colourRegistered; for large frames in the background), twice over (the second pass
    // mostly from the frame cache), with the longest GUI-thread stall (heartbeat every 2 ms).
    if (streamName == "colour") w.setStream(tof::workbench::Stream::Colour, 0);
    else if (streamName == "registered") w.setStream(tof::workbench::Stream::RegisteredColour);
    else if (streamName != "depth") {
      std::fprintf(stderr, "--stream '%s' is not depth, colour or registered\n", streamName.c_str());
      return 2;
    }
    if (withLabels) w.openLabelling();
    app.imageView = w.imageView();
    app.cloudWindow = w.cloudView()->renderWindow();
    QElapsedTimer& clock = app.clock;
    clock.start();
    qint64 last = clock.nsecsElapsed(), worst = 0;
    QTimer beat;
    beat.setInterval(2);
    QObject::connect(&beat, &QTimer::timeout, [&] {
      const qint64 now = clock.nsecsElapsed();
      worst = std::max(worst, now - last);
      last = now;
    });
    const int n = std::min(scrubFrames, w.frameCount());
    // Memory: the peak resident set (VmHWM) from here, after the open, to the end of the scrub
    const bool peakReset = tof::test::resetPeakResident();
    const double atOpenMiB = static_cast<double>(tof::test::statusBytes("VmRSS")) / (1 << 20);
    app.measuring = true;  // what the GUI thread spends more than 15 ms on
    auto stats = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      char text[96];
      if (v.empty()) return std::string("-");
      std::snprintf(text, sizeof text, "median %.1f, 90%% %.1f, max %.1f", v[v.size() / 2], v[std::min(v.size() - 1, v.size() * 9 / 10)],
                    v.back());
      return std::string(text);
    };
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<double> shownMs, drawnMs, cloudMs, colourMs;
      int over100 = 0;
      worst = 0;
      last = clock.nsecsElapsed();
      beat.start();
      for (int i = pass == 0 ? 1 : 0; i < n; i += every) {
        QSignalSpy shown(&w, &MainWindow::frameShown), colour(&w, &MainWindow::colourRegistered);
        const qint64 t0 = clock.nsecsElapsed();
        w.frameBrowser()->setCurrentFrame(i);
        qint64 shownAt = 0;
        auto isShown = [&] {
          for (const auto& args : shown)
            if (args.front().toInt() == i) return true;
          return false;
        };
        QElapsedTimer limit;
        limit.start();
        // Until frame i is shown and both views drew after it (the 3D view has no frame when
        // the recording has no depth to show: then the 2D view only).
        while (limit.elapsed() < 30000) {
          if (!shownAt && isShown()) shownAt = clock.nsecsElapsed();
          if (shownAt && app.imagePainted > shownAt && app.cloudRendered > shownAt) break;
          QCoreApplication::processEvents(QEventLoop::WaitForMoreEvents, 5);
        }
        if (!shownAt) return 1;
        shownMs.push_back(static_cast<double>(shownAt - t0) / 1e6);
        drawnMs.push_back(static_cast<double>(std::max(app.imagePainted, shownAt) - t0) / 1e6);
        cloudMs.push_back(static_cast<double>(std::max(app.cloudRendered, shownAt) - t0) / 1e6);
        if (std::max(drawnMs.back(), cloudMs.back()) > 100) ++over100;
        if (colour.isEmpty()) colour.wait(30000);
        colourMs.push_back(static_cast<double>(clock.nsecsElapsed() - t0) / 1e6);
      }
      beat.stop();
      std::printf("scrub %dx%d%s, stream %s, %s pass, %zu frames:\n", tofWidth, tofHeight,
                  colourW ? (" colour " + std::to_string(colourW) + "x" + std::to_string(colourH)).c_str() : "", streamName.c_str(),
                  pass == 0 ? "first" : "second", shownMs.size());
      std::printf("  request -> frame shown:        %s ms\n", stats(shownMs).c_str());
      std::printf("  request -> 2D picture drawn:   %s ms\n", stats(drawnMs).c_str());
      std::printf("  request -> 3D cloud rendered:  %s ms\n", stats(cloudMs).c_str());
      std::printf("  request -> colour registered:  %s ms\n", stats(colourMs).c_str());
      std::printf("  frames drawn later than 100 ms: %d; longest GUI-thread stall %.1f ms\n", over100, static_cast<double>(worst) / 1e6);
    }
    std::printf("memory: %d frames, every %d%s; the workbench's limit %d MiB; resident after the open %.0f MiB, peak while scrubbing "
                "%.0f MiB (VmHWM%s), at the end %.0f MiB\n",
                n, every, distinct > 0 && distinct < n ? (", " + std::to_string(distinct) + " distinct").c_str() : "", w.memoryLimitMiB(),
                atOpenMiB, static_cast<double>(tof::test::statusBytes("VmHWM")) / (1 << 20), peakReset ? " since the open" : " since the start",
                static_cast<double>(tof::test::statusBytes("VmRSS")) / (1 << 20));
    for (const auto& [what, slow] : app.slow)
      std::printf("  GUI thread over 15 ms: %s: %d time(s), longest %.1f ms, %.0f ms in all\n", what.c_str(), slow.count, slow.longest,
                  slow.total);
    if (!screenshot.empty()) {
      // What the user sees once the last frame settled: its colour, its cloud and its overlay
      // (composed in the background) arrived, the pyramid of what the 2D view shows made.
      QElapsedTimer settle;
      settle.start();
      while (settle.elapsed() < 3000 || ((w.cloudView()->cloudPending() || w.imageView()->pyramidPending()) && settle.elapsed() < 30000))
        QCoreApplication::processEvents(QEventLoop::WaitForMoreEvents, 20);
    }
    if (!screenshot.empty() && !w.saveScreenshot(QString::fromStdString(screenshot))) {
      std::fprintf(stderr, "cannot write the screenshot %s\n", screenshot.c_str());
      return 1;
    }
    return 0;
  }
  w.openLabelling();
  auto* panel = w.labelPanel();
  panel->findChild<QCheckBox*>("liveTraining")->setChecked(true);
  if (largeFrames) {
    tof::features::LargeFrameGeometry lf;
    lf.abovePixels = 50000;  // the large-frame choice above the SR4000's grid, default spacings
    panel->setLargeFrames(lf);
  }
  const std::string specNote = panel->featureSpec().largeFrames.appliesTo(tofWidth, tofHeight) ? "large frames on" : "large frames off";
  const tof::project::Project project = tof::project::loadProject(projectFolder);
  const tof::io::RecordingReader reader(project.recordingPath(project.recordings[0]));
  if (reader.rig().tof.width() != tofWidth || reader.rig().tof.height() != tofHeight) return 1;
  // Strokes, brush and the labelled-pixel budget scaled from the 176x144 grid.
  const double scale = tofWidth / 176.0;
  auto px = [scale](int v) { return static_cast<int>(std::lround(v * scale)); };

  // Heartbeat: the longest gap between 2 ms ticks is the longest time the GUI thread was busy.
  QElapsedTimer clock;
  clock.start();
  qint64 last = 0, worst = 0;
  bool measuring = false;
  const char* phase = "";
  std::map<std::string, int> stalls;  // gaps over 30 ms by what the GUI thread was doing
  std::map<std::string, qint64> worstIn;  // the longest gap in each of those
  QTimer heartbeat;
  heartbeat.setInterval(2);
  QObject::connect(&heartbeat, &QTimer::timeout, [&] {
    const qint64 now = clock.nsecsElapsed();
    if (measuring) {
      worst = std::max(worst, now - last);
      worstIn[phase] = std::max(worstIn[phase], now - last);
      if (now - last > 30000000) ++stalls[phase];
    }
    last = now;
  });
  heartbeat.start();

  auto* view = w.imageView();
  std::vector<std::pair<int, double>> samples;  // (labelled pixels, ms)
  int labelledBefore = 0;                       // on the frames painted earlier
  const int kMaxLabelled = static_cast<int>(std::lround(20000 * scale * scale));
  panel->setBrushRadius(px(4));
  for (int frame = 0; frame < 3; ++frame) {
    w.frameBrowser()->setCurrentFrame(frame);
    QTest::qWait(100);
    const cv::Mat truth = reader.readFrame(frame).groundTruth;
    // Strokes along rows, each over one class of the ground truth: where the user would paint.
    // Rows through objects first (a user labels the objects and some background around them,
    // then adds more), every 9th row.
    std::vector<int> rows;
    for (int pass = 0; pass < 2; ++pass)
      for (int y = px(8); y < truth.rows - px(8); y += px(9)) {
        bool object = false;
        for (int x = 0; x < truth.cols; ++x) object = object || truth.at<std::uint16_t>(y, x) > 1;
        if (object == (pass == 0)) rows.push_back(y);
      }
    bool firstOnFrame = true;  // the frame's colour and 3D cloud may still be on their way
    for (int y : rows) {
      if (labelledBefore + cv::countNonZero(w.labels()) >= kMaxLabelled) break;
      int x0 = px(6);
      while (x0 < truth.cols - px(12)) {
        const std::uint16_t c = truth.at<std::uint16_t>(y, x0);
        int x1 = x0;
        while (x1 < truth.cols - px(6) && truth.at<std::uint16_t>(y, x1) == c && x1 - x0 < px(40)) ++x1;
        if (c != 0 && x1 - x0 >= px(6)) {
          int row = 0;
          for (size_t i = 0; i < project.classes.size(); ++i)
            if (project.classes.classes()[i].id == c) row = static_cast<int>(i);
          panel->chooseClassRow(row);
          QSignalSpy trained(&w, &MainWindow::trainingFinished);
          last = clock.nsecsElapsed();
          measuring = app.measuring = true;
          phase = "press";
          QTest::mousePress(view, Qt::LeftButton, {}, view->imageToWidget(QPointF(x0 + px(2), y)).toPoint());
          phase = "move";
          QTest::mouseMove(view, view->imageToWidget(QPointF((x0 + x1) / 2, y)).toPoint());
          QTest::mouseMove(view, view->imageToWidget(QPointF(x1 - px(3), y)).toPoint());
          QElapsedTimer t;
          t.start();
          phase = "release";
          QTest::mouseRelease(view, Qt::LeftButton, {}, view->imageToWidget(QPointF(x1 - px(3), y)).toPoint());
          phase = firstOnFrame ? "event loop while training, a frame's first stroke" : "event loop while training";
          firstOnFrame = false;
          // Until the prediction that includes this stroke is drawn (a training started before
          // the stroke may finish first; Live mode then runs one more).
          bool ok = true;
          do ok = trained.wait(60000);
          while (ok && w.isTraining());
          if (!ok) break;
          if (!trained.back().front().toBool()) {  // e.g. only one class painted yet: nothing trained
            measuring = app.measuring = false;
            x0 = x1 + 1;
            continue;
          }
          samples.emplace_back(labelledBefore + cv::countNonZero(w.labels()), static_cast<double>(t.nsecsElapsed()) / 1e6);
          measuring = app.measuring = false;
        }
        x0 = x1 + 1;
      }
    }
    labelledBefore += cv::countNonZero(w.labels());
  }
  // Labelled pixels at each sample: count from the saved labels (all frames).
  int labelled = 0;
  for (int f = 0; f < reader.frameCount(); ++f)
    labelled += cv::countNonZero(tof::project::loadLabels(project, project.recordings[0].id, f, tofWidth, tofHeight));
  std::vector<double> ms;
  for (const auto& s : samples) ms.push_back(s.second);
  std::sort(ms.begin(), ms.end());
  if (ms.empty()) return 1;
  std::printf("%zu strokes in Live mode on %dx%d frames (preset %s, %s), %d labelled pixels at the end (3 frames)\n", ms.size(),
              tofWidth, tofHeight, panel->findChild<QComboBox*>("featurePreset")->currentText().toStdString().c_str(), specNote.c_str(),
              labelled);
  std::printf("stroke released -> retrained prediction drawn: median %.0f ms, 90th percentile %.0f ms, max %.0f ms\n",
              ms[ms.size() / 2], ms[ms.size() * 9 / 10], ms.back());
  const int k5 = static_cast<int>(std::lround(5000 * scale * scale));
  for (auto [lo, hi] : {std::pair{0, k5}, std::pair{k5, 2 * k5}, std::pair{2 * k5, kMaxLabelled + 1}}) {
    std::vector<double> bin;
    for (const auto& s : samples)
      if (s.first >= lo && s.first < hi) bin.push_back(s.second);
    std::sort(bin.begin(), bin.end());
    if (!bin.empty())
      std::printf("  %5d-%5d labelled pixels: %3zu strokes, median %.0f ms\n", lo, hi - 1, bin.size(), bin[bin.size() / 2]);
  }
  std::printf("longest GUI-thread stall while strokes were painted and trained: %.1f ms\n", static_cast<double>(worst) / 1e6);
  for (const auto& [what, n] : stalls) std::printf("  gaps over 30 ms during %s: %d\n", what.c_str(), n);
  for (const auto& [what, gap] : worstIn) std::printf("  longest during %s: %.1f ms\n", what.c_str(), static_cast<double>(gap) / 1e6);
  std::printf("events that kept the GUI thread over 15 ms (outermost delivery, wall time):\n");
  std::vector<std::pair<std::string, TimedApplication::Slow>> slow(app.slow.begin(), app.slow.end());
  std::sort(slow.begin(), slow.end(), [](const auto& a, const auto& b) { return a.second.total > b.second.total; });
  for (size_t i = 0; i < std::min<size_t>(slow.size(), 8); ++i)
    std::printf("  %3d x, longest %5.1f ms, %6.0f ms in all: %s\n", slow[i].second.count, slow[i].second.longest, slow[i].second.total,
                slow[i].first.c_str());
  std::printf("(the prediction is drawn when the training job completes; Live mode debounces strokes by 60 ms)\n");
  return 0;
}
