// tofcli bench: the per-pixel pipeline's speed, each figure beside its peer in the same run
// (PCL's normal and FPFH estimators), on frames of the synthetic rig. Medians of --repeats.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <functional>
#include <opencv2/core.hpp>
#include <random>

#include "app/tofcli/cli_common.h"
#include "app/tofcli/label_next_bench.h"
#include "app/tofcli/objects_bench.h"
#include "app/tofcli/recording_bench.h"
#include "core/error/errors.h"
#include "core/features/feature_cache.h"
#include "core/features/frame_features.h"
#include "core/forest/pixel_forest.h"
#include "core/geometry/fpfh.h"
#include "core/geometry/pcl_reference.h"
#include "core/geometry/point_cloud.h"
#include "core/geometry/surface.h"
#include "core/importers/import_plan.h"
#include "core/preprocess/preprocess.h"
#include "core/registration/registration.h"
#include "core/synth/generator.h"
#include "core/synth/synthetic_rig.h"

namespace tofcli {
namespace {

using Clock = std::chrono::steady_clock;

double medianMs(int repeats, const std::function<void()>& fn) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    fn();
    t.push_back(1000 * std::chrono::duration<double>(Clock::now() - t0).count());
  }
  std::nth_element(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(t.size() / 2), t.end());
  return t[t.size() / 2];
}

double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// Every `step`-th pixel of an organized cloud and the camera that sees it.
void subsample(const cv::Mat& points, const tof::CameraModel& cam, int step, cv::Mat& out, tof::CameraModel& outCam) {
  out.create((points.rows + step - 1) / step, (points.cols + step - 1) / step, CV_32FC3);
  for (int y = 0; y < out.rows; ++y)
    for (int x = 0; x < out.cols; ++x) out.at<cv::Vec3f>(y, x) = points.at<cv::Vec3f>(y * step, x * step);
  const auto& k = cam.intrinsics();
  outCam = tof::CameraModel(cam.name(), out.cols, out.rows, {k.fx / step, k.fy / step, k.cx / step, k.cy / step}, cam.distortion());
}

std::vector<tof::io::Frame> renderFrames(const tof::Rig& rig, tof::synth::SceneKind kind, int n, std::uint64_t seed) {
  tof::synth::Renderer renderer(rig);
  tof::synth::SynthSettings s;
  s.kind = kind;
  s.seed = seed;
  s.frames = n;
  std::vector<tof::io::Frame> frames;
  for (int i = 0; i < n; ++i) frames.push_back(tof::synth::renderFrame(renderer, s, i));
  return frames;
}

std::vector<tof::features::FrameFeatures> prepareAll(const std::vector<tof::io::Frame>& frames, const tof::Rig& rig,
                                                     const tof::features::FeatureSpec& spec) {
  std::vector<tof::features::FrameFeatures> out;
  for (const auto& f : frames) out.push_back(tof::features::prepareFrame(f, rig, spec, tof::preprocess::PreprocessSettings{}));
  return out;
}

std::vector<cv::Mat> truthOf(const std::vector<tof::io::Frame>& frames) {
  std::vector<cv::Mat> out;
  for (const auto& f : frames) out.push_back(f.groundTruth);
  return out;
}

void benchGeometry(int repeats) {
  const tof::Rig rig = tof::synth::syntheticRig();
  const tof::io::Frame frame = renderFrames(rig, tof::synth::SceneKind::ObjectMix, 1, 2)[0];
  const cv::Mat full = tof::geometry::backProject(frame.depth, rig.tof);
  std::printf("\n== geometry per frame (object-mix frame, table at about 1 m), radius 0.07 m\n");
  std::printf("%-10s %-42s %9s  %s\n", "cloud", "method", "ms", "median normal angle to exact");
  for (int step : {1, 2}) {
    cv::Mat pts;
    tof::CameraModel cam;
    subsample(full, rig.tof, step, pts, cam);
    const std::string size = std::to_string(pts.cols) + "x" + std::to_string(pts.rows);
    tof::geometry::SurfaceSettings exact, fast;
    fast.neighbourhood = tof::geometry::Neighbourhood::IntegralImage;
    tof::geometry::SurfaceGeometry ge, gf;
    const double te = medianMs(repeats, [&] { ge = tof::geometry::computeSurface(pts, cam, exact); });
    const double tf = medianMs(repeats, [&] { gf = tof::geometry::computeSurface(pts, cam, fast); });
    cv::Mat nk, ni;
    const double tk = medianMs(std::max(1, repeats / 2), [&] { nk = tof::geometry::pclNormals(pts, tof::geometry::PclNormalMethod::KdTreeRadius, 0.07); });
    const double ti = medianMs(repeats, [&] { ni = tof::geometry::pclNormals(pts, tof::geometry::PclNormalMethod::IntegralImage, 0.07); });
    std::printf("%-10s %-42s %9.2f  -\n", size.c_str(), "ours exact sphere: normals+curv+I1..I3+R", te);
    std::printf("%-10s %-42s %9.2f  %.2f deg\n", size.c_str(), "ours integral image: normals+curv+I1..I3+R", tf,
                tof::geometry::medianNormalAngleDeg(ge.normals, gf.normals));
    std::printf("%-10s %-42s %9.2f  %.2f deg   (ours exact is %.1fx faster)\n", size.c_str(), "PCL NormalEstimationOMP kd-tree (normals)",
                tk, tof::geometry::medianNormalAngleDeg(ge.normals, nk), tk / te);
    std::printf("%-10s %-42s %9.2f  %.2f deg   (time ratio PCL / ours integral %.2f; PCL's gives normals only)\n", size.c_str(),
                "PCL IntegralImageNormalEstimation (normals)", ti, tof::geometry::medianNormalAngleDeg(ge.normals, ni), ti / tf);
  }
  tof::geometry::SurfaceGeometry g = tof::geometry::computeSurface(full, rig.tof, {});
  for (int step : {1, 2}) {
    cv::Mat ours, pcl;
    const double to = medianMs(repeats, [&] { ours = tof::geometry::computeFpfh(full, g.normals, rig.tof, 0.07, step); });
    const double tp = medianMs(std::max(1, repeats / 2), [&] { pcl = tof::geometry::computeFpfhPcl(full, g.normals, 0.07, step); });
    double diff = 0, worst = 0;
    int rows = 0;
    for (int i = 0; i < ours.rows; ++i)
      if (std::isfinite(ours.at<float>(i, 0)) && std::isfinite(pcl.at<float>(i, 0))) {
        const double d = cv::norm(ours.row(i), pcl.row(i), cv::NORM_L1);
        diff += d, worst = std::max(worst, d), ++rows;
      }
    const std::string size = std::to_string((full.cols + step - 1) / step) + "x" + std::to_string((full.rows + step - 1) / step);
    std::printf("%-10s %-42s %9.2f  (%.1fx faster than PCL; L1 difference of 300: mean %.4f, largest %.3f)\n", size.c_str(),
                "ours FPFH 0.07 m, organized search", to, tp / to, rows ? diff / rows : 0.0, worst);
    std::printf("%-10s %-42s %9.2f\n", size.c_str(), "PCL FPFHEstimationOMP 0.07 m (kd-tree)", tp);
  }
}

/// A ToF camera of the colour camera's field of view at 640x480, or its 1280x720 crop at twice the
/// focal length (the synthetic rig's ToF camera is 176x144).
tof::CameraModel largeTof(const tof::Rig& rig, int width) {
  return tof::synth::tofCameraOfSize(rig, width, width == 640 ? 480 : 720);
}

/// Median, 90th percentile and mean of the L1 differences of two FPFH matrices' rows where both
/// are known; `rowOf` maps a row of `a` to its row in `b` (-1: none).
struct L1Summary {
  double median = 0, p90 = 0, mean = 0;
  int rows = 0;
};
L1Summary fpfhL1(const cv::Mat& a, const cv::Mat& b, const std::function<int(int)>& rowOf) {
  std::vector<double> d;
  for (int i = 0; i < a.rows; ++i) {
    const int j = rowOf(i);
    if (j < 0 || !std::isfinite(a.at<float>(i, 0)) || !std::isfinite(b.at<float>(j, 0))) continue;
    d.push_back(cv::norm(a.row(i), b.row(j), cv::NORM_L1));
  }
  L1Summary s;
  s.rows = static_cast<int>(d.size());
  if (d.empty()) return s;
  for (double v : d) s.mean += v / static_cast<double>(d.size());
  std::sort(d.begin(), d.end());
  s.median = d[d.size() / 2], s.p90 = d[d.size() * 9 / 10];
  return s;
}

/// Median normal angle between two geometries on the pixels of every `step`-th row and column
/// where both have a normal.
double medianAngleOnGrid(const cv::Mat& a, const cv::Mat& b, int step) {
  cv::Mat sa((a.rows + step - 1) / step, (a.cols + step - 1) / step, CV_32FC3), sb(sa.size(), CV_32FC3);
  for (int y = 0; y < sa.rows; ++y)
    for (int x = 0; x < sa.cols; ++x) sa.at<cv::Vec3f>(y, x) = a.at<cv::Vec3f>(y * step, x * step), sb.at<cv::Vec3f>(y, x) = b.at<cv::Vec3f>(y * step, x * step);
  return tof::geometry::medianNormalAngleDeg(sa, sb);
}

/// Large frames (issue 19): the surface and FPFH as the default spec evaluates them above
/// largeFrames.abovePixels, beside today's evaluation (the exact sphere at every pixel, FPFH on the
/// subsampling grid) and PCL, on synthetic 640x480 and 1280x720 frames and, where the data is
/// there, a real 640x480 Kinect frame.
void benchLargeGeometry(int repeats, const std::string& realFolder, const tof::features::LargeFrameGeometry& choice) {
  tof::features::FeatureSpec spec = tof::features::presetSpec("texture-depth-0.1");
  spec.largeFrames = choice;
  const auto& lf = spec.largeFrames;
  std::printf("\n== geometry of large frames, radius 0.07 m: the large-frame choice %s (surface lattice %.3f m on the "
              "subsampling grid of %d, FPFH lattice %.3f m) beside the exact evaluation and PCL\n",
              tof::features::largeFrameParts(lf).c_str(), lf.surfaceSpacing, spec.subsampling, lf.fpfhSpacing);
  struct Case {
    std::string name;
    cv::Mat points;
    tof::CameraModel camera;
  };
  std::vector<Case> cases;
  for (int width : {640, 1280}) {
    tof::Rig rig = tof::synth::syntheticRig();
    rig.tof = largeTof(rig, width);
    const tof::io::Frame f = renderFrames(rig, tof::synth::SceneKind::ObjectMix, 1, 2)[0];
    const tof::preprocess::PreprocessResult pre = tof::preprocess::preprocessDepth(f.depth, f.amplitude, rig.tof, {});
    cases.push_back({"synthetic " + std::to_string(width) + "x" + std::to_string(rig.tof.height()), tof::geometry::backProject(pre.depth, rig.tof), rig.tof});
  }
  if (!realFolder.empty()) {
    try {
      tof::importers::ImportOptions o;
      o.format = "washington";
      const tof::importers::ImportPlan plan = tof::importers::planImport(realFolder, o);
      const tof::io::Frame f = tof::importers::loadImportedFrame(plan, 0);
      const tof::preprocess::PreprocessResult pre = tof::preprocess::preprocessDepth(f.depth, f.amplitude, plan.info.rig.tof, {});
      cases.push_back({"real UW " + std::to_string(f.depth.cols) + "x" + std::to_string(f.depth.rows), tof::geometry::backProject(pre.depth, plan.info.rig.tof),
                       plan.info.rig.tof});
    } catch (const std::exception& e) {
      std::printf("(no real frame: %s)\n", e.what());
    }
  }
  for (const Case& c : cases) {
    const int step = spec.subsampling;
    tof::geometry::SurfaceSettings exact = spec.surface, wide = spec.surface, integral = spec.surface;
    wide.maxWindowHalf = 400;  // the whole sphere at any depth (the exact sphere's window is capped at 61 pixels)
    integral.neighbourhood = tof::geometry::Neighbourhood::IntegralImage;
    tof::geometry::SurfaceEvaluation chosen, latticeAll, referenceGrid;
    chosen.latticeSpacing = latticeAll.latticeSpacing = lf.surfaceSpacing;
    chosen.step = lf.depthOnGrid ? step : 1;
    referenceGrid.step = 4 * step;  // the references on a sparser grid (the whole sphere is slow at this size)
    tof::geometry::SurfaceGeometry gc, ga, gi, ge, gw, gtoday;
    const double tc = medianMs(repeats, [&] { gc = tof::geometry::computeSurface(c.points, c.camera, spec.surface, chosen); });
    const double ta = medianMs(repeats, [&] { ga = tof::geometry::computeSurface(c.points, c.camera, spec.surface, latticeAll); });
    const double ti = medianMs(repeats, [&] { gi = tof::geometry::computeSurface(c.points, c.camera, integral); });
    const double tt = medianMs(1, [&] { gtoday = tof::geometry::computeSurface(c.points, c.camera, exact); });
    ge = tof::geometry::computeSurface(c.points, c.camera, exact, referenceGrid);
    gw = tof::geometry::computeSurface(c.points, c.camera, wide, referenceGrid);
    cv::Mat np;
    const double tp = medianMs(repeats, [&] { np = tof::geometry::pclNormals(c.points, tof::geometry::PclNormalMethod::IntegralImage, 0.07); });
    const int r = referenceGrid.step;
    std::printf("%-20s %-58s %9.2f ms  normal angle to exact (today's window / whole sphere): median %.2f / %.2f deg\n", c.name.c_str(),
                "surface, chosen: lattice on the classified grid", tc, medianAngleOnGrid(gc.normals, ge.normals, r),
                medianAngleOnGrid(gc.normals, gw.normals, r));
    std::printf("%-20s %-58s %9.2f ms  %.2f / %.2f deg\n", c.name.c_str(), "surface, lattice at every pixel", ta,
                medianAngleOnGrid(ga.normals, ge.normals, r), medianAngleOnGrid(ga.normals, gw.normals, r));
    std::printf("%-20s %-58s %9.2f ms  %.2f / %.2f deg\n", c.name.c_str(), "surface, integral image at every pixel", ti,
                medianAngleOnGrid(gi.normals, ge.normals, r), medianAngleOnGrid(gi.normals, gw.normals, r));
    std::printf("%-20s %-58s %9.2f ms  - / %.2f deg (one run)\n", c.name.c_str(), "surface, today: exact sphere at every pixel", tt,
                medianAngleOnGrid(gtoday.normals, gw.normals, r));
    std::printf("%-20s %-58s %9.2f ms  %.2f / %.2f deg (normals only)\n", c.name.c_str(), "PCL IntegralImageNormalEstimation", tp,
                medianAngleOnGrid(np, ge.normals, r), medianAngleOnGrid(np, gw.normals, r));
    // FPFH, rows on the classified grid: today's (neighbours from the grid) beside the two lattice
    // variants (spacing as chosen, else kFpfhLatticeSpacing) and PCL's FPFHEstimationOMP on the
    // grid's cloud.
    tof::features::FeatureSpec latticeSpec = spec;
    if (!(latticeSpec.largeFrames.fpfhSpacing > 0)) latticeSpec.largeFrames.fpfhSpacing = tof::features::kFpfhLatticeSpacing;
    const int kf = tof::features::fpfhLatticeStep(c.points, gc.normals, c.camera, latticeSpec);
    cv::Mat dense, sites, surface, pcl;
    const double td = medianMs(std::min(repeats, 2), [&] { dense = tof::geometry::computeFpfh(c.points, gc.normals, c.camera, spec.fpfhRadius, step); });
    const double ts = medianMs(repeats, [&] {
      sites = tof::geometry::computeFpfh(c.points, gc.normals, c.camera, spec.fpfhRadius, step, {}, kf, tof::geometry::FpfhLattice::SpfhSites);
    });
    const double tl = medianMs(repeats, [&] {
      surface = tof::geometry::computeFpfh(c.points, gc.normals, c.camera, spec.fpfhRadius, step, {}, kf, tof::geometry::FpfhLattice::SearchSurface);
    });
    const double tpl = medianMs(1, [&] { pcl = tof::geometry::computeFpfhPcl(c.points, gc.normals, spec.fpfhRadius, step); });
    const auto same = [](int i) { return i; };
    const L1Summary toPcl = fpfhL1(dense, pcl, same), sitesL1 = fpfhL1(sites, dense, same), surfaceL1 = fpfhL1(surface, dense, same);
    const std::string lattice = "every " + std::to_string(kf) + "th pixel, " + tof::features::largeFrameParts(latticeSpec.largeFrames);
    std::printf("%-20s %-58s %9.2f ms  L1 of 300 to PCL on the same cloud: median %.4f, 90%% %.4f (%d points)\n", c.name.c_str(),
                ("FPFH, today: neighbours from the grid (" + std::to_string(step) + ")").c_str(), td, toPcl.median, toPcl.p90, toPcl.rows);
    std::printf("%-20s %-58s %9.2f ms  (%.1fx today's)\n", c.name.c_str(), "PCL FPFHEstimationOMP on the grid's cloud (one run)", tpl, tpl / td);
    std::printf("%-20s %-58s %9.2f ms  L1 of 300 to today's: median %.2f, 90%% %.2f, mean %.2f\n", c.name.c_str(),
                ("FPFH, SPFH sites on a lattice (" + lattice + ")").c_str(), ts, sitesL1.median, sitesL1.p90, sitesL1.mean);
    std::printf("%-20s %-58s %9.2f ms  L1 of 300 to today's: median %.2f, 90%% %.2f, mean %.2f\n", c.name.c_str(),
                "FPFH, the lattice as search surface", tl, surfaceL1.median, surfaceL1.p90, surfaceL1.mean);
  }
}

void benchPredict(int repeats, const tof::features::LargeFrameGeometry& choice) {
  std::printf("\n== prediction per frame from depth and colour to posteriors, the seed's forest (5 trees, depth 10, 400 "
              "candidates, pool 800), default preset texture-depth-0.1, subsampling 2\n");
  for (int width : {176, 640, 1280}) {
    tof::Rig rig = tof::synth::syntheticRig();
    if (width != 176) rig.tof = largeTof(rig, width);
    const auto frames = renderFrames(rig, tof::synth::SceneKind::ObjectMix, 4, 21);
    const std::string size = std::to_string(rig.tof.width()) + "x" + std::to_string(rig.tof.height());
    struct Variant {
      const char* name;
      bool fpfh, today, integral;
    };
    // today: the evaluation before the large-frame choice (abovePixels = 0), as old models have it;
    // chosen: --large-frames.
    std::vector<Variant> variants = {{"chosen, no FPFH", false, false, false},
                                     {"chosen, with FPFH", true, false, false},
                                     {"today, integral-image surface, no FPFH", false, true, true},
                                     {"today, exact sphere, no FPFH", false, true, false}};
    if (width <= 640) variants.push_back({"today, exact sphere, with FPFH", true, true, false});
    for (const Variant& v : variants) {
      tof::features::FeatureSpec spec = tof::features::presetSpec("texture-depth-0.1");
      if (!v.fpfh) spec.groups.pop_back();
      spec.largeFrames = choice;
      if (v.today) spec.largeFrames.abovePixels = 0;
      if (v.integral) spec.surface.neighbourhood = tof::geometry::Neighbourhood::IntegralImage;
      spec.poolSize = 800;
      const bool slow = v.today && !v.integral && width > 176;
      const auto prepared = prepareAll(frames, rig, spec);
      const std::vector<tof::features::FrameFeatures> train(prepared.begin(), prepared.begin() + 3);
      const std::vector<cv::Mat> truth = truthOf(std::vector<tof::io::Frame>(frames.begin(), frames.begin() + 3));
      const auto model = tof::forest::trainPixelModel(train, truth, tof::synth::tabletopClasses(), spec, tof::preprocess::PreprocessSettings{}, {});
      const int n = slow ? 1 : repeats;
      const double forest = medianMs(n, [&] { tof::forest::predictFrame(model, prepared[3]); });
      const double prep = medianMs(n, [&] { tof::features::prepareFrame(frames[3], rig, spec, tof::preprocess::PreprocessSettings{}); });
      std::printf("%-9s %-40s forest %7.2f ms | preparation %7.2f ms | whole frame %7.2f ms%s\n", size.c_str(), v.name, forest, prep,
                  forest + prep, slow ? " (one run)" : "");
      if (std::string(v.name) == "chosen, with FPFH") {
        tof::preprocess::PreprocessResult pre;
        cv::Mat pts;
        const double tPre = medianMs(repeats, [&] { pre = tof::preprocess::preprocessDepth(frames[3].depth, frames[3].amplitude, rig.tof, {}); });
        const double tBack = medianMs(repeats, [&] { pts = tof::geometry::backProject(pre.depth, rig.tof); });
        const tof::features::FrameFeatures& ff = prepared[3];
        tof::geometry::SurfaceEvaluation e;
        if (ff.largeFrame) e.latticeSpacing = spec.largeFrames.surfaceSpacing, e.step = spec.subsampling;
        tof::geometry::SurfaceGeometry g;
        const double tSurf = medianMs(repeats, [&] { g = tof::geometry::computeSurface(pts, rig.tof, spec.surface, e); });
        const int lattice = ff.largeFrame ? tof::features::fpfhLatticeStep(pts, g.normals, rig.tof, spec) : ff.fpfhStep;
        const auto how = spec.largeFrames.fpfhSpfhSites ? tof::geometry::FpfhLattice::SpfhSites : tof::geometry::FpfhLattice::SearchSurface;
        const double tFpfh = medianMs(repeats, [&] { tof::geometry::computeFpfh(pts, g.normals, rig.tof, spec.fpfhRadius, ff.fpfhStep, {}, lattice, how); });
        std::printf("%-9s   of which: preprocessing %.2f ms, back-projection %.2f ms, surface %.2f ms, FPFH (rows every %d pixels, "
                    "SPFHs every %d) %.2f ms, the rest (CIELab, packing) %.2f ms (medians of separate runs)\n", size.c_str(), tPre, tBack, tSurf,
                    ff.fpfhStep, lattice, tFpfh, prep - tPre - tBack - tSurf - tFpfh);
      }
    }
  }
}

void benchRegistration(int repeats) {
  std::printf("\n== registration per frame (object-mix frame): colour onto the ToF grid and the reverse map\n");
  for (bool large : {false, true}) {
    tof::Rig rig = tof::synth::syntheticRig();
    if (large) {
      // A 640x480 ToF camera and colour cameras at twice that resolution, the Azure Kinect's proportions.
      rig.tof = tof::CameraModel("tof-640", 640, 480, rig.colour[0].camera.intrinsics(), {});
      for (auto& c : rig.colour) {
        const auto& k = c.camera.intrinsics();
        c.camera = tof::CameraModel(c.camera.name(), 1280, 960, {2 * k.fx, 2 * k.fy, 2 * k.cx, 2 * k.cy}, c.camera.distortion());
      }
    }
    const tof::io::Frame frame = renderFrames(rig, tof::synth::SceneKind::ObjectMix, 1, 5)[0];
    const cv::Mat pts = tof::geometry::backProject(frame.depth, rig.tof);
    const double zb = medianMs(repeats, [&] { tof::registration::registerColour(pts, rig, frame.colour, tof::registration::OcclusionMethod::ZBuffer); });
    const double so = medianMs(repeats, [&] { tof::registration::registerColour(pts, rig, frame.colour, tof::registration::OcclusionMethod::ScanOrder); });
    const double owners = medianMs(repeats, [&] { tof::registration::tofPixelsOnColour(pts, rig.tof, rig.colour[0]); });
    const double edges = medianMs(repeats, [&] { tof::registration::depthEdgesOnColour(pts, rig.tof, rig.colour[0]); });
    std::printf("%dx%d onto 2 x %dx%d: registerColour z-buffer %7.2f ms | scan order %7.2f ms | tofPixelsOnColour %7.2f ms | "
                "depthEdgesOnColour %7.2f ms\n", rig.tof.width(), rig.tof.height(), rig.colour[0].camera.width(),
                rig.colour[0].camera.height(), zb, so, owners, edges);
  }
}

void benchRetrain(int repeats) {
  std::printf("\n== interactive retraining: labelled pixels of 3 frames -> new model (features of the frames cached)\n");
  const tof::Rig rig = tof::synth::syntheticRig();
  const auto frames = renderFrames(rig, tof::synth::SceneKind::ObjectMix, 3, 31);
  tof::features::FeatureSpec spec = tof::features::presetSpec("texture-depth-0.1");
  spec.subsampling = 1;
  spec.poolSize = 2000;
  const auto prepared = prepareAll(frames, rig, spec);
  for (int n : {5000, 10000, 20000}) {
    // A random n of the ground-truth pixels stand for the painted strokes.
    std::vector<cv::Mat> labels;
    std::mt19937 rng(static_cast<unsigned>(n));
    std::vector<std::array<int, 3>> all;
    for (size_t f = 0; f < frames.size(); ++f)
      for (int y = 0; y < frames[f].groundTruth.rows; ++y)
        for (int x = 0; x < frames[f].groundTruth.cols; ++x)
          if (frames[f].groundTruth.at<std::uint16_t>(y, x) && std::isfinite(prepared[f].points.at<cv::Vec3f>(y, x)[2]))
            all.push_back({static_cast<int>(f), x, y});
    std::shuffle(all.begin(), all.end(), rng);
    for (const auto& f : frames) labels.push_back(cv::Mat::zeros(f.groundTruth.size(), CV_16UC1));
    for (int i = 0; i < n && i < static_cast<int>(all.size()); ++i) {
      const auto& p = all[static_cast<size_t>(i)];
      labels[static_cast<size_t>(p[0])].at<std::uint16_t>(p[2], p[1]) = frames[static_cast<size_t>(p[0])].groundTruth.at<std::uint16_t>(p[2], p[1]);
    }
    for (int pool : {2000, 400}) {
      spec.poolSize = pool;
      const double t = medianMs(repeats, [&] {
        tof::forest::trainPixelModel(prepared, labels, tof::synth::tabletopClasses(), spec, tof::preprocess::PreprocessSettings{}, {});
      });
      // The GUI's path: earlier strokes' features cached, a new stroke of 500 pixels added.
      double incremental = 0;
      {
        std::vector<cv::Mat> before = labels;
        int removed = 0;
        for (int i = n - 1; i >= 0 && removed < 500; --i, ++removed) {
          const auto& p = all[static_cast<size_t>(i)];
          before[static_cast<size_t>(p[0])].at<std::uint16_t>(p[2], p[1]) = 0;
        }
        std::vector<double> times;
        for (int r = 0; r < repeats; ++r) {
          tof::features::FeatureCache cache(spec);
          tof::forest::trainPixelModel(prepared, before, tof::synth::tabletopClasses(), spec, tof::preprocess::PreprocessSettings{}, {}, {}, &cache);
          times.push_back(medianMs(1, [&] {
            tof::forest::trainPixelModel(prepared, labels, tof::synth::tabletopClasses(), spec, tof::preprocess::PreprocessSettings{}, {}, {}, &cache);
          }));
        }
        std::sort(times.begin(), times.end());
        incremental = times[times.size() / 2];
      }
      std::printf("%6d pixels, pool %4d: from scratch %7.1f ms, after a 500-pixel stroke (features cached) %7.1f ms\n", n, pool, t,
                  incremental);
    }
  }
}

void benchTrain(int frames) {
  std::printf("\n== training the seed's configuration on %d object-view frames (texture 0.1 m + depth 0.07 m)\n", frames);
  const tof::Rig rig = tof::synth::syntheticRig();
  const auto f = renderFrames(rig, tof::synth::SceneKind::ObjectViews, frames, 1);
  tof::features::FeatureSpec spec = tof::features::presetSpec("texture-depth-0.1");
  spec.poolSize = 800;
  const double cpu0 = cpuSeconds();
  const auto t0 = Clock::now();
  const auto prepared = prepareAll(f, rig, spec);
  const double prepS = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto model = tof::forest::trainPixelModel(prepared, truthOf(f), tof::synth::tabletopClasses(), spec, tof::preprocess::PreprocessSettings{}, {});
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const double cpu = cpuSeconds() - cpu0;
  std::printf("frames prepared in %.1f s, features + forest %.1f s (%ld pixels); total %.1f s wall, %.1f s CPU: %.2f cores busy\n",
              prepS, model.provenance.trainingSeconds, model.provenance.trainingPixels, wall, cpu, cpu / wall);
}

}  // namespace

void registerBench(CLI::App& app) {
  struct Options {
    std::string section = "all";
    int repeats = 5, threads = 2, trainFrames = 224, recordingFrames = 20000;
    double memoryMiB = 2048;
    std::string largeFrames = "on";
    std::string recordingFolder;
    std::string realFrames = "../shared/data/washington_rgbd_samples/rgbd-uncropped-dataset/apple/apple_1";
    std::string sceneFrames = "../shared/data/washington_rgbd_samples/rgbd-scenes/table/table_1";
    std::string objectModel;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("bench", "Time the per-pixel pipeline beside PCL on synthetic frames");
  cmd->footer("Sections: geometry (normals, curvature, invariants, FPFH vs PCL), predict (one frame), registration\n"
              "(colour onto depth, occlusion, the reverse map), retrain "
              "(interactive: labelled pixels to a new model), train (the seed's set), recording (open and browse a\n"
              "long generated recording through the frame cache; not part of all), objects (table plane + object components vs\n"
              "PCL's organized segmentation), tracking (ObjectTracker per frame at 640x480 beside segmentation [+ recognition with\n"
              "--object-model]), all. Medians of --repeats.");
  cmd->add_option("section", o->section, "geometry, large-geometry (its large frames only), predict, registration, retrain, train, recording, objects, tracking, label-next or all")
      ->check(CLI::IsMember({"geometry", "large-geometry", "predict", "registration", "retrain", "train", "recording", "objects", "tracking",
                             "label-next", "all"}))
      ->capture_default_str();
  cmd->add_option("--repeats", o->repeats, "Repeats per figure")->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--train-frames", o->trainFrames, "Object-view frames for the train section")->check(CLI::Range(2, 5000))->capture_default_str();
  cmd->add_option("--recording-frames", o->recordingFrames, "Frames of the generated recording")->check(CLI::Range(1, 1000000))->capture_default_str();
  cmd->add_option("--memory-mib", o->memoryMiB, "Resident memory limit for the recording section (the frame cache gets what is left)")->check(CLI::Range(16.0, 1e6))->capture_default_str();
  cmd->add_option("--recording-folder", o->recordingFolder, "Generate the recording here and keep it (default: a temporary folder)");
  cmd->add_option("--real-frames", o->realFrames, "geometry: a UW RGB-D Object instance folder whose first frame is timed too (empty: none)")
      ->capture_default_str();
  cmd->add_option("--scene-frames", o->sceneFrames, "objects: UW RGB-D Scenes table_1 whose first 10 frames are timed too (empty: none)")
      ->capture_default_str();
  cmd->add_option("--object-model", o->objectModel, "tracking: an object model (tofcli objects train) to time recognition with (empty: none)");
  cmd->add_option("--large-frames", o->largeFrames,
                  "large-geometry and predict: the large-frame choice timed beside today's evaluation (parts as tofcli train "
                  "--large-frames: on, surface[=M],fpfh[=M],fpfh-sites[=M],grid,coarse)")
      ->capture_default_str();
  cmd->add_option("--threads", o->threads, "Worker threads (0: all cores)")->check(CLI::Range(0, 1024))->capture_default_str();
  cmd->callback([o] {
    ThreadLimit limit(o->threads);
    std::printf("tofcli bench, %d threads\n", o->threads);
    const bool all = o->section == "all";
    if (all || o->section == "geometry") benchGeometry(o->repeats);
    tof::features::LargeFrameGeometry choice = tof::features::largeFramesFromParts(o->largeFrames);
    if (choice.abovePixels == 0) throw tof::InvalidArgumentError("--large-frames off leaves nothing to time beside today's evaluation");
    if (all || o->section == "geometry" || o->section == "large-geometry") benchLargeGeometry(o->repeats, o->realFrames, choice);
    if (all || o->section == "predict") benchPredict(o->repeats, choice);
    if (all || o->section == "registration") benchRegistration(o->repeats);
    if (all || o->section == "retrain") benchRetrain(o->repeats);
    if (all || o->section == "train") benchTrain(o->trainFrames);
    if (all || o->section == "objects") benchObjects(o->repeats, o->sceneFrames);
    if (all || o->section == "tracking") benchTracking(o->repeats, o->sceneFrames, o->objectModel);
    if (o->section == "recording")
      benchRecording(o->recordingFrames, static_cast<std::size_t>(o->memoryMiB * 1048576.0), o->recordingFolder);
    if (o->section == "label-next") benchLabelNext(o->recordingFolder);  // not part of all: minutes
  });
}

}  // namespace tofcli
