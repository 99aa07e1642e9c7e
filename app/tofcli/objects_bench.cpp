// tofcli bench objects: table plane + object components per frame, ours beside PCL's organized
// pipeline (OrganizedMultiPlaneSegmentation + OrganizedConnectedComponentSegmentation, as PCL's
// organized_segmentation_demo runs it) on the same clouds in the same run. Medians of --repeats.
#include "app/tofcli/objects_bench.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/geometry/point_cloud.h"
#include "core/importers/import_plan.h"
#include "core/objects/detection_match.h"
#include "core/objects/object_model_file.h"
#include "core/objects/tracking.h"
#include "core/objects/pcl_segmentation.h"
#include "core/objects/plane_fit.h"
#include "core/objects/segmentation.h"
#include "core/synth/generator.h"
#include "core/synth/instance_truth.h"
#include "core/synth/synthetic_rig.h"

namespace tofcli {
namespace {

using Clock = std::chrono::steady_clock;
namespace obj = tof::objects;

double msOf(const std::function<void()>& fn) {
  const auto t0 = Clock::now();
  fn();
  return 1000 * std::chrono::duration<double>(Clock::now() - t0).count();
}

/// CPU time of the whole process (all threads), seconds.
double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

struct Case {
  std::string name;
  tof::Rig rig;
  std::vector<tof::io::Frame> frames;
  std::vector<cv::Mat> instances;  // synthetic: instance truth per frame
  std::vector<obj::Plane> tables;  // synthetic: the table (world z = 0) in the ToF frame
};

/// Angle (degrees) and offset (mm) between a fitted plane and the true one.
void planeError(const obj::Plane& fitted, const obj::Plane& truth, std::vector<double>& deg, std::vector<double>& mm) {
  if (!fitted.found()) return;
  deg.push_back(std::acos(std::clamp(static_cast<double>(fitted.normal.dot(truth.normal)), -1.0, 1.0)) * 180.0 / 3.14159265358979);
  mm.push_back(1000.0 * std::abs(static_cast<double>(fitted.d - truth.d)));
}

Case syntheticCase(int width, int frames) {
  Case c;
  c.rig = tof::synth::syntheticRig();
  if (width == 640) c.rig.tof = tof::CameraModel("tof-640", 640, 480, c.rig.colour[0].camera.intrinsics(), {});
  c.name = "synthetic " + std::to_string(c.rig.tof.width()) + "x" + std::to_string(c.rig.tof.height());
  tof::synth::Renderer renderer(c.rig);
  tof::synth::SynthSettings s;
  s.kind = tof::synth::SceneKind::ObjectMix;
  s.seed = 7;
  s.frames = frames;
  for (int i = 0; i < frames; ++i) {
    c.frames.push_back(tof::synth::renderFrame(renderer, s, i));
    const tof::synth::Scene scene = tof::synth::makeScene(s, i);
    c.instances.push_back(tof::synth::renderInstances(scene, c.rig.tof));
    const Eigen::Isometry3d tofFromWorld = scene.worldFromTof.inverse();
    obj::Plane table;
    table.normal = (tofFromWorld.linear() * Eigen::Vector3d::UnitZ()).cast<float>();
    table.d = static_cast<float>(-table.normal.cast<double>().dot(tofFromWorld.translation()));
    c.tables.push_back(table);
  }
  return c;
}

}  // namespace

void benchObjects(int repeats, const std::string& uwFolder) {
  std::printf("\n== objects per frame: table plane + components (ours, colour crops off) beside PCL's organized pipeline "
              "(integral-image normals + OrganizedMultiPlaneSegmentation + OrganizedConnectedComponentSegmentation with "
              "EuclideanClusterComparator, the organized_segmentation_demo's settings); medians over frames x %d repeats\n",
              repeats);
  std::vector<Case> cases;
  if (!uwFolder.empty()) {
    try {
      tof::importers::ImportOptions o;
      o.format = "washington";
      o.maxFrames = 10;
      const tof::importers::ImportPlan plan = tof::importers::planImport(uwFolder, o);
      Case c;
      c.rig = plan.info.rig;
      for (int i = 0; i < static_cast<int>(plan.frames.size()); ++i) c.frames.push_back(tof::importers::loadImportedFrame(plan, i));
      c.name = "real UW table_1 640x480 (" + std::to_string(c.frames.size()) + " frames)";
      cases.push_back(std::move(c));
    } catch (const std::exception& e) {
      std::printf("(no real frames: %s)\n", e.what());
    }
  }
  cases.push_back(syntheticCase(640, 4));
  cases.push_back(syntheticCase(176, 8));

  struct Variant {
    const char* name;
    obj::PlaneMethod plane;
    obj::ComponentMethod comp;
    bool colour = false;
  };
  const std::vector<Variant> variants = {{"ours RANSAC + plane grid (seed 001)", obj::PlaneMethod::Ransac, obj::ComponentMethod::PlaneGrid},
                                         {"ours 3DRHT + plane grid (seed 001)", obj::PlaneMethod::Rhough, obj::ComponentMethod::PlaneGrid},
                                         {"ours RANSAC + organized components", obj::PlaneMethod::Ransac, obj::ComponentMethod::OrganizedComponents},
                                         {"ours closest point + watershed (seed 002)", obj::PlaneMethod::Ransac, obj::ComponentMethod::ClosestPoint},
                                         {"ours PCL SAC plane + plane grid", obj::PlaneMethod::PclRansac, obj::ComponentMethod::PlaneGrid},
                                         {"ours RANSAC + plane grid + colour crops", obj::PlaneMethod::Ransac, obj::ComponentMethod::PlaneGrid, true}};
  std::printf("ms: median wall time per frame; +cloud: with the back-projection; cpu: mean CPU time per frame, all threads\n");
  std::printf("%-34s %-44s %9s %9s %9s   %s\n", "frames", "method", "ms", "+cloud", "cpu ms",
              "objects / frame (synthetic: precision, recall at mask IoU 0.5; table plane error, medians)");
  for (const Case& c : cases) {
    std::vector<cv::Mat> clouds;
    std::vector<double> tBack;
    for (const auto& f : c.frames) {
      cv::Mat pts;
      for (int r = 0; r < repeats; ++r) tBack.push_back(msOf([&] { pts = tof::geometry::backProject(f.depth, c.rig.tof); }));
      clouds.push_back(pts);
    }
    const double back = median(tBack);
    double oursBest = 1e9;
    for (const Variant& v : variants) {
      obj::SegmentationSettings s;
      s.plane = v.plane;
      s.components = v.comp;
      s.colourCrops = v.colour;
      std::vector<double> t;
      double objects = 0;
      obj::MatchCount m;
      std::vector<double> deg, mm;
      const double cpu0 = cpuSeconds();
      for (size_t i = 0; i < c.frames.size(); ++i) {
        obj::FrameObjects fo;
        for (int r = 0; r < repeats; ++r) t.push_back(msOf([&] { fo = obj::segmentCloud(clouds[i], c.frames[i], c.rig, s); }));
        objects += static_cast<double>(fo.objects.size());
        if (!c.instances.empty()) m += obj::matchMasks(fo.labels, c.instances[i], 0.5, 50);
        if (!c.tables.empty() && v.comp != obj::ComponentMethod::ClosestPoint) planeError(fo.plane, c.tables[i], deg, mm);
      }
      const double ms = median(t), cpu = 1000 * (cpuSeconds() - cpu0) / static_cast<double>(t.size());
      if (v.plane != obj::PlaneMethod::PclRansac && v.comp != obj::ComponentMethod::ClosestPoint && !v.colour) oursBest = std::min(oursBest, ms);
      char quality[160] = "";
      if (!c.instances.empty()) std::snprintf(quality, sizeof quality, "  P %.2f R %.2f", m.precision(), m.recall());
      if (!deg.empty())
        std::snprintf(quality + std::strlen(quality), sizeof quality - std::strlen(quality), "  table %.2f deg %.1f mm", median(deg), median(mm));
      std::printf("%-34s %-44s %9.2f %9.2f %9.2f   %.1f%s\n", c.name.c_str(), v.name, ms, ms + back, cpu,
                  objects / static_cast<double>(c.frames.size()), quality);
    }
    // PCL's organized pipeline on the same clouds.
    // The demo's sizes (planes of 10000 points, clusters of 1000 at 640x480) scaled to the frame.
    obj::PclOrganizedSettings ps;
    const double scale = static_cast<double>(c.rig.tof.width()) * c.rig.tof.height() / (640.0 * 480.0);
    ps.minPlaneInliers = static_cast<unsigned>(10000 * scale), ps.minClusterPoints = static_cast<unsigned>(1000 * scale);
    std::vector<double> t, tn, tp, tc;
    double clusters = 0;
    obj::MatchCount m;
    const double cpu0 = cpuSeconds();
    for (size_t i = 0; i < c.frames.size(); ++i) {
      obj::PclOrganizedResult r;
      for (int k = 0; k < repeats; ++k) {
        t.push_back(msOf([&] { r = obj::pclOrganizedSegmentation(clouds[i], ps); }));
        tn.push_back(r.normalsMs), tp.push_back(r.planesMs), tc.push_back(r.clustersMs);
      }
      clusters += r.clusters;
      if (!c.instances.empty()) {
        cv::Mat l16;
        r.labels.convertTo(l16, CV_16UC1);
        m += obj::matchMasks(l16, c.instances[i], 0.5, 50);
      }
    }
    const double cpu = 1000 * (cpuSeconds() - cpu0) / static_cast<double>(t.size());
    std::vector<double> deg, mm;
    for (size_t i = 0; i < c.tables.size(); ++i) planeError(obj::pclOrganizedSegmentation(clouds[i], ps).plane, c.tables[i], deg, mm);
    char quality[160] = "";
    if (!c.instances.empty()) std::snprintf(quality, sizeof quality, "  P %.2f R %.2f", m.precision(), m.recall());
    if (!deg.empty())
      std::snprintf(quality + std::strlen(quality), sizeof quality - std::strlen(quality), "  largest plane %.2f deg %.1f mm", median(deg), median(mm));
    std::printf("%-34s %-44s %9.2f %9.2f %9.2f   %.1f%s  (normals %.2f, planes %.2f, clusters %.2f ms; %.1fx ours' fastest)\n", c.name.c_str(),
                "PCL organized multi-plane + connected comp.", median(t), median(t) + back, cpu, clusters / static_cast<double>(c.frames.size()),
                quality, median(tn), median(tp), median(tc), median(t) / oursBest);
    // The planes alone.
    std::vector<double> tr, th, tpcl;
    obj::SegmentationSettings s, sh;
    sh.plane = obj::PlaneMethod::Rhough;
    for (const cv::Mat& pts : clouds)
      for (int k = 0; k < repeats; ++k) {
        std::string why;
        tr.push_back(msOf([&] { obj::fitPlane(pts, s, why); }));
        th.push_back(msOf([&] { obj::fitPlane(pts, sh, why); }));
        tpcl.push_back(msOf([&] { obj::pclRansacPlane(pts, s, why); }));
      }
    std::printf("%-34s plane alone: ours RANSAC %.2f ms, ours 3DRHT %.2f ms, PCL SACSegmentation %.2f ms (every %dth pixel); "
                "back-projection %.2f ms\n", c.name.c_str(), median(tr), median(th), median(tpcl), s.planeSampleStep, back);
  }
}

void benchTracking(int repeats, const std::string& uwFolder, const std::string& modelFile) {
  std::printf("\n== tracking per frame (ObjectTracker::update: back-projection, CamShift, pose, checks; frames in memory) beside "
              "segmentation and segmentation + recognition per frame (a re-detection's cost); medians over frames x %d repeats\n",
              repeats);
  std::shared_ptr<const obj::ObjectClassifier> classifier;
  if (!modelFile.empty()) classifier = std::make_shared<const obj::ObjectClassifier>(obj::readObjectModel(modelFile).classifier);
  struct Frames {
    std::string name;
    tof::Rig rig;
    std::vector<tof::io::Frame> frames;
  };
  std::vector<Frames> cases;
  {
    tof::synth::SynthSettings s;
    s.kind = tof::synth::SceneKind::ObjectTrack;
    s.frames = 20, s.seed = 1, s.trackObjects = 3, s.tofWidth = 640, s.tofHeight = 480;
    Frames c;
    c.rig = tof::synth::synthRecordingInfo(s).rig;
    c.name = "synthetic object-track 640x480, 3 objects";
    const tof::synth::Renderer renderer(c.rig, s.tof);
    for (int i = 0; i < s.frames; ++i) c.frames.push_back(tof::synth::renderFrame(renderer, s, i));
    cases.push_back(std::move(c));
  }
  if (!uwFolder.empty()) {
    try {
      tof::importers::ImportOptions o;
      o.format = "washington";
      o.maxFrames = 30;
      const tof::importers::ImportPlan plan = tof::importers::planImport(uwFolder, o);
      Frames c;
      c.rig = plan.info.rig;
      for (int i = 0; i < static_cast<int>(plan.frames.size()); ++i) c.frames.push_back(tof::importers::loadImportedFrame(plan, i));
      c.name = "real UW table_1 640x480 (" + std::to_string(c.frames.size()) + " frames, camera moving)";
      cases.push_back(std::move(c));
    } catch (const std::exception& e) {
      std::printf("(no real frames: %s)\n", e.what());
    }
  }
  for (const Frames& c : cases) {
    std::vector<double> track, segment, recognise;
    int redetections = 0, lost = 0, tracks = 0;
    for (int r = 0; r < repeats; ++r) {
      obj::ObjectTracker tracker(obj::TrackerSettings{}, obj::SegmentationSettings{}, classifier);
      tracker.start(c.frames[0], c.rig);
      for (size_t i = 1; i < c.frames.size(); ++i) {
        const obj::FrameTracks f = tracker.update(c.frames[i], c.rig);
        track.push_back(f.trackMs);
      }
      redetections = tracker.summary().redetections, lost = tracker.summary().lost, tracks = tracker.summary().tracks;
      for (const tof::io::Frame& f : c.frames) {
        obj::FrameObjects fo;
        segment.push_back(msOf([&] { fo = obj::segmentObjects(f, c.rig, obj::SegmentationSettings{}); }));
        if (classifier)
          recognise.push_back(segment.back() + msOf([&] {
            for (const auto& o : fo.objects) classifier->classify(o);
          }));
      }
    }
    const double t = median(track);
    std::printf("%-58s tracking %7.2f ms a frame (%6.0f frames/s; %d tracks, %d lost, %d re-detections, re-detection time not included) | "
                "segmentation %7.2f ms",
                c.name.c_str(), t, t > 0 ? 1000.0 / t : 0.0, tracks, lost, redetections, median(segment));
    if (classifier) std::printf(" | segmentation + recognition %7.2f ms (%s)", median(recognise), modelFile.c_str());
    std::printf("\n");
  }
}

}  // namespace tofcli
