#include "core/synth/generator.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include "core/error/errors.h"
#include "core/io/image_io.h"
#include "core/synth/instance_truth.h"
#include "core/synth/synthetic_rig.h"

namespace tof::synth {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr double kDeg = M_PI / 180.0;

/// One generator per frame, so frame k does not depend on how many frames came before.
std::mt19937_64 frameRng(const SynthSettings& s, int index) {
  std::seed_seq seq{static_cast<std::uint32_t>(s.seed), static_cast<std::uint32_t>(s.seed >> 32),
                    static_cast<std::uint32_t>(index), static_cast<std::uint32_t>(s.kind)};
  return std::mt19937_64(seq);
}

double uniform(std::mt19937_64& rng, double a, double b) {
  return std::uniform_real_distribution<double>(a, b)(rng);
}

/// A camera at `position` looking at `target`, image y pointing down (world z is up).
Isometry3d lookAt(const Vector3d& position, const Vector3d& target) {
  const Vector3d z = (target - position).normalized();
  const Vector3d x = z.cross(Vector3d::UnitZ()).normalized();
  const Vector3d y = z.cross(x);
  Isometry3d T = Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = position;
  return T;
}

/// The ToF camera above the table's near edge looking down at the objects, as on a robot's
/// pan-tilt head: 0.9 to 1.3 m away, 35 to 50 degrees down, a little to either side.
Isometry3d tabletopCamera(std::mt19937_64& rng, double minDistance, double maxDistance) {
  const double distance = uniform(rng, minDistance, maxDistance);
  const double elevation = uniform(rng, 35, 50) * kDeg;
  const double azimuth = uniform(rng, -12, 12) * kDeg;
  const Vector3d target(uniform(rng, -0.03, 0.03), uniform(rng, -0.02, 0.04), 0.05);
  const Vector3d offset(std::sin(azimuth) * std::cos(elevation), -std::cos(azimuth) * std::cos(elevation),
                        std::sin(elevation));
  return lookAt(target + distance * offset, target);
}

/// For checkerboard scenes the rig stands 0.45 m above the table looking across the room.
Isometry3d checkerboardCamera() { return lookAt(Vector3d(0, -0.9, 0.45), Vector3d(0, 1.0, 0.35)); }

}  // namespace

std::string sceneKindName(SceneKind k) {
  switch (k) {
    case SceneKind::ObjectViews: return "object-views";
    case SceneKind::ObjectMix: return "object-mix";
    case SceneKind::Checkerboard: return "checkerboard";
    case SceneKind::TabletopObjects: return "tabletop-objects";
    case SceneKind::ObjectTrack: return "object-track";
  }
  return "?";
}

SceneKind parseSceneKind(const std::string& name) {
  for (SceneKind k : {SceneKind::ObjectViews, SceneKind::ObjectMix, SceneKind::Checkerboard, SceneKind::TabletopObjects, SceneKind::ObjectTrack})
    if (sceneKindName(k) == name) return k;
  throw InvalidArgumentError("unknown scene kind '" + name + "' (object-views, object-mix, checkerboard, tabletop-objects or object-track)");
}

Lighting lightingLevel(int level) {
  Lighting l;  // 1: daylight, the defaults
  switch (level) {
    case 1: break;
    case 2:
      // Evening: little light, bluish sky through a window at the side; the camera's gain up.
      l.ambient = Vector3d(0.085, 0.095, 0.12);
      l.key = Vector3d(0.17, 0.16, 0.15);
      l.keyDirection = Vector3d(-0.8, -0.3, 0.35).normalized();
      l.colourNoise = 0.02;
      break;
    case 3:
      // Night: a tungsten lamp (about 2,800 K) above the table, little ambient light.
      l.ambient = Vector3d(0.16, 0.10, 0.045);
      l.key = Vector3d(0.78, 0.52, 0.24);
      l.keyDirection = Vector3d(0.1, 0.25, 1.0).normalized();
      l.colourNoise = 0.012;
      break;
    default:
      throw InvalidArgumentError("lighting level " + std::to_string(level) +
                                 " is not one of 1 (daylight), 2 (dim evening light) or 3 (artificial light at night)");
  }
  return l;
}

int parseLightingLevel(const std::string& text) {
  if (text == "1" || text == "daylight") return 1;
  if (text == "2" || text == "dim") return 2;
  if (text == "3" || text == "night") return 3;
  throw InvalidArgumentError("--lighting '" + text + "' is not 1 (daylight), 2 (dim) or 3 (night)");
}

void tabletopObjectsSlot(int slot, Category& category, int& instance) {
  category = static_cast<Category>(slot % kTabletopCategoryCount);
  instance = (slot / kTabletopCategoryCount) % kInstancesPerCategory;
}

void SynthSettings::validate() const {
  if (frames < 1 || frames > 100000) throw InvalidArgumentError("frames must be between 1 and 100000");
  if (!(frameIntervalS > 0)) throw InvalidArgumentError("the frame interval must be positive");
  if (kind == SceneKind::Checkerboard &&
      (board.innerCols < 2 || board.innerRows < 2 || !(board.square > 0.005) || board.square > 0.2))
    throw InvalidArgumentError("the board needs at least 2x2 inner corners and squares of 5 to 200 mm");
  if (kind == SceneKind::Checkerboard && !(boardDistanceMin >= 0.3 && boardDistanceMax <= 6 && boardDistanceMin <= boardDistanceMax))
    throw InvalidArgumentError("the board distance range must lie within 0.3..6 m with min <= max");
  if (kind == SceneKind::Checkerboard && !(board.darkNir >= 0 && board.darkNir < board.lightNir && board.lightNir <= 1))
    throw InvalidArgumentError("the board's near-infrared albedos need 0 <= dark < light <= 1");
  if (!(tof.amplitudeSaturation > 0 && tof.amplitudeSaturation <= 65535) || !(tof.amplitudeGamma > 0) ||
      tof.amplitudeBits < 1 || tof.amplitudeBits > 16 || !(tof.amplitudeReadNoise >= 0))
    throw InvalidArgumentError("ToF amplitude output: saturation 0..65535, gamma > 0, 1..16 bits, read noise >= 0");
  if (!(cameraDistanceMin >= 0.4 && cameraDistanceMax <= 5 && cameraDistanceMin <= cameraDistanceMax))
    throw InvalidArgumentError("the camera distance range must lie within 0.4..5 m with min <= max");
  if (tof.supersampling < 1 || tof.supersampling > 9) throw InvalidArgumentError("ToF supersampling must be 1..9");
  if (lighting < 1 || lighting > kLightingLevels) lightingLevel(lighting);  // throws, naming the levels
  if (kind == SceneKind::ObjectTrack && (trackObjects < 0 || trackObjects > 3))
    throw InvalidArgumentError("object-track scenes hold 0 to 3 objects, not " + std::to_string(trackObjects));
  if (kind == SceneKind::ObjectTrack && trackMerging && trackObjects < 2)
    throw InvalidArgumentError("object-track: merging needs two objects at least (" + std::to_string(trackObjects) + " asked)");
  if (kind == SceneKind::ObjectTrack && trackMerging && trackLeaving && trackObjects < 3)
    throw InvalidArgumentError("object-track: merging and leaving together need three objects (the leaving one is the third)");
  if (kind == SceneKind::ObjectTrack && trackLeaving && trackObjects < 1)
    throw InvalidArgumentError("object-track: an object leaving the view needs one object at least");
  if (!isSupportedTofSize(tofWidth, tofHeight))
    throw InvalidArgumentError("--tof-size " + std::to_string(tofWidth) + "x" + std::to_string(tofHeight) +
                               " is not supported (176x144, 640x480 or 1280x720)");
}

Eigen::Vector3d TrackPath::positionAt(double t) const {
  t = std::clamp(t, 0.0, 1.0);
  if (bounce) t = 1 - std::abs(1 - 2 * t);  // there by mid-recording, back by the end
  const double w = linear ? t : 0.5 - 0.5 * std::cos(M_PI * t);
  return from + w * (to - from);
}

double TrackPath::yawAt(double t) const { return yawFrom + std::clamp(t, 0.0, 1.0) * (yawTo - yawFrom); }

std::vector<TrackPath> objectTrackPaths(const SynthSettings& s) {
  // One generator for the whole recording: the paths are the same in every frame.
  std::seed_seq seq{static_cast<std::uint32_t>(s.seed), static_cast<std::uint32_t>(s.seed >> 32), 0x7472616bu,
                    static_cast<std::uint32_t>(s.kind)};
  std::mt19937_64 rng(seq);
  // Distinct categories of the first seed's, without the book (a third of the table's depth).
  std::vector<Category> pool = {Category::Cup, Category::Apple, Category::Bin, Category::Mouse, Category::Puncher, Category::Stapler};
  for (size_t i = pool.size() - 1; i > 0; --i)
    std::swap(pool[i], pool[static_cast<size_t>(std::uniform_int_distribution<int>(0, static_cast<int>(i))(rng))]);
  const int n = s.trackObjects;
  // Half a path: at most 18 cm, and at most 0.6 cm a frame on average (under 1 cm at the fastest).
  const double reach = std::min(0.18, 0.006 * std::max(1, s.frames - 1));
  const double dir = uniform(rng, -1, 1) < 0 ? -1 : 1;
  std::vector<TrackPath> paths;
  for (int k = 0; k < n; ++k) {
    TrackPath p;
    p.category = pool[static_cast<size_t>(k)];
    p.instance = std::uniform_int_distribution<int>(0, kInstancesPerCategory - 1)(rng);
    p.yawFrom = uniform(rng, 0, 2 * M_PI);
    p.yawTo = p.yawFrom + (uniform(rng, -1, 1) < 0 ? -1 : 1) * uniform(rng, 0.6, 1.6);
    paths.push_back(p);
  }
  // Lanes across the table (the camera looks along +y), one object a lane, all moving the same
  // way 17 cm apart in x, so that none passes behind another; the merging pair shares lane 0.
  double y = -0.14, previousRadius = 0;
  for (int k = 0; k < n; ++k) {
    TrackPath& p = paths[static_cast<size_t>(k)];
    const double r = footprintRadius(p.category, p.instance);
    const bool pair = s.trackMerging && k < 2;
    if (pair && k == 1) {  // meets object 0 at mid-recording, touching, then both slide back
      TrackPath& q = paths[0];
      const double r0 = footprintRadius(q.category, q.instance);
      const double contact = 0.55 * (r0 + r);  // footprint radii are half diagonals: this far apart they touch or overlap a little
      const double mx = uniform(rng, -0.04, 0.04);
      const double my = q.from.y();
      q.from = Vector3d(mx - 0.5 * contact - reach, my, 0), q.to = Vector3d(mx - 0.5 * contact, my, 0);
      p.from = Vector3d(mx + 0.5 * contact + reach, my, 0), p.to = Vector3d(mx + 0.5 * contact, my, 0);
      q.bounce = p.bounce = true;
      q.yawTo = q.yawFrom + 0.3 * (q.yawTo - q.yawFrom), p.yawTo = p.yawFrom + 0.3 * (p.yawTo - p.yawFrom);
      previousRadius = std::max(previousRadius, r);
      continue;
    }
    if (k > 0) y += previousRadius + r + 0.04;
    previousRadius = r;
    const double xc = (k - 0.5 * (n - 1)) * 0.17 + uniform(rng, -0.02, 0.02);
    p.from = Vector3d(xc - dir * reach, y + uniform(rng, -0.015, 0.015), 0);
    p.to = Vector3d(xc + dir * reach, y + uniform(rng, -0.015, 0.015), 0);
    if (s.trackLeaving && k == n - 1) {  // at constant speed past the table's end, out of any of the rig's views
      p.from = Vector3d(xc - dir * 0.1, p.from.y(), 0);
      p.to = Vector3d(dir * 1.0, p.from.y(), 0);
      p.linear = true;
    }
  }
  return paths;
}

Eigen::Isometry3d tofFromBoard(const SynthSettings& s, int index) {
  std::mt19937_64 rng = frameRng(s, index);
  const double bw = (s.board.innerCols - 1) * s.board.square, bh = (s.board.innerRows - 1) * s.board.square;
  // Distance, then a place in the ToF field of view (normalised image coordinates) that keeps
  // most of the board inside the ToF image, as someone calibrating a ToF camera holds it.
  const double z = uniform(rng, s.boardDistanceMin, s.boardDistanceMax);
  const double halfW = 0.5 * bw + s.board.square + s.board.margin, halfH = 0.5 * bh + s.board.square + s.board.margin;
  const double maxU = std::max(0.0, 0.36 - 0.8 * halfW / z), maxV = std::max(0.0, 0.29 - 0.8 * halfH / z);
  const double u = uniform(rng, -maxU, maxU), v = uniform(rng, -maxV, maxV);
  const double tiltX = uniform(rng, -35, 35) * kDeg, tiltY = uniform(rng, -35, 35) * kDeg;
  const double roll = uniform(rng, -20, 20) * kDeg;
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(tiltY, Vector3d::UnitY()) * Eigen::AngleAxisd(tiltX, Vector3d::UnitX()) *
                             Eigen::AngleAxisd(roll, Vector3d::UnitZ()))
                                .toRotationMatrix();
  Isometry3d T = Isometry3d::Identity();
  T.linear() = R;
  // Place the board centre on the chosen ray; the board frame's origin is its first inner corner.
  T.translation() = Vector3d(u * z, v * z, z) - R * Vector3d(0.5 * bw, 0.5 * bh, 0);
  return T;
}

Scene makeScene(const SynthSettings& s, int index) {
  std::mt19937_64 rng = frameRng(s, index);
  Scene scene;
  addRoom(scene);
  scene.light = lightingLevel(s.lighting);  // draws nothing: the geometry is the same at every level
  switch (s.kind) {
    case SceneKind::ObjectViews: {
      // Category fastest, then instance, with the yaw walking through the eight 45-degree steps.
      const auto cat = static_cast<Category>(index % kCategoryCount);
      const int instance = (index / kCategoryCount) % kInstancesPerCategory;
      const int yawStep = (index / (kCategoryCount * kInstancesPerCategory) + index) % 8;
      scene.worldFromTof = tabletopCamera(rng, s.cameraDistanceMin, s.cameraDistanceMax);
      scene.objects.push_back(makeObject(cat, instance, uniform(rng, -0.02, 0.02), uniform(rng, -0.02, 0.02),
                                         yawStep * 45 * kDeg));
      break;
    }
    case SceneKind::ObjectMix: {
      scene.worldFromTof = tabletopCamera(rng, s.cameraDistanceMin, s.cameraDistanceMax);
      const int count = std::uniform_int_distribution<int>(2, 3)(rng);
      std::vector<std::pair<Vector3d, double>> placed;  // (position, footprint radius)
      for (int k = 0, attempts = 0; k < count && attempts < 200; ++attempts) {
        const auto cat = static_cast<Category>(std::uniform_int_distribution<int>(0, kCategoryCount - 1)(rng));
        const int instance = std::uniform_int_distribution<int>(0, kInstancesPerCategory - 1)(rng);
        const Vector3d p(uniform(rng, -0.28, 0.28), uniform(rng, -0.18, 0.22), 0);
        const double r = footprintRadius(cat, instance);
        bool free = true;
        for (const auto& [q, rq] : placed) free = free && (p - q).norm() > r + rq + 0.02;
        const double yaw = uniform(rng, 0, 2 * M_PI);
        if (!free) continue;
        placed.emplace_back(p, r);
        scene.objects.push_back(makeObject(cat, instance, p.x(), p.y(), yaw));
        ++k;
      }
      break;
    }
    case SceneKind::TabletopObjects: {
      scene.worldFromTof = tabletopCamera(rng, s.cameraDistanceMin, s.cameraDistanceMax);
      std::vector<std::pair<Vector3d, double>> placed;  // (position, footprint radius)
      for (int k = 0; k < kTabletopObjectsPerFrame; ++k) {
        Category cat;
        int instance = 0;
        tabletopObjectsSlot(kTabletopObjectsPerFrame * index + k, cat, instance);
        const double r = footprintRadius(cat, instance);
        // 3 cm apart at least, so that the truth is three objects; one that finds no room in
        // 300 tries is left out (rare: the instance file lists what is there).
        for (int attempt = 0; attempt < 300; ++attempt) {
          const Vector3d p(uniform(rng, -0.28, 0.28), uniform(rng, -0.18, 0.22), 0);
          const double yaw = uniform(rng, 0, 2 * M_PI);
          bool free = true;
          for (const auto& [q, rq] : placed) free = free && (p - q).norm() > r + rq + 0.03;
          if (!free) continue;
          placed.emplace_back(p, r);
          scene.objects.push_back(makeObject(cat, instance, p.x(), p.y(), yaw));
          break;
        }
      }
      break;
    }
    case SceneKind::ObjectTrack: {
      // One camera pose for the whole recording, drawn from the recording's own generator.
      std::seed_seq seq{static_cast<std::uint32_t>(s.seed), static_cast<std::uint32_t>(s.seed >> 32), 0x63616d00u,
                        static_cast<std::uint32_t>(s.kind)};
      std::mt19937_64 camRng(seq);
      scene.worldFromTof = tabletopCamera(camRng, s.cameraDistanceMin, s.cameraDistanceMax);
      const double t = s.frames > 1 ? static_cast<double>(index) / (s.frames - 1) : 0.0;
      for (const TrackPath& p : objectTrackPaths(s)) {
        const Vector3d at = p.positionAt(t);
        scene.objects.push_back(makeObject(p.category, p.instance, at.x(), at.y(), p.yawAt(t)));
      }
      break;
    }
    case SceneKind::Checkerboard: {
      scene.worldFromTof = checkerboardCamera();
      scene.objects.push_back(makeCheckerboard(s.board, scene.worldFromTof * tofFromBoard(s, index)));
      break;
    }
  }
  return scene;
}

io::RecordingInfo synthRecordingInfo(const SynthSettings& s) {
  io::RecordingInfo info;
  info.name = "synthetic " + sceneKindName(s.kind);
  const bool sayLighting = s.kind == SceneKind::TabletopObjects || s.lighting != 1;
  const bool track = s.kind == SceneKind::ObjectTrack;
  info.description = "Generated by ToF Workbench's synthetic rig: scene kind " + sceneKindName(s.kind) + ", seed " +
                     std::to_string(s.seed) + ", " + std::to_string(s.frames) + " frames" +
                     (track ? ", " + std::to_string(s.trackObjects) + " moving objects" + (s.trackLeaving ? ", the last leaving" : "") +
                                  (s.trackMerging ? ", the first two merging" : "")
                            : std::string()) +
                     (sayLighting ? ", lighting " + std::to_string(s.lighting) : std::string()) +
                     (s.tofWidth == 176 && s.tofHeight == 144
                          ? std::string(".")
                          : ", ToF camera " + std::to_string(s.tofWidth) + "x" + std::to_string(s.tofHeight) + ".");
  info.rig = syntheticRig();
  info.rig.tof = tofCameraOfSize(info.rig, s.tofWidth, s.tofHeight);
  info.depthEncoding = s.depthEncoding;
  info.hasConfidence = true;
  info.hasGroundTruth = true;
  info.classes = s.kind == SceneKind::Checkerboard      ? checkerboardClasses()
                 : s.kind == SceneKind::TabletopObjects ? tabletopClasses(kTabletopCategoryCount)
                                                        : tabletopClasses();
  return info;
}

io::Frame renderFrame(const Renderer& renderer, const SynthSettings& s, int index) {
  const Scene scene = makeScene(s, index);
  const std::uint64_t seed = s.seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(index);
  ToFImages tof = renderer.renderToF(scene, seed);
  io::Frame f;
  f.depth = tof.depth;
  f.amplitude = tof.amplitude;
  f.confidence = tof.confidence;
  // Rays that left the scene (none do in a closed room) count as background.
  tof.labels.setTo(kBackgroundClass, tof.labels == 0);
  f.groundTruth = tof.labels;
  const auto t0 = static_cast<std::int64_t>(std::llround(index * s.frameIntervalS * 1e9));
  f.tofTimestampNs = t0;
  for (size_t c = 0; c < renderer.rig().colour.size(); ++c) {
    f.colour.push_back(renderer.renderColour(scene, c, seed));
    // Colour cameras are triggered a few milliseconds after the ToF exposure.
    f.colourTimestampNs.push_back(t0 + static_cast<std::int64_t>(3000000 + 2000000 * c));
  }
  return f;
}

void writeSyntheticRecording(const SynthSettings& s, const std::string& folder, const JobControl& job,
                             bool overwrite) {
  s.validate();
  io::RecordingInfo info = synthRecordingInfo(s);
  const Renderer renderer(info.rig, s.tof);
  io::RecordingWriter writer(folder, info, overwrite);
  const bool track = s.kind == SceneKind::ObjectTrack;
  const bool instances = s.kind == SceneKind::TabletopObjects || track;
  std::vector<std::vector<TruthInstance>> index;
  if (instances) std::filesystem::create_directories(std::filesystem::path(writer.stagingFolder()) / "instances");
  for (int i = 0; i < s.frames; ++i) {
    job.checkCancelled();
    writer.addFrame(renderFrame(renderer, s, i));
    if (instances) {
      const Scene scene = makeScene(s, i);
      cv::Mat hits;
      const cv::Mat mask = renderInstances(scene, info.rig.tof, track ? &hits : nullptr);
      io::writeImageAtomic(instanceMaskPath(writer.stagingFolder(), i), mask);
      index.push_back(track ? truthInstancesWithPoses(scene, mask, hits) : truthInstances(scene));
    }
    job.report(i + 1, s.frames, "rendering frame " + std::to_string(i + 1) + " of " + std::to_string(s.frames));
  }
  if (instances) writeInstanceIndex(writer.stagingFolder(), index);
  writer.commit();
}

}  // namespace tof::synth
