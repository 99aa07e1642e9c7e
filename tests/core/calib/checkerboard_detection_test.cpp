// Checkerboards in amplitude images as real ToF cameras give them: dark, low-contrast, 8- or
// 16-bit with a long tail and saturated specks, mirrored, vignetted, 176x144 to 640x576.
// Two kinds of image set, each with known true corners:
//  - real:  OpenCV's sample chessboards (640x480 JPEG, 9x6) degraded the way ToF IR is; the truth
//           is the sector-based detector's corners on the undegraded image, mapped through the
//           same geometric transform (mirror, downscale);
//  - synth: the synthetic rig's checkerboard recordings made as hard as real amplitude (8 bit,
//           gamma, a small board far away, IR noise, saturation); the truth is the board's true
//           pose projected through the true camera.
// On every set our detector must find at least as many boards as the best of OpenCV's
// detectors run on the same images (sector-based, classic, each also 2x upsampled), and every
// board it finds must be right: each corner at its true place, in the documented order.
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "core/calib/checkerboard.h"
#include "core/synth/generator.h"
#include "core/synth/synthetic_rig.h"
#include "tests/support/test_support.h"

namespace tof::calib {
namespace {

using Corners = std::vector<cv::Point2f>;

struct View {
  std::string name;
  cv::Mat image;  ///< as the camera gives it (8- or 16-bit grey)
  Corners truth;  ///< true corners in the order BoardDetection documents
};

struct ImageSet {
  std::string name;
  CheckerboardSpec spec;
  std::vector<View> views;
};

// ------------------------------------------------------------------ corner order

/// The grid relabelled: columns and/or rows in reverse.
Corners relabel(const Corners& c, const CheckerboardSpec& spec, bool flipCols, bool flipRows) {
  Corners out(c.size());
  for (int r = 0; r < spec.rows; ++r)
    for (int k = 0; k < spec.cols; ++k)
      out[static_cast<size_t>(r * spec.cols + k)] =
          c[static_cast<size_t>((flipRows ? spec.rows - 1 - r : r) * spec.cols + (flipCols ? spec.cols - 1 - k : k))];
  return out;
}

/// The order BoardDetection documents, from the true corners in board-frame order (corner 0 with
/// the dark outer square) as they lie in the image, written independently of the detector: a
/// front view keeps the board's labels (or their 180-degree turn on boards that look the same
/// turned); a mirrored view takes the relabelling that restores the image handedness, the one
/// keeping a dark outer square at corner 0 on boards whose ends differ.
Corners documentedOrder(const Corners& truth, const CheckerboardSpec& spec, bool mirrored) {
  const bool asymmetric = ((spec.cols + 1) % 2) != ((spec.rows + 1) % 2);
  Corners a = mirrored ? relabel(truth, spec, false, true) : truth;
  Corners b = mirrored ? relabel(truth, spec, true, false) : relabel(truth, spec, true, true);
  if (asymmetric) return (mirrored && spec.rows % 2 == 1) ? b : a;  // outer square of (0, rows-1) is dark iff rows is even
  return a.front().x + a.front().y <= b.front().x + b.front().y ? a : b;
}

double worstError(const Corners& found, const Corners& truth) {
  double worst = 0;
  for (size_t i = 0; i < truth.size(); ++i) worst = std::max(worst, static_cast<double>(cv::norm(found[i] - truth[i])));
  return worst;
}

double squareSide(const Corners& c, const CheckerboardSpec& spec) {
  double side = 0;
  for (int r = 0; r < spec.rows; ++r)
    for (int k = 0; k + 1 < spec.cols; ++k)
      side += cv::norm(c[static_cast<size_t>(r * spec.cols + k + 1)] - c[static_cast<size_t>(r * spec.cols + k)]);
  return side / (spec.rows * (spec.cols - 1));
}

// ------------------------------------------------------------------ the peers: OpenCV as it is

/// 8-bit input for OpenCV's detectors: 8-bit images as they are; 16-bit ones stretched between
/// their 1st and 99th percentile (what one does before calling OpenCV on amplitude).
cv::Mat peerInput(const cv::Mat& image) {
  if (image.depth() == CV_8U) return image;
  cv::Mat f;
  image.convertTo(f, CV_32F);
  std::vector<float> v(f.begin<float>(), f.end<float>());
  std::sort(v.begin(), v.end());
  const double lo = v[v.size() / 100], hi = std::max(v[v.size() * 99 / 100], v[v.size() / 100] + 1.0f);
  cv::Mat out;
  f.convertTo(out, CV_8U, 255.0 / (hi - lo), -lo * 255.0 / (hi - lo));
  return out;
}

enum Peer { SectorBased, Classic, SectorBased2x, Classic2x, kPeers };
const char* const kPeerNames[kPeers] = {"SB", "classic", "SB 2x", "classic 2x"};

/// OpenCV's detectors as its documentation and samples use them.
bool runPeer(Peer p, const cv::Mat& image8, const CheckerboardSpec& spec, Corners& corners) {
  const bool up = p == SectorBased2x || p == Classic2x;
  cv::Mat img = image8;
  if (up) cv::resize(image8, img, cv::Size(), 2, 2, cv::INTER_CUBIC);
  const cv::Size pattern(spec.cols, spec.rows);
  bool found;
  if (p == SectorBased || p == SectorBased2x) {
    found = cv::findChessboardCornersSB(img, pattern, corners,
                                        cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY);
  } else {
    found = cv::findChessboardCorners(img, pattern, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
    if (found)
      cv::cornerSubPix(img, corners, cv::Size(5, 5), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 30, 1e-4));
  }
  if (found && up)
    for (auto& c : corners) c = (c + cv::Point2f(0.5f, 0.5f)) * 0.5f - cv::Point2f(0.5f, 0.5f);
  return found;
}

/// A peer's board is right if its corners are the true ones in some order of the grid (OpenCV
/// promises no particular one).
bool peerCorrect(const Corners& found, const Corners& truth, const CheckerboardSpec& spec, double tolerance) {
  for (const bool fc : {false, true})
    for (const bool fr : {false, true})
      if (worstError(relabel(found, spec, fc, fr), truth) <= tolerance) return true;
  return false;
}

// ------------------------------------------------------------------ running a set

struct Counts {
  int views = 0;
  int peerFound[kPeers] = {}, peerPrecise[kPeers] = {}, peerFalse[kPeers] = {};
  int oursFound = 0, oursPrecise = 0;
  double oursWorst = 0;  ///< largest corner error of our boards that are not false (pixels)
  std::vector<std::string> falseBoards, failures;
  std::vector<BoardDetection> ours;  ///< per view
};

/// A board is false if a corner is half a square or more from its true place (in the
/// documented order for ours, in any order of the grid for OpenCV's): a wrong or mirrored
/// order, a board shifted by a row, a part of the board. It is precise if every corner is within
/// 0.15 squares (at least 1.5 pixels): glare or a speck on a corner pulls it by more.
double falseBoardError(const Corners& truth, const CheckerboardSpec& spec) { return 0.5 * squareSide(truth, spec); }
double preciseError(const Corners& truth, const CheckerboardSpec& spec) { return std::max(1.5, 0.15 * squareSide(truth, spec)); }

Counts runSet(const ImageSet& set) {
  Counts c;
  c.views = static_cast<int>(set.views.size());
  struct Result {
    bool peer[kPeers] = {}, peerPrecise[kPeers] = {}, peerFalse[kPeers] = {};
    BoardDetection ours;
    double error = 0;
  };
  std::vector<Result> results(set.views.size());
  tbb::parallel_for(size_t(0), set.views.size(), [&](size_t i) {
    const View& v = set.views[i];
    Result& r = results[i];
    const cv::Mat in = peerInput(v.image);
    for (int p = 0; p < kPeers; ++p) {
      Corners corners;
      r.peer[p] = runPeer(static_cast<Peer>(p), in, set.spec, corners);
      r.peerPrecise[p] = r.peer[p] && peerCorrect(corners, v.truth, set.spec, preciseError(v.truth, set.spec));
      r.peerFalse[p] = r.peer[p] && !peerCorrect(corners, v.truth, set.spec, falseBoardError(v.truth, set.spec));
    }
    r.ours = detectCheckerboard(v.image, set.spec);
    if (r.ours.found) r.error = worstError(r.ours.corners, v.truth);
  });
  for (size_t i = 0; i < results.size(); ++i) {
    const Result& r = results[i];
    const View& v = set.views[i];
    c.ours.push_back(r.ours);
    for (int p = 0; p < kPeers; ++p) {
      c.peerFound[p] += r.peer[p];
      c.peerPrecise[p] += r.peerPrecise[p];
      c.peerFalse[p] += r.peerFalse[p];
    }
    if (!r.ours.found) {
      c.failures.push_back(v.name + ": " + r.ours.failure);
      continue;
    }
    ++c.oursFound;
    if (r.error >= falseBoardError(v.truth, set.spec)) {
      c.falseBoards.push_back(v.name + " (" + r.ours.method + ", a corner " + std::to_string(r.error) + " px off)");
      continue;
    }
    c.oursPrecise += r.error <= preciseError(v.truth, set.spec);
    c.oursWorst = std::max(c.oursWorst, r.error);
    if (r.error > preciseError(v.truth, set.spec))
      std::printf("    imprecise: %s, %s, a corner %.2f px off (squares of %.1f px)\n", v.name.c_str(), r.ours.method.c_str(),
                  r.error, squareSide(v.truth, set.spec));
  }
  std::printf("%-52s %2d views | found/precise/false: ", set.name.c_str(), c.views);
  for (int p = 0; p < kPeers; ++p) std::printf("%s %d/%d/%d, ", kPeerNames[p], c.peerFound[p], c.peerPrecise[p], c.peerFalse[p]);
  std::printf("ours %d/%d/%zu, worst corner %.2f px\n", c.oursFound, c.oursPrecise, c.falseBoards.size(), c.oursWorst);
  for (const auto& f : c.falseBoards) std::printf("    FALSE BOARD %s\n", f.c_str());
  return c;
}

Counts expectAtLeastTheBestPeerAndNoFalseBoard(const ImageSet& set) {
  EXPECT_FALSE(set.views.empty());
  const Counts c = runSet(set);
  EXPECT_GE(c.oursFound, *std::max_element(std::begin(c.peerFound), std::end(c.peerFound))) << set.name;
  EXPECT_GE(c.oursPrecise, *std::max_element(std::begin(c.peerPrecise), std::end(c.peerPrecise))) << set.name;
  EXPECT_TRUE(c.falseBoards.empty()) << set.name << ": " << c.falseBoards.size() << " false boards, e.g. " << c.falseBoards.front();
  // Every rejected view says what was tried.
  for (const auto& f : c.failures) {
    EXPECT_NE(f.find("sector-based"), std::string::npos) << f;
    EXPECT_NE(f.find("classic"), std::string::npos) << f;
  }
  return c;
}

// ------------------------------------------------------------------ real boards, degraded

const int kSampleViews[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14};

struct Degradation {
  cv::Size size;            ///< output size (empty: 640x480)
  bool mirror = false;      ///< as the Kinect v2 SDK writes its images
  double offset = 0, gain = 1, gamma = 1;  ///< out = offset + gain * in^gamma (in, out in 0..1)
  double vignette = 0;      ///< brightness falls by this fraction at the image corners
  bool sixteenBit = false;  ///< 16-bit with a long tail: glare from a near object, saturated specks
  double noise = 0;         ///< grey levels (8-bit) or amplitude units (16-bit), one sigma
};

/// A real undegraded board: the sector-based detector's corners on the clean image, in board
/// order (corner 0 at the dark end), decided on the clean image from the cells at the two ends
/// (an outer square has the colour of the cell diagonally inside it); false if there is no
/// board or the end cells are not clearly one dark and one light.
bool cleanTruth(const cv::Mat& grey, const CheckerboardSpec& spec, Corners& truth) {
  if (!cv::findChessboardCornersSB(grey, cv::Size(spec.cols, spec.rows), truth,
                                   cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY))
    return false;
  auto cellMean = [&](int col, int row) {
    const auto i = static_cast<size_t>(row * spec.cols + col), cols = static_cast<size_t>(spec.cols);
    const cv::Point2f centre = 0.25f * (truth[i] + truth[i + 1] + truth[i + cols] + truth[i + cols + 1]);
    return cv::mean(grey(cv::Rect(static_cast<int>(centre.x) - 2, static_cast<int>(centre.y) - 2, 5, 5)))[0];
  };
  const double first = cellMean(0, 0), last = cellMean(spec.cols - 2, spec.rows - 2);
  if (std::abs(first - last) < 60) return false;
  if (first > last) std::reverse(truth.begin(), truth.end());
  return true;
}

cv::Mat degrade(const cv::Mat& grey, const Degradation& d, std::uint64_t seed, Corners& truth) {
  cv::Mat f;
  grey.convertTo(f, CV_32F, 1.0 / 255);
  if (d.mirror) {
    cv::flip(f, f, 1);
    for (auto& p : truth) p.x = static_cast<float>(f.cols - 1) - p.x;
  }
  const cv::Size size = d.size.empty() ? f.size() : d.size;
  if (size != f.size()) {
    const float sx = static_cast<float>(size.width) / static_cast<float>(f.cols), sy = static_cast<float>(size.height) / static_cast<float>(f.rows);
    cv::resize(f, f, size, 0, 0, cv::INTER_AREA);
    for (auto& p : truth) p = cv::Point2f((p.x + 0.5f) * sx - 0.5f, (p.y + 0.5f) * sy - 0.5f);
  }
  cv::RNG rng(seed);
  const double halfDiagonal = 0.5 * std::hypot(size.width, size.height);
  cv::Mat out(size, d.sixteenBit ? CV_16UC1 : CV_8UC1);
  // 16-bit: a near object at a random image corner glares into saturation with a long tail.
  const cv::Point2d glare(rng.uniform(0, 2) * (size.width - 1), rng.uniform(0, 2) * (size.height - 1));
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const double r = std::hypot(x - 0.5 * (size.width - 1), y - 0.5 * (size.height - 1)) / halfDiagonal;
      double v = (d.offset + d.gain * std::pow(static_cast<double>(f.at<float>(y, x)), d.gamma)) * (1 - d.vignette * r * r);
      if (d.sixteenBit) {
        const double g = std::hypot(x - glare.x, y - glare.y) / (0.1 * size.width);
        v = 65535 * v + 200000 * std::exp(-g * g) + 3000 / (1 + g * g) + d.noise * rng.gaussian(1.0);
        if (rng.uniform(0.0, 1.0) < 0.003) v = 65535;  // specks of glare off shiny bits
        out.at<std::uint16_t>(y, x) = cv::saturate_cast<std::uint16_t>(v);
      } else {
        out.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(255 * v + d.noise * rng.gaussian(1.0));
      }
    }
  return out;
}

ImageSet realSet(const std::string& name, const std::string& dir, const std::vector<std::string>& sides, const Degradation& d) {
  ImageSet set{name, {9, 6, 0.025}, {}};
  std::uint64_t seed = 1;
  for (const auto& side : sides)
    for (int v : kSampleViews) {
      char file[32];
      std::snprintf(file, sizeof file, "%s%02d.jpg", side.c_str(), v);
      const cv::Mat grey = cv::imread((std::filesystem::path(dir) / file).string(), cv::IMREAD_GRAYSCALE);
      Corners truth;
      if (grey.empty() || !cleanTruth(grey, set.spec, truth)) continue;  // no truth: not a view of the set
      View view{file, {}, {}};
      view.image = degrade(grey, d, seed++, truth);
      view.truth = documentedOrder(truth, set.spec, d.mirror);
      set.views.push_back(std::move(view));
    }
  return set;
}

std::string sampleDir() {
  std::string dir;
  const std::string root = test::sharedDataDir();
  if (root.empty() || !std::filesystem::exists(std::filesystem::path(root) / "opencv_stereo_chessboard_9x6/left01.jpg")) return {};
  return (std::filesystem::path(root) / "opencv_stereo_chessboard_9x6").string();
}

#define TOF_REQUIRE_SAMPLE_DIR(dir)                                                 \
  const std::string dir = sampleDir();                                              \
  if (dir.empty()) GTEST_SKIP() << "opencv_stereo_chessboard_9x6 not in the shared data"

TEST(CheckerboardRealDegraded, DarkLowContrast8Bit640x480) {
  TOF_REQUIRE_SAMPLE_DIR(dir);
  Degradation d;
  d.offset = 0.015, d.gain = 0.13, d.gamma = 1.6, d.noise = 1.2;  // grey levels about 4..37
  expectAtLeastTheBestPeerAndNoFalseBoard(realSet("real 9x6, dark low-contrast 8-bit 640x480", dir, {"left"}, d));
}

TEST(CheckerboardRealDegraded, LongTailed16BitWithGlareAndSaturatedSpecks512x384) {
  TOF_REQUIRE_SAMPLE_DIR(dir);
  Degradation d;
  d.size = {512, 384}, d.sixteenBit = true, d.offset = 0.004, d.gain = 0.05, d.vignette = 0.5, d.noise = 40;
  expectAtLeastTheBestPeerAndNoFalseBoard(realSet("real 9x6, 16-bit long tail, glare, specks 512x384", dir, {"right"}, d));
}

TEST(CheckerboardRealDegraded, MirroredVignettedDark320x240) {
  TOF_REQUIRE_SAMPLE_DIR(dir);
  Degradation d;
  d.size = {320, 240}, d.mirror = true, d.offset = 0.02, d.gain = 0.2, d.gamma = 1.4, d.vignette = 0.6, d.noise = 1.5;
  expectAtLeastTheBestPeerAndNoFalseBoard(realSet("real 9x6, mirrored, vignetted, dark 8-bit 320x240", dir, {"left", "right"}, d));
}

TEST(CheckerboardRealDegraded, Noisy176x144) {
  TOF_REQUIRE_SAMPLE_DIR(dir);
  Degradation d;
  d.size = {176, 144}, d.offset = 0.03, d.gain = 0.35, d.vignette = 0.4, d.noise = 2.5;
  expectAtLeastTheBestPeerAndNoFalseBoard(realSet("real 9x6, dim, noisy 176x144", dir, {"left", "right"}, d));
}

// ------------------------------------------------------------------ synthetic rig, made hard

Distortion lens(double k1, double k2, double k3) {
  Distortion d;
  d.coeffs = {k1, k2, 0, 0, k3, 0, 0, 0};
  return d;
}

/// The true corners of frame `index` projected into the ToF camera, board order.
Corners projectedCorners(const synth::SynthSettings& s, const CameraModel& cam, int index) {
  const Eigen::Isometry3d tofFromBoard = synth::tofFromBoard(s, index);
  Corners c;
  for (int r = 0; r < s.board.innerRows; ++r)
    for (int k = 0; k < s.board.innerCols; ++k) {
      Eigen::Vector2d px;
      cam.project(tofFromBoard * Eigen::Vector3d(k * s.board.square, r * s.board.square, 0), px);
      c.emplace_back(static_cast<float>(px.x()), static_cast<float>(px.y()));
    }
  return c;
}

ImageSet synthSet(const std::string& name, const synth::SynthSettings& s, const CameraModel& tof, int frames) {
  Rig rig;
  rig.name = name;
  rig.tof = tof;  // the ToF camera only
  const synth::Renderer renderer(rig, s.tof);
  ImageSet set{name, {s.board.innerCols, s.board.innerRows, s.board.square}, {}};
  for (int i = 0; i < frames; ++i) {
    const io::Frame f = synth::renderFrame(renderer, s, i);
    View v{"frame " + std::to_string(i), f.amplitude, projectedCorners(s, tof, i)};
    if (s.tof.amplitudeBits <= 8) v.image.convertTo(v.image, CV_8U);
    v.truth = documentedOrder(v.truth, set.spec, false);
    set.views.push_back(std::move(v));
  }
  return set;
}

/// The SR4000-like ToF camera of the default rig, its amplitude written as 8 bits with a gamma,
/// saturating on the white squares of near boards, noisy.
TEST(CheckerboardSynthHard, Sr4000Amplitude8BitGammaSaturated176x144) {
  synth::SynthSettings s;
  s.kind = synth::SceneKind::Checkerboard;
  s.board = synth::BoardSpec{9, 6, 0.04, 0.03};
  s.boardDistanceMin = 0.6, s.boardDistanceMax = 1.6;
  s.tof.amplitudeBits = 8, s.tof.amplitudeGamma = 2.2, s.tof.amplitudeSaturation = 14000;
  s.tof.amplitudeNoise = 0.03, s.tof.amplitudeReadNoise = 60;
  expectAtLeastTheBestPeerAndNoFalseBoard(synthSet("synth 9x6, SR4000 8-bit gamma, saturated 176x144", s, synth::syntheticRig().tof, 16));
}

/// A Kinect v2-like IR camera (512x424), the board small and far, dark and of low IR contrast
/// (inkjet black), 8-bit linear: what the real Kinect views look like. Also mirrored,
/// as the Kinect v2 SDK writes it; its 7x5 board shows the mirroring.
synth::SynthSettings kinectLike() {
  synth::SynthSettings s;
  s.kind = synth::SceneKind::Checkerboard;
  s.board = synth::BoardSpec{7, 5, 0.05, 0.03};
  s.board.darkNir = 0.25, s.board.lightNir = 0.8;
  s.boardDistanceMin = 1.2, s.boardDistanceMax = 2.4;
  s.tof.amplitudeBits = 8, s.tof.amplitudeSaturation = 30000;
  s.tof.amplitudeNoise = 0.04, s.tof.amplitudeReadNoise = 50;
  return s;
}
const CameraModel kKinect("kinect2 ir", 512, 424, Intrinsics{365.5, 365.5, 257.0, 205.0}, lens(0.09, -0.27, 0.09));

TEST(CheckerboardSynthHard, KinectLikeSmallDarkLowContrastBoard512x424AndMirrored) {
  const ImageSet straight = synthSet("synth 7x5, Kinect-like dark low-contrast far 512x424", kinectLike(), kKinect, 8);
  const Counts c = expectAtLeastTheBestPeerAndNoFalseBoard(straight);
  for (size_t i = 0; i < c.ours.size(); ++i) EXPECT_FALSE(c.ours[i].mirrored) << straight.views[i].name;
  // The same views mirrored, as the Kinect v2 SDK writes them: found in the mirrored board's order, and said to be mirrored (the 7x5 board shows it).
  ImageSet mirrored = straight;
  mirrored.name = "synth 7x5, Kinect-like, mirrored 512x424";
  for (auto& v : mirrored.views) {
    cv::flip(v.image, v.image, 1);
    Corners truth = v.truth;  // documented order of the unmirrored view: board order or its 180-degree turn
    for (auto& p : truth) p.x = static_cast<float>(v.image.cols - 1) - p.x;
    v.truth = documentedOrder(truth, mirrored.spec, true);
  }
  const Counts m = expectAtLeastTheBestPeerAndNoFalseBoard(mirrored);
  for (size_t i = 0; i < m.ours.size(); ++i) {
    if (m.ours[i].found) {
      EXPECT_TRUE(m.ours[i].mirrored) << mirrored.views[i].name;
    }
  }
}

/// An Azure Kinect-like camera (640x576 NFOV), 16-bit, the board near enough to saturate.
TEST(CheckerboardSynthHard, AzureLike16BitSaturatingNearBoard640x576) {
  synth::SynthSettings s;
  s.kind = synth::SceneKind::Checkerboard;
  s.board = synth::BoardSpec{9, 6, 0.04, 0.03};
  s.boardDistanceMin = 0.5, s.boardDistanceMax = 1.0;
  s.tof.amplitudeSaturation = 30000, s.tof.amplitudeNoise = 0.03, s.tof.amplitudeReadNoise = 40;
  const CameraModel azure("azure nfov", 640, 576, Intrinsics{504.0, 504.0, 321.0, 331.0}, lens(-0.05, 0.02, 0));
  expectAtLeastTheBestPeerAndNoFalseBoard(synthSet("synth 9x6, Azure-like 16-bit saturating 640x576", s, azure, 6));
}

// ------------------------------------------------------------------ normalisation and failures

TEST(CheckerboardDetection, StretchLeavesASaturatedClusterOutOfThePercentiles) {
  // Long-tailed 16-bit amplitude: the scene between 300 and 3000, 2 % clipped at 65535.
  cv::Mat img(100, 100, CV_16UC1);
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 100; ++x) img.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(y < 2 ? 65535 : 300 + 27 * x);
  const cv::Mat out = normaliseForDetection(img, 1, 99);
  // The scene spans (almost) the whole 8-bit range, the clipped pixels stay white.
  EXPECT_LE(out.at<std::uint8_t>(50, 1), 5);
  EXPECT_GE(out.at<std::uint8_t>(50, 98), 250);
  EXPECT_NEAR(out.at<std::uint8_t>(50, 50), 128, 6);
  EXPECT_EQ(out.at<std::uint8_t>(0, 50), 255);
}

TEST(CheckerboardDetection, AFailureSaysWhatWasTried) {
  const BoardDetection d = detectCheckerboard(cv::Mat(144, 176, CV_16UC1, cv::Scalar(1000)), {9, 6, 0.04});
  EXPECT_FALSE(d.found);
  for (const char* word : {"no 9x6 board found", "sector-based", "classic", "4x", "1x", "2x", "CLAHE"})
    EXPECT_NE(d.failure.find(word), std::string::npos) << word << " in: " << d.failure;
}

TEST(CheckerboardDetection, ARejectedBoardSaysWhichDetectorFoundWhat) {
  // A 12x9 board looked for as 9x6: whatever a detector locks onto is refused, with the reason.
  synth::SynthSettings s;
  s.kind = synth::SceneKind::Checkerboard;
  s.board = synth::BoardSpec{12, 9, 0.03, 0.03};
  const synth::Renderer renderer(synth::syntheticRig(), s.tof);
  int explained = 0;
  for (int frame = 0; frame < 2; ++frame) {
    const io::Frame f = synth::renderFrame(renderer, s, frame);
    const BoardDetection d = detectCheckerboard(f.colour[0], {9, 6, 0.03});
    EXPECT_FALSE(d.found) << "frame " << frame;
    if (d.failure.find("no usable 9x6 board") != std::string::npos) {
      ++explained;
      EXPECT_NE(d.failure.find("detector at "), std::string::npos) << d.failure;
      EXPECT_NE(d.failure.find("found corners, but "), std::string::npos) << d.failure;
    }
    std::printf("frame %d: %s\n", frame, d.failure.c_str());
  }
  EXPECT_GT(explained, 0);
}

}  // namespace
}  // namespace tof::calib
