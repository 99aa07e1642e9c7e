#pragma once
// Scenes for the synthetic rig: rigid parts (boxes, tubes, ellipsoids, planes) with procedural
// solid textures, grouped into labelled objects, in a world frame whose z axis points up and
// whose table top is the plane z = 0.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace tof::synth {

enum class Texture {
  Uniform,  ///< colour a everywhere
  Stripes,  ///< bands of a and b along local x, period `scale`
  Checker,  ///< 3D checker of a and b, cell `scale`
  Noise,    ///< a modulated by smooth value noise of feature size `scale`
  Wood,     ///< wavy bands between a and b (the table)
  Board,    ///< a calibration checkerboard: see Part::boardSquare
};

/// A surface's reflectance: visible colour (linear 0..1 RGB) and near-infrared albedo, which
/// is what the ToF camera sees. Textures blend between the a and b values.
struct Material {
  Eigen::Vector3d rgbA{0.5, 0.5, 0.5}, rgbB{0.5, 0.5, 0.5};
  double nirA = 0.5, nirB = 0.5;
  Texture texture = Texture::Uniform;
  double scale = 0.01;  ///< metres
};

enum class Shape {
  Box,        ///< centred at the local origin, half extents `size`
  Tube,       ///< cylinder along local z from 0 to size.z, radius size.x; open top if innerRadius > 0
  Ellipsoid,  ///< centred at the local origin, radii `size`; the part below local z = clipZ is cut off
  Plane,      ///< the local plane z = 0 facing +z, unbounded
};

struct Part {
  Shape shape = Shape::Box;
  Eigen::Isometry3d worldFromLocal = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size{0.1, 0.1, 0.1};
  double innerRadius = 0;  ///< Tube: > 0 makes an open container with walls size.x - innerRadius thick
  double innerFloor = 0;   ///< Tube: height of the inside floor
  double clipZ = -1e9;     ///< Ellipsoid: cut below this local z
  Material material;
  Eigen::Vector3d textureOffset = Eigen::Vector3d::Zero();  ///< texture at (local point + offset)
  // Board texture: square size, inner corners, white margin around the squares.
  double boardSquare = 0.03;
  int boardCols = 0, boardRows = 0;
};

struct Object {
  std::uint16_t classId = 1;
  int instance = 0;  ///< which instance of its category
  std::vector<Part> parts;
  bool bounded = true;  ///< false for planes; bounded objects are culled by their sphere
  /// The object's own frame in the world as makeObject placed it (origin on the table, z up).
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0;
};

/// The room light as the colour cameras see it: a surface of colour c and normal n looks
/// c * (ambient + key * max(0, n . keyDirection)), per channel. The ToF camera brings its own
/// light and ignores this. The defaults are daylight (lighting level 1).
struct Lighting {
  Eigen::Vector3d ambient = Eigen::Vector3d::Constant(0.38);
  Eigen::Vector3d key = Eigen::Vector3d::Constant(0.62);
  Eigen::Vector3d keyDirection = Eigen::Vector3d(0.3, -0.4, 1.0).normalized();  ///< towards the light
  double colourNoise = 0.008;  ///< colour cameras' noise, one sigma on the 0..1 scale (dim light: more gain)
};

struct Scene {
  std::vector<Object> objects;
  /// Pose of the ToF camera (x right, y down, z forward) in the world.
  Eigen::Isometry3d worldFromTof = Eigen::Isometry3d::Identity();
  Lighting light;
};

/// Computes the bounding sphere of each bounded object (call after adding its parts).
void finaliseBounds(Object& o);

struct Hit {
  double t = 0;                  ///< ray parameter: point = origin + t * direction
  Eigen::Vector3d normal;        ///< unit, world frame, facing the ray
  Eigen::Vector3d rgb;           ///< surface colour there
  double nir = 0;                ///< near-infrared albedo there
  std::uint16_t classId = 0;     ///< 0: the ray left the scene
  int objectIndex = -1;
};

/// Nearest intersection of origin + t * direction (t > tMin) with the scene.
bool castRay(const Scene& scene, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, Hit& hit,
             double tMin = 1e-6);

}  // namespace tof::synth
