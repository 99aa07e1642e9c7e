#include "core/synth/objects.h"

#include <cmath>

#include "core/error/errors.h"
#include "core/labels/seed_classes.h"

namespace tof::synth {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

Material mat(Vector3d a, double nirA, Texture t = Texture::Uniform, Vector3d b = {}, double nirB = -1,
             double scale = 0.01) {
  Material m;
  m.rgbA = a;
  m.rgbB = t == Texture::Uniform ? a : b;
  m.nirA = nirA;
  m.nirB = nirB < 0 ? nirA : nirB;
  m.texture = t;
  m.scale = scale;
  return m;
}

Isometry3d at(double x, double y, double z, double yaw = 0, double pitch = 0) {
  Isometry3d T = Isometry3d::Identity();
  T.translate(Vector3d(x, y, z));
  T.rotate(Eigen::AngleAxisd(yaw, Vector3d::UnitZ()));
  T.rotate(Eigen::AngleAxisd(pitch, Vector3d::UnitX()));
  return T;
}

Part box(const Isometry3d& objectPose, const Isometry3d& local, Vector3d half, Material m) {
  Part p;
  p.shape = Shape::Box;
  p.worldFromLocal = objectPose * local;
  p.size = half;
  p.material = m;
  return p;
}

Part tube(const Isometry3d& objectPose, double radius, double height, double inner, double innerFloor, Material m) {
  Part p;
  p.shape = Shape::Tube;
  p.worldFromLocal = objectPose;
  p.size = Vector3d(radius, radius, height);
  p.innerRadius = inner;
  p.innerFloor = innerFloor;
  p.material = m;
  return p;
}

Part ellipsoid(const Isometry3d& objectPose, const Isometry3d& local, Vector3d radii, double clipZ, Material m) {
  Part p;
  p.shape = Shape::Ellipsoid;
  p.worldFromLocal = objectPose * local;
  p.size = radii;
  p.clipZ = clipZ;
  p.material = m;
  return p;
}

// Per instance (0..3): a size factor and two colours, so instances of a category differ the way
// four real cups do.
const double kSize[kInstancesPerCategory] = {1.0, 0.85, 1.15, 0.95};

Vector3d rgb(int r, int g, int b) { return Vector3d(r, g, b) / 255.0; }

}  // namespace

std::uint16_t classIdOf(Category c) { return static_cast<std::uint16_t>(2 + static_cast<int>(c)); }

std::string categoryName(Category c) {
  static const labels::ClassTable all = tabletopClasses(kTabletopCategoryCount);
  const labels::ClassInfo* info = all.find(classIdOf(c));
  return info ? info->name : "?";
}

labels::ClassTable tabletopClasses(int categories) { return labels::seedClasses(categories); }

labels::ClassTable checkerboardClasses() {
  labels::ClassTable t;
  t.add(labels::ClassInfo{kBackgroundClass, "background", labels::Rgb{40, 40, 40}});
  t.add(labels::ClassInfo{kCheckerboardClass, "checkerboard", labels::Rgb{250, 250, 250}});
  return t;
}

double footprintRadius(Category c, int instance) {
  const double s = kSize[instance % kInstancesPerCategory];
  switch (c) {
    case Category::Cup: return 0.055 * s;
    case Category::Apple: return 0.045 * s;
    case Category::Bin: return 0.075 * s;
    case Category::Book: return 0.135 * s;
    case Category::Mouse: return 0.065 * s;
    case Category::Puncher: return 0.085 * s;
    case Category::Stapler: return 0.095 * s;
    case Category::Bowl: return 0.065 * s;
    case Category::Bottle: return 0.035 * s;
    case Category::Can: return 0.034 * s;
    case Category::Ball: return 0.055 * s;
  }
  return 0.1;
}

Object makeObject(Category c, int instance, double x, double y, double yaw) {
  if (instance < 0 || instance >= kInstancesPerCategory)
    throw InvalidArgumentError("object instance " + std::to_string(instance) + " is outside 0..3");
  const double s = kSize[instance];
  const Isometry3d pose = at(x, y, 0, yaw);
  Object o;
  o.classId = classIdOf(c);
  o.instance = instance;
  o.pose = pose;
  auto& parts = o.parts;
  switch (c) {
    case Category::Cup: {
      const Vector3d body[4] = {rgb(240, 240, 235), rgb(200, 30, 30), rgb(40, 70, 170), rgb(240, 200, 40)};
      const Vector3d band[4] = {rgb(30, 90, 200), rgb(250, 250, 250), rgb(250, 250, 250), rgb(120, 60, 20)};
      const double r = 0.040 * s, h = 0.095 * s;
      parts.push_back(tube(pose, r, h, r - 0.004, 0.008, mat(body[instance], 0.75, Texture::Stripes, band[instance], 0.6, 0.035 * s)));
      parts.push_back(box(pose, at(r + 0.012 * s, 0, 0.5 * h), Vector3d(0.012 * s, 0.005, 0.028 * s), mat(body[instance], 0.75)));
      break;
    }
    case Category::Apple: {
      const Vector3d skin[4] = {rgb(190, 20, 25), rgb(120, 190, 40), rgb(200, 60, 30), rgb(230, 200, 50)};
      const Vector3d fleck[4] = {rgb(230, 160, 40), rgb(200, 220, 80), rgb(120, 20, 20), rgb(210, 90, 30)};
      const double r = 0.040 * s;
      parts.push_back(ellipsoid(pose, at(0, 0, 0.9 * r), Vector3d(r, r, 0.9 * r), -0.9 * r,
                                mat(skin[instance], 0.7, Texture::Noise, fleck[instance], 0.65, 0.012)));
      Part stem = tube(pose * at(0, 0, 1.75 * r), 0.0025, 0.014, 0, 0, mat(rgb(90, 60, 30), 0.4));
      parts.push_back(stem);
      break;
    }
    case Category::Bin: {
      const Vector3d body[4] = {rgb(90, 90, 95), rgb(30, 30, 35), rgb(40, 110, 60), rgb(160, 160, 170)};
      const double r = 0.07 * s, h = 0.15 * s;
      parts.push_back(tube(pose, r, h, r - 0.003, 0.004,
                           mat(body[instance], 0.45, Texture::Checker, body[instance] * 0.6, 0.3, 0.012)));
      break;
    }
    case Category::Book: {
      const Vector3d cover[4] = {rgb(150, 20, 30), rgb(20, 60, 130), rgb(30, 120, 60), rgb(230, 120, 20)};
      const Vector3d print[4] = {rgb(240, 220, 170), rgb(240, 240, 240), rgb(20, 20, 20), rgb(30, 30, 90)};
      const double w = 0.075 * s, l = 0.11 * s, t = 0.015 * s;
      parts.push_back(box(pose, at(0, 0, t), Vector3d(w - 0.003, l - 0.003, t - 0.002), mat(rgb(245, 240, 225), 0.85, Texture::Stripes, rgb(215, 210, 195), 0.8, 0.002)));
      const Material coverMat = mat(cover[instance], 0.6, Texture::Stripes, print[instance], 0.7, 0.05 * s);
      parts.push_back(box(pose, at(0, 0, 0.001), Vector3d(w, l, 0.001), coverMat));
      parts.push_back(box(pose, at(0, 0, 2 * t - 0.001), Vector3d(w, l, 0.001), coverMat));
      parts.push_back(box(pose, at(-w + 0.001, 0, t), Vector3d(0.001, l, t), coverMat));
      break;
    }
    case Category::Mouse: {
      const Vector3d shell[4] = {rgb(35, 35, 38), rgb(200, 200, 205), rgb(40, 40, 120), rgb(150, 20, 20)};
      parts.push_back(ellipsoid(pose, at(0, 0, 0), Vector3d(0.031 * s, 0.055 * s, 0.036 * s), 0,
                                mat(shell[instance], instance == 0 ? 0.2 : 0.55)));
      parts.push_back(box(pose, at(0, 0.038 * s, 0.026 * s), Vector3d(0.0008, 0.014 * s, 0.004), mat(rgb(10, 10, 10), 0.1)));
      break;
    }
    case Category::Puncher: {
      const Vector3d body[4] = {rgb(60, 60, 65), rgb(30, 80, 170), rgb(190, 30, 40), rgb(210, 210, 215)};
      const double hw = 0.05 * s, hl = 0.065 * s;
      parts.push_back(box(pose, at(0, 0, 0.012 * s), Vector3d(hw, hl, 0.012 * s), mat(body[instance], 0.5)));
      parts.push_back(box(pose, at(0, -0.005, 0.04 * s, 0, 0.12), Vector3d(0.9 * hw, 0.85 * hl, 0.008 * s),
                          mat(body[instance] * 0.7, 0.45, Texture::Stripes, rgb(220, 220, 220), 0.7, 0.03)));
      parts.push_back(box(pose, at(0, 0, 0.028 * s), Vector3d(0.02 * s, 0.02 * s, 0.012 * s), mat(rgb(170, 170, 175), 0.6)));
      break;
    }
    case Category::Stapler: {
      const Vector3d body[4] = {rgb(25, 25, 28), rgb(190, 25, 30), rgb(30, 60, 150), rgb(220, 220, 225)};
      const double hl = 0.085 * s;
      parts.push_back(box(pose, at(0, 0, 0.008), Vector3d(0.02 * s, hl, 0.008), mat(rgb(160, 160, 165), 0.6)));
      parts.push_back(box(pose, at(0, 0.004, 0.03 * s, 0, 0.06), Vector3d(0.018 * s, 0.95 * hl, 0.013 * s),
                          mat(body[instance], instance == 0 ? 0.18 : 0.5)));
      break;
    }
    case Category::Bowl: {
      // Wide, low and open: a bin's shape at a third of its height.
      const Vector3d glaze[4] = {rgb(245, 245, 240), rgb(30, 110, 180), rgb(200, 90, 40), rgb(60, 140, 90)};
      const Vector3d rim[4] = {rgb(40, 80, 160), rgb(240, 240, 240), rgb(250, 220, 120), rgb(230, 230, 210)};
      const double r = 0.065 * s, h = 0.055 * s;
      parts.push_back(tube(pose, r, h, r - 0.005, 0.008,
                           mat(glaze[instance], 0.7, Texture::Stripes, rim[instance], 0.7, 0.02 * s)));
      break;
    }
    case Category::Bottle: {
      const Vector3d plastic[4] = {rgb(60, 150, 70), rgb(170, 200, 230), rgb(120, 60, 30), rgb(230, 230, 235)};
      const Vector3d label[4] = {rgb(240, 220, 60), rgb(200, 30, 40), rgb(240, 240, 230), rgb(30, 90, 200)};
      const double r = 0.035 * s, h = 0.17 * s;
      parts.push_back(tube(pose, r, h, 0, 0, mat(plastic[instance], 0.55, Texture::Stripes, label[instance], 0.75, 0.03 * s)));
      parts.push_back(tube(pose * at(0, 0, h), 0.4 * r, 0.055 * s, 0, 0, mat(plastic[instance], 0.55)));
      parts.push_back(tube(pose * at(0, 0, h + 0.055 * s), 0.45 * r, 0.012, 0, 0, mat(rgb(240, 240, 240), 0.8)));
      break;
    }
    case Category::Can: {
      const Vector3d paint[4] = {rgb(200, 20, 30), rgb(20, 40, 120), rgb(230, 230, 230), rgb(20, 150, 60)};
      const Vector3d print[4] = {rgb(240, 240, 240), rgb(200, 200, 210), rgb(200, 20, 30), rgb(250, 220, 40)};
      const double r = 0.033 * s, h = 0.115 * s;
      parts.push_back(tube(pose, r, h, 0, 0, mat(paint[instance], 0.6, Texture::Checker, print[instance], 0.7, 0.02)));
      parts.push_back(tube(pose * at(0, 0, h), 0.9 * r, 0.004, 0.8 * r, 0.001, mat(rgb(190, 190, 195), 0.7)));
      break;
    }
    case Category::Ball: {
      const Vector3d panel[4] = {rgb(250, 250, 250), rgb(240, 120, 20), rgb(30, 60, 200), rgb(220, 30, 120)};
      const Vector3d seam[4] = {rgb(20, 20, 20), rgb(30, 30, 30), rgb(250, 250, 250), rgb(250, 230, 60)};
      const double r = 0.055 * s;
      parts.push_back(ellipsoid(pose, at(0, 0, 0.97 * r), Vector3d(r, r, r), -0.95 * r,
                                mat(panel[instance], 0.75, Texture::Checker, seam[instance], 0.5, 0.035 * s)));
      break;
    }
  }
  finaliseBounds(o);
  return o;
}

void addRoom(Scene& scene) {
  Object table;
  table.classId = kBackgroundClass;
  table.parts.push_back(box(Isometry3d::Identity(), at(0, 0, -0.02), Vector3d(0.8, 0.5, 0.02),
                            mat(rgb(170, 125, 80), 0.65, Texture::Wood, rgb(135, 92, 55), 0.58, 0.03)));
  finaliseBounds(table);
  scene.objects.push_back(table);

  Object room;
  room.classId = kBackgroundClass;
  Part floor;
  floor.shape = Shape::Plane;
  floor.worldFromLocal = at(0, 0, -0.75);
  floor.material = mat(rgb(110, 110, 105), 0.4, Texture::Checker, rgb(90, 90, 88), 0.35, 0.3);
  room.parts.push_back(floor);
  Part wall;
  wall.shape = Shape::Plane;
  // Wall 1.1 m behind the table centre, facing the camera (its +z towards -y).
  wall.worldFromLocal = at(0, 1.1, 0) * Isometry3d(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitX()));
  wall.material = mat(rgb(215, 210, 195), 0.8, Texture::Noise, rgb(190, 185, 170), 0.75, 0.2);
  room.parts.push_back(wall);
  finaliseBounds(room);
  scene.objects.push_back(room);
}

Object makeCheckerboard(const BoardSpec& spec, const Isometry3d& worldFromBoard) {
  if (spec.innerCols < 2 || spec.innerRows < 2 || !(spec.square > 0))
    throw InvalidArgumentError("a checkerboard needs at least 2x2 inner corners and a positive square size");
  const double s = spec.square, thick = 0.004;
  const double x0 = -s - spec.margin, x1 = spec.innerCols * s + spec.margin;
  const double y0 = -s - spec.margin, y1 = spec.innerRows * s + spec.margin;
  const Vector3d centre(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.5 * thick);
  Part p = box(worldFromBoard, Isometry3d(Eigen::Translation3d(centre)),
               Vector3d(0.5 * (x1 - x0), 0.5 * (y1 - y0), 0.5 * thick),
               mat(rgb(235, 235, 230), spec.lightNir, Texture::Board, rgb(15, 15, 15), spec.darkNir));
  p.textureOffset = centre;
  p.boardSquare = s;
  p.boardCols = spec.innerCols;
  p.boardRows = spec.innerRows;
  Object o;
  o.classId = kCheckerboardClass;
  o.parts.push_back(p);
  finaliseBounds(o);
  return o;
}

}  // namespace tof::synth
