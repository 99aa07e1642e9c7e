#pragma once
// Renders scenes as the rig's cameras see them: the ToF camera with its physics (amplitude,
// noise, invalid and mixed pixels) and the colour cameras, each from its own viewpoint.
#include <cstdint>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "core/camera/rig.h"
#include "core/synth/scene.h"

namespace tof::synth {

struct ToFSimulation {
  int supersampling = 3;             ///< sub-rays per pixel side; edge pixels mix what they see
  double modulationHz = 30e6;        ///< SR4000 default: 5 m non-ambiguity range
  double amplitudeAt1m = 20000;      ///< returned amplitude for albedo 1, normal incidence, 1 m
  double noiseAtReference = 0.004;   ///< depth sigma (m) for albedo 0.8 at 1.3 m (SR4000 tests)
  double invalidBelowAmplitude = 600;///< the sensor flags pixels this dark as invalid (NaN depth)
  double illuminationFalloff = 3;    ///< LED light falls as cos^n of the angle off the optical axis
  double amplitudeNoise = 0.01;      ///< relative amplitude noise (one sigma)
  double amplitudeReadNoise = 8;     ///< additive amplitude noise (one sigma, amplitude units)
  /// What the camera writes: the amplitude clips at `amplitudeSaturation` (near, bright
  /// surfaces saturate), then out = (2^amplitudeBits - 1) (a / amplitudeSaturation)^(1 / gamma),
  /// rounded. 8 bits with a gamma is what IR viewers and SDK exports give (the Kinect v2's).
  /// The defaults (65535, 1, 16) write the amplitude itself. Depth validity and confidence
  /// always come from the amplitude before this.
  double amplitudeSaturation = 65535;
  double amplitudeGamma = 1;
  int amplitudeBits = 16;
  bool noise = true;                 ///< off: exact depths, for tests of the geometry
  /// A systematic distance error as real ToF cameras have (the SR4000's "wiggling"): the range
  /// reads e0 + e1 r + e2 r^2 ... metres too long at true range r. Empty: none.
  std::vector<double> systematicError;
};

struct ToFImages {
  cv::Mat depth;       ///< CV_32FC1 metres (z), NaN invalid
  cv::Mat amplitude;   ///< CV_16UC1 (values up to 2^amplitudeBits - 1)
  cv::Mat confidence;  ///< CV_16UC1, falls as the expected noise grows
  cv::Mat labels;      ///< CV_16UC1 class of the surface at each pixel centre (0: nothing)
};

class Renderer {
 public:
  explicit Renderer(Rig rig, ToFSimulation sim = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  const Rig& rig() const { return rig_; }
  ToFImages renderToF(const Scene& scene, std::uint64_t seed) const;
  /// BGR, CV_8UC3, the size of colour camera `index`.
  cv::Mat renderColour(const Scene& scene, size_t index, std::uint64_t seed) const;

 private:
  struct RayTables;
  Rig rig_;
  ToFSimulation sim_;
  std::unique_ptr<RayTables> rays_;
};

}  // namespace tof::synth
