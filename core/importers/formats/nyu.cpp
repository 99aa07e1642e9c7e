// NYU Depth v2 raw frames (Silberman et al. 2012): Kinect disparity PGM (d-<time>-<n>.pgm) and
// colour PPM (r-<time>-<n>.ppm), paired by nearest time as the NYU toolbox does; depth and
// colour cameras from the toolbox's camera_params.m.
#include <algorithm>
#include <filesystem>

#include "core/error/errors.h"
#include "core/importers/detail/file_layout.h"
#include "core/importers/frame_pairing.h"
#include "core/importers/image_frames.h"

namespace fs = std::filesystem;

namespace tof::importers {

namespace {

// Raw NYU dumps: d-<time>-<n>.pgm, r-<time>-<n>.ppm, paired by nearest time as the toolbox does.
void pairByTime(ImportPlan& plan, const FrameLayout& l, const ImportOptions& opt) {
  auto timed = [](const std::map<std::string, std::string>& files) {
    std::vector<TimedFile> v;
    for (const auto& [k, p] : files) {
      TimedFile t;
      try {
        t.seconds = std::stod(k.substr(0, k.find('-')));
      } catch (const std::exception&) {
        throw BadInputError(p, "NYU raw frame name holds no time stamp");
      }
      t.path = p;
      v.push_back(t);
    }
    std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.seconds < b.seconds; });
    return v;
  };
  const auto d = timed(l.depth.files), c = timed(l.colour.files);
  const auto pairs = associateByTime(d, c, std::max(opt.maxTimeGapS, 0.05));
  for (const auto& [i, j] : pairs) {
    ImportFrameSource f;
    f.key = fs::path(d[i].path).stem().string();
    f.depth = d[i].path;
    f.colour = c[j].path;
    f.tofTimestampNs = secondsToNs(d[i].seconds);
    f.colourTimestampNs = secondsToNs(c[j].seconds);
    plan.frames.push_back(std::move(f));
  }
  if (pairs.size() < d.size())
    plan.note(Text("%1 depth frames have no colour frame close in time", {Text::verbatim(std::to_string(d.size() - pairs.size()))}));
}

class NyuFormat final : public ImageFramesImporter {
 public:
  std::string id() const override { return "nyu"; }
  std::string description() const override {
    return "NYU Depth v2 raw frames: Kinect disparity PGM and colour PPM, NYU toolbox calibration";
  }
  Evidence evidence() const override { return Evidence::FolderLayout; }
  bool detect(const std::string& source) const override { return hasFiles(source, "*.pgm") && hasFiles(source, "*.ppm"); }

  void planFrames(ImportPlan& plan, ImportContext& context) const override {
    static const StreamPatterns patterns = {{"*_depth.pgm", "d-*.pgm", "*.pgm"}, {}, {"*_color.ppm", "r-*.ppm", "*.ppm"}, {}};
    const ImportOptions& opt = context.options;
    const FrameLayout l = findFrameLayout(plan.source, context.folder, patterns, opt);
    if (l.depth.pattern == "d-*.pgm" && !opt.matchByIndex)
      pairByTime(plan, l, opt);
    else
      pairFrames(plan, l, opt.matchByIndex, opt.framesPerSecond);
    attachYcbMeta(plan, l);
  }

 protected:
  DepthConvention depthConvention() const override { return {DepthCoding::NyuDisparity, 0}; }

  KnownCameras knownCameras(ImportPlan& plan, int w, int h, int cw, int ch) const override {
    KnownCameras k;
    k.calibratedColourIsOwnCamera = true;
    if (w != 640 || h != 480) return k;
    // NYU Depth v2 toolbox, camera_params.m (Silberman et al.): depth and colour cameras.
    Distortion dd, dc;
    dd.coeffs = {-9.9897236553084481e-02, 3.9065324602765344e-01, 1.9290592870229277e-03, -1.9422022475975055e-03,
                 -5.1031725053400578e-01, 0, 0, 0};
    dc.coeffs = {2.0796615318809061e-01, -5.8613825163911781e-01, 7.2231363135888329e-04, 1.0479627195765181e-03,
                 4.9856986684705107e-01, 0, 0, 0};
    k.depth = CameraModel("tof", w, h, {5.8262448167737955e+02, 5.8269103270988637e+02, 3.1304475870804731e+02,
                                        2.3844389626620386e+02}, dd);
    ColourCamera c;
    c.camera = CameraModel("colour", cw, ch, {5.1885790117450188e+02, 5.1946961112127485e+02, 3.2558244941119034e+02,
                                              2.5373616633400465e+02}, dc);
    // The toolbox's rotation R and translation t (metres) map colour-camera points into the
    // depth camera for its own axis conventions; as x_colour = T x_depth ours is their inverse.
    // Checked on the NYU sample frame: depth edges land on colour edges (tests/core/importers).
    Eigen::Matrix3d R;
    R << 9.9997798940829263e-01, 5.0518419386157446e-03, 4.3011152014118693e-03, -5.0359919480810989e-03,
        9.9998051861143999e-01, -3.6879781309514218e-03, -4.3196624923060242e-03, 3.6662365748484798e-03,
        9.9998394948385538e-01;
    Eigen::Isometry3d depthFromColour = Eigen::Isometry3d::Identity();
    depthFromColour.linear() = R;
    depthFromColour.translation() = Eigen::Vector3d(2.5031875059141302e-02, 6.6238747008330102e-04, -2.9342312935846411e-04);
    c.colourFromTof = depthFromColour.inverse();
    k.colour = c;
    plan.setIntrinsicsSource("NYU Depth v2 toolbox calibration (camera_params.m)");
    plan.colourRegisteredToDepth = false;
    return k;
  }
};

}  // namespace

const FormatImporter& nyuFormat() {
  static const NyuFormat format;
  return format;
}

}  // namespace tof::importers
