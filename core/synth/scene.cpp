#include "core/synth/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace tof::synth {
namespace {

using Eigen::Vector3d;
constexpr double kInf = std::numeric_limits<double>::infinity();

// ------------------------------------------------------------------ procedural textures

double latticeValue(std::int64_t x, std::int64_t y, std::int64_t z) {
  std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull ^
                    static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4Full ^
                    static_cast<std::uint64_t>(z) * 0x165667B19E3779F9ull;
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

/// Smooth value noise in [0, 1].
double valueNoise(const Vector3d& p) {
  const Vector3d f(std::floor(p.x()), std::floor(p.y()), std::floor(p.z()));
  const Vector3d r = p - f;
  const Vector3d s(r.x() * r.x() * (3 - 2 * r.x()), r.y() * r.y() * (3 - 2 * r.y()), r.z() * r.z() * (3 - 2 * r.z()));
  const auto ix = static_cast<std::int64_t>(f.x()), iy = static_cast<std::int64_t>(f.y()),
             iz = static_cast<std::int64_t>(f.z());
  double v[2][2][2];
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c) v[a][b][c] = latticeValue(ix + a, iy + b, iz + c);
  auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
  const double x00 = lerp(v[0][0][0], v[1][0][0], s.x()), x10 = lerp(v[0][1][0], v[1][1][0], s.x());
  const double x01 = lerp(v[0][0][1], v[1][0][1], s.x()), x11 = lerp(v[0][1][1], v[1][1][1], s.x());
  return lerp(lerp(x00, x10, s.y()), lerp(x01, x11, s.y()), s.z());
}

/// Blend factor between material a (0) and b (1) at a local point.
double textureBlend(const Part& part, const Vector3d& p) {
  const Material& m = part.material;
  switch (m.texture) {
    case Texture::Uniform: return 0;
    case Texture::Stripes: return std::sin(2 * M_PI * p.x() / m.scale) > 0 ? 1.0 : 0.0;
    case Texture::Checker: {
      const auto parity = static_cast<long>(std::floor(p.x() / m.scale) + std::floor(p.y() / m.scale) +
                                            std::floor(p.z() / m.scale));
      return (parity & 1) ? 1.0 : 0.0;
    }
    case Texture::Noise: return valueNoise(p / m.scale);
    case Texture::Wood: {
      const double n = valueNoise(p / (4 * m.scale));
      return 0.5 + 0.5 * std::sin(2 * M_PI * (p.x() + 0.6 * m.scale * n) / m.scale);
    }
    case Texture::Board: {
      // Squares between the inner corners' outer ring; white (a) margin outside. Local origin
      // is the first inner corner, x along columns, y along rows (OpenCV's object points).
      const double s = part.boardSquare;
      const double ux = p.x() / s, uy = p.y() / s;
      if (ux < -1 || uy < -1 || ux >= part.boardCols || uy >= part.boardRows) return 0;
      const auto parity = static_cast<long>(std::floor(ux) + std::floor(uy));
      return (parity & 1) ? 0.0 : 1.0;  // the square touching the origin diagonally is black
    }
  }
  return 0;
}

// ------------------------------------------------------------------ shape intersections

struct LocalHit {
  double t = kInf;
  Vector3d normal;
};

void consider(LocalHit& best, double t, const Vector3d& n, double tMin) {
  if (t > tMin && t < best.t) {
    best.t = t;
    best.normal = n;
  }
}

void intersectBox(const Vector3d& o, const Vector3d& d, const Vector3d& h, double tMin, LocalHit& best) {
  double t0 = -kInf, t1 = kInf;
  int axis = -1;
  double sign = 0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-15) {
      if (o[i] < -h[i] || o[i] > h[i]) return;
      continue;
    }
    double a = (-h[i] - o[i]) / d[i], b = (h[i] - o[i]) / d[i];
    double s = -1;
    if (a > b) {
      std::swap(a, b);
      s = 1;
    }
    if (a > t0) {
      t0 = a;
      axis = i;
      sign = s;
    }
    t1 = std::min(t1, b);
    if (t0 > t1) return;
  }
  if (axis < 0) return;
  Vector3d n = Vector3d::Zero();
  n[axis] = sign;
  consider(best, t0, n, tMin);
}

/// Both intersections of the ray with the infinite cylinder x^2 + y^2 = r^2, if z is in range.
void intersectCylinderWall(const Vector3d& o, const Vector3d& d, double r, double z0, double z1, double tMin,
                           LocalHit& best) {
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a < 1e-18) return;
  const double b = 2 * (o.x() * d.x() + o.y() * d.y());
  const double c = o.x() * o.x() + o.y() * o.y() - r * r;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return;
  const double sq = std::sqrt(disc);
  for (double t : {(-b - sq) / (2 * a), (-b + sq) / (2 * a)}) {
    const Vector3d p = o + t * d;
    if (p.z() < z0 || p.z() > z1) continue;
    consider(best, t, Vector3d(p.x() / r, p.y() / r, 0), tMin);
  }
}

void intersectDisk(const Vector3d& o, const Vector3d& d, double z, double rMin, double rMax, double tMin,
                   LocalHit& best) {
  if (std::abs(d.z()) < 1e-15) return;
  const double t = (z - o.z()) / d.z();
  const Vector3d p = o + t * d;
  const double r2 = p.x() * p.x() + p.y() * p.y();
  if (r2 > rMax * rMax || r2 < rMin * rMin) return;
  consider(best, t, Vector3d(0, 0, 1), tMin);
}

void intersectTube(const Part& part, const Vector3d& o, const Vector3d& d, double tMin, LocalHit& best) {
  const double R = part.size.x(), H = part.size.z(), ri = part.innerRadius;
  intersectCylinderWall(o, d, R, 0, H, tMin, best);
  intersectDisk(o, d, 0, 0, R, tMin, best);
  if (ri <= 0) {
    intersectDisk(o, d, H, 0, R, tMin, best);
    return;
  }
  intersectDisk(o, d, H, ri, R, tMin, best);               // rim
  intersectCylinderWall(o, d, ri, part.innerFloor, H, tMin, best);  // inside wall
  intersectDisk(o, d, part.innerFloor, 0, ri, tMin, best);  // inside floor
}

void intersectEllipsoid(const Part& part, const Vector3d& o, const Vector3d& d, double tMin, LocalHit& best) {
  const Vector3d& r = part.size;
  const Vector3d os = o.cwiseQuotient(r), ds = d.cwiseQuotient(r);
  const double a = ds.squaredNorm(), b = 2 * os.dot(ds), c = os.squaredNorm() - 1;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return;
  const double sq = std::sqrt(disc);
  for (double t : {(-b - sq) / (2 * a), (-b + sq) / (2 * a)}) {
    const Vector3d p = o + t * d;
    if (p.z() < part.clipZ) continue;
    consider(best, t, p.cwiseQuotient(r.cwiseProduct(r)).normalized(), tMin);
  }
  if (part.clipZ > -r.z()) {
    // The cut face, an ellipse in the plane z = clipZ.
    if (std::abs(d.z()) > 1e-15) {
      const double t = (part.clipZ - o.z()) / d.z();
      const Vector3d p = o + t * d;
      const double e = (p.x() / r.x()) * (p.x() / r.x()) + (p.y() / r.y()) * (p.y() / r.y()) +
                       (p.z() / r.z()) * (p.z() / r.z());
      if (e <= 1) consider(best, t, Vector3d(0, 0, -1), tMin);
    }
  }
}

void intersectPart(const Part& part, const Vector3d& o, const Vector3d& d, double tMin, LocalHit& best) {
  switch (part.shape) {
    case Shape::Box: intersectBox(o, d, part.size, tMin, best); break;
    case Shape::Tube: intersectTube(part, o, d, tMin, best); break;
    case Shape::Ellipsoid: intersectEllipsoid(part, o, d, tMin, best); break;
    case Shape::Plane:
      if (std::abs(d.z()) > 1e-15) consider(best, -o.z() / d.z(), Vector3d(0, 0, 1), tMin);
      break;
  }
}

double partRadius(const Part& p) {
  switch (p.shape) {
    case Shape::Box: return p.size.norm();
    case Shape::Tube: return std::hypot(p.size.x(), p.size.z());
    case Shape::Ellipsoid: return p.size.maxCoeff();
    case Shape::Plane: return kInf;
  }
  return kInf;
}

Vector3d partCentre(const Part& p) {
  if (p.shape == Shape::Tube) return p.worldFromLocal * Vector3d(0, 0, 0.5 * p.size.z());
  return p.worldFromLocal.translation();
}

}  // namespace

void finaliseBounds(Object& o) {
  o.bounded = true;
  for (const auto& p : o.parts)
    if (p.shape == Shape::Plane) o.bounded = false;
  if (!o.bounded || o.parts.empty()) return;
  Vector3d c = Vector3d::Zero();
  for (const auto& p : o.parts) c += partCentre(p);
  c /= static_cast<double>(o.parts.size());
  double r = 0;
  for (const auto& p : o.parts) r = std::max(r, (partCentre(p) - c).norm() + partRadius(p));
  o.centre = c;
  o.radius = r;
}

bool castRay(const Scene& scene, const Vector3d& origin, const Vector3d& direction, Hit& hit, double tMin) {
  double bestT = kInf;
  const Part* bestPart = nullptr;
  Vector3d bestNormalLocal;
  int bestObject = -1;
  const double dd = direction.squaredNorm();
  for (size_t oi = 0; oi < scene.objects.size(); ++oi) {
    const Object& obj = scene.objects[oi];
    if (obj.bounded) {
      // Reject by bounding sphere: distance of the centre from the ray, and its near point.
      const Vector3d oc = obj.centre - origin;
      const double tc = oc.dot(direction) / dd;
      const double dist2 = oc.squaredNorm() - tc * tc * dd;
      if (dist2 > obj.radius * obj.radius) continue;
      const double tNear = tc - std::sqrt(std::max(0.0, obj.radius * obj.radius - dist2) / dd);
      if (tNear > bestT) continue;
    }
    for (const Part& part : obj.parts) {
      const Eigen::Matrix3d Rt = part.worldFromLocal.linear().transpose();
      const Vector3d o = Rt * (origin - part.worldFromLocal.translation());
      const Vector3d d = Rt * direction;
      LocalHit lh;
      lh.t = bestT;
      intersectPart(part, o, d, tMin, lh);
      if (lh.t < bestT) {
        bestT = lh.t;
        bestPart = &part;
        bestNormalLocal = lh.normal;
        bestObject = static_cast<int>(oi);
      }
    }
  }
  if (!bestPart) return false;
  const Vector3d pWorld = origin + bestT * direction;
  const Vector3d pLocal = bestPart->worldFromLocal.inverse() * pWorld;
  Vector3d n = (bestPart->worldFromLocal.linear() * bestNormalLocal).normalized();
  if (n.dot(direction) > 0) n = -n;
  const double blend = textureBlend(*bestPart, pLocal + bestPart->textureOffset);
  const Material& m = bestPart->material;
  hit.t = bestT;
  hit.normal = n;
  hit.rgb = (1 - blend) * m.rgbA + blend * m.rgbB;
  hit.nir = (1 - blend) * m.nirA + blend * m.nirB;
  hit.classId = scene.objects[static_cast<size_t>(bestObject)].classId;
  hit.objectIndex = bestObject;
  return true;
}

}  // namespace tof::synth
