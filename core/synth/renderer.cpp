#include "core/synth/renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

namespace tof::synth {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kSpeedOfLight = 299792458.0;

/// Counter-based random numbers: the same (seed, pixel, stream) always gives the same value,
/// whatever the thread that asks, so renders are reproducible bit for bit in parallel.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double uniform01(std::uint64_t seed, std::uint64_t pixel, std::uint64_t stream) {
  const std::uint64_t h = mix(seed ^ mix(pixel * 0x100000001B3ull + stream));
  return (static_cast<double>(h >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

double gaussian(std::uint64_t seed, std::uint64_t pixel, std::uint64_t stream) {
  const double u1 = uniform01(seed, pixel, 2 * stream), u2 = uniform01(seed, pixel, 2 * stream + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * M_PI * u2);
}

std::vector<Vector3d> rayTable(const CameraModel& cam, int sub) {
  std::vector<Vector3d> rays(static_cast<size_t>(cam.width()) * cam.height() * sub * sub);
  tbb::parallel_for(0, cam.height(), [&](int y) {
    for (int x = 0; x < cam.width(); ++x)
      for (int sy = 0; sy < sub; ++sy)
        for (int sx = 0; sx < sub; ++sx) {
          const Vector2d off((sx + 0.5) / sub - 0.5, (sy + 0.5) / sub - 0.5);
          rays[((static_cast<size_t>(y) * cam.width() + x) * sub + sy) * sub + sx] = cam.ray(Vector2d(x, y) + off);
        }
  });
  return rays;
}

std::uint8_t toByte(double v) { return static_cast<std::uint8_t>(std::clamp(std::lround(v * 255.0), 0L, 255L)); }

}  // namespace

struct Renderer::RayTables {
  std::vector<Vector3d> tof;                  // sub x sub rays per pixel, z = 1
  std::vector<std::vector<Vector3d>> colour;  // one ray per pixel, z = 1
};

Renderer::Renderer(Rig rig, ToFSimulation sim) : rig_(std::move(rig)), sim_(sim), rays_(new RayTables) {
  sim_.supersampling = std::max(1, sim_.supersampling | 1);  // odd, so one sub-ray is the pixel centre
  rays_->tof = rayTable(rig_.tof, sim_.supersampling);
  for (const auto& c : rig_.colour) rays_->colour.push_back(rayTable(c.camera, 1));
}

Renderer::~Renderer() = default;

ToFImages Renderer::renderToF(const Scene& scene, std::uint64_t seed) const {
  const CameraModel& cam = rig_.tof;
  const int w = cam.width(), h = cam.height(), sub = sim_.supersampling, n = sub * sub;
  ToFImages out;
  out.depth.create(h, w, CV_32FC1);
  out.amplitude.create(h, w, CV_16UC1);
  out.confidence.create(h, w, CV_16UC1);
  out.labels.create(h, w, CV_16UC1);
  const Eigen::Matrix3d R = scene.worldFromTof.linear();
  const Vector3d origin = scene.worldFromTof.translation();
  const double phasePerMetre = 4 * M_PI * sim_.modulationHz / kSpeedOfLight;
  const double referenceAmplitude = sim_.amplitudeAt1m * 0.8 / (1.3 * 1.3);
  // The camera's output curve (identity with the defaults).
  const bool linear16 = sim_.amplitudeSaturation >= 65535 && sim_.amplitudeGamma == 1 && sim_.amplitudeBits == 16;
  const double fullScale = std::ldexp(1.0, std::clamp(sim_.amplitudeBits, 1, 16)) - 1;
  auto written = [&](double a) {
    if (linear16) return a;
    return fullScale * std::pow(std::min(a, sim_.amplitudeSaturation) / sim_.amplitudeSaturation, 1.0 / sim_.amplitudeGamma);
  };

  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    Hit hit;
    for (int y = rows.begin(); y != rows.end(); ++y) {
      for (int x = 0; x < w; ++x) {
        const size_t pix = static_cast<size_t>(y) * w + x;
        // The sensor sums the phasors of everything a pixel sees: at a depth edge this mixes a
        // near and a far surface into a depth in between, as real ToF pixels do.
        std::complex<double> phasor(0, 0);
        std::uint16_t label = 0;
        for (int s = 0; s < n; ++s) {
          const Vector3d& r = rays_->tof[pix * n + s];
          if (!castRay(scene, origin, R * r, hit)) continue;
          if (s == n / 2) label = hit.classId;
          const double radial = hit.t * r.norm();
          const double cosIncidence = std::abs(hit.normal.dot((R * r).normalized()));
          const double offAxis = std::pow(1.0 / r.norm(), sim_.illuminationFalloff);
          const double a = sim_.amplitudeAt1m * hit.nir * cosIncidence * offAxis / (radial * radial);
          phasor += std::polar(a, phasePerMetre * radial);
        }
        double amplitude = std::abs(phasor) / n;
        double phase = std::arg(phasor);
        if (phase < 0) phase += 2 * M_PI;
        double radial = phase / phasePerMetre;
        double systematic = 0;
        for (size_t k = 0; k < sim_.systematicError.size(); ++k) systematic += sim_.systematicError[k] * std::pow(radial, static_cast<double>(k));
        radial += systematic;
        const double sigma = sim_.noiseAtReference * referenceAmplitude / std::max(amplitude, 1.0);
        if (sim_.noise) {
          amplitude = amplitude * (1 + sim_.amplitudeNoise * gaussian(seed, pix, 0)) + sim_.amplitudeReadNoise * gaussian(seed, pix, 1);
          radial += sigma * gaussian(seed, pix, 2);
        }
        amplitude = std::clamp(amplitude, 0.0, 65535.0);
        const double centreNorm = rays_->tof[pix * n + n / 2].norm();
        const bool valid = amplitude >= sim_.invalidBelowAmplitude && radial > 0;
        out.depth.at<float>(y, x) = valid ? static_cast<float>(radial / centreNorm) : NAN;
        out.amplitude.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(std::lround(written(amplitude)));
        out.confidence.at<std::uint16_t>(y, x) =
            static_cast<std::uint16_t>(std::lround(65535.0 * std::clamp(1.0 - sigma / 0.05, 0.0, 1.0)));
        out.labels.at<std::uint16_t>(y, x) = label;
      }
    }
  });
  return out;
}

cv::Mat Renderer::renderColour(const Scene& scene, size_t index, std::uint64_t seed) const {
  const ColourCamera& cc = rig_.colour.at(index);
  const int w = cc.camera.width(), h = cc.camera.height();
  // Colour camera in the world: world <- ToF <- colour.
  const Eigen::Isometry3d worldFromColour = scene.worldFromTof * cc.colourFromTof.inverse();
  const Eigen::Matrix3d R = worldFromColour.linear();
  const Vector3d origin = worldFromColour.translation();
  const auto& rays = rays_->colour[index];

  // Sub-pixel rays by bilinear interpolation of the per-pixel table: the lens model is smooth
  // at this scale (error far below 1e-4 px), and it saves an undistortion per sample.
  auto rayAt = [&](double u, double v) {
    const int x0 = std::clamp(static_cast<int>(std::floor(u)), 0, w - 2), y0 = std::clamp(static_cast<int>(std::floor(v)), 0, h - 2);
    const double fx = u - x0, fy = v - y0;
    const size_t i = static_cast<size_t>(y0) * w + x0;
    return ((1 - fx) * (1 - fy)) * rays[i] + (fx * (1 - fy)) * rays[i + 1] + ((1 - fx) * fy) * rays[i + w] +
           (fx * fy) * rays[i + w + 1];
  };
  auto shade = [&](const Vector3d& rayCam, Hit& hit, int& object) {
    object = -1;
    if (!castRay(scene, origin, R * rayCam, hit)) return Vector3d(0.02, 0.02, 0.03);
    object = hit.objectIndex;
    const double diffuse = std::max(0.0, hit.normal.dot(scene.light.keyDirection));
    return Vector3d(hit.rgb.cwiseProduct(scene.light.ambient + scene.light.key * diffuse));
  };

  // Pass 1: one ray through each pixel centre.
  std::vector<Vector3d> colour(static_cast<size_t>(w) * h);
  std::vector<int> object(colour.size());
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rowRange) {
    Hit hit;
    for (int y = rowRange.begin(); y != rowRange.end(); ++y)
      for (int x = 0; x < w; ++x) {
        const size_t pix = static_cast<size_t>(y) * w + x;
        colour[pix] = shade(rays[pix], hit, object[pix]);
      }
  });

  // Pass 2: a camera integrates light over each pixel's area. Where a pixel differs from a
  // neighbour (object or texture edges) average a 3x3 grid of rays over the pixel instead, so
  // edges and checkerboard corners are anti-aliased as in a real image.
  cv::Mat img(h, w, CV_8UC3);
  const double noise = sim_.noise ? scene.light.colourNoise : 0.0;
  const std::uint64_t cameraSeed = mix(seed + 1000003ull * (index + 1));
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rowRange) {
    Hit hit;
    for (int y = rowRange.begin(); y != rowRange.end(); ++y) {
      auto* row = img.ptr<std::uint8_t>(y);
      for (int x = 0; x < w; ++x) {
        const size_t pix = static_cast<size_t>(y) * w + x;
        bool edge = false;
        for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          const size_t n = static_cast<size_t>(ny) * w + nx;
          edge = edge || object[n] != object[pix] || (colour[n] - colour[pix]).cwiseAbs().sum() > 0.1;
        }
        Vector3d c = colour[pix];
        if (edge) {
          c = Vector3d::Zero();
          int unused = 0;
          for (int sy = -1; sy <= 1; ++sy)
            for (int sx = -1; sx <= 1; ++sx)
              c += (sx == 0 && sy == 0) ? colour[pix] : shade(rayAt(x + sx / 3.0, y + sy / 3.0), hit, unused);
          c /= 9.0;
        }
        for (int k = 0; k < 3; ++k) {
          const double v = c[2 - k] + noise * gaussian(cameraSeed, pix, static_cast<std::uint64_t>(k));
          row[3 * x + k] = toByte(v);  // BGR
        }
      }
    }
  });
  return img;
}

}  // namespace tof::synth
