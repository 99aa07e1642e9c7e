#include "core/geometry/surface.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <emmintrin.h>
#include <immintrin.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/error/errors.h"
#include "core/memory/huge_pages.h"

namespace tof::geometry {

void SurfaceSettings::validate() const {
  if (!(radius > 0.0005 && radius < 2))
    throw InvalidArgumentError("the surface radius must be between 0.0005 and 2 m, not " + std::to_string(radius));
  if (minNeighbours < 3) throw InvalidArgumentError("a normal needs at least 3 neighbours");
  if (maxWindowHalf < 1) throw InvalidArgumentError("the maximum window half size must be at least 1 pixel");
}

void rotationOntoSurface(const float n[3], float R[9]) {
  // Rodrigues' formula for the rotation taking a = (0, 0, -1) onto n: with v = a x n and
  // c = a . n, R = I + [v]x + [v]x^2 / (1 + c). Opposite vectors have no shortest rotation;
  // Eigen's quaternion picks one.
  const float vx = n[1], vy = -n[0], c = -n[2];  // v = a x n = (n_y, -n_x, 0), c = -n_z
  if (!(1 + c > 1e-4f)) {
    const Eigen::Vector3d from(0, 0, -1), to(n[0], n[1], n[2]);
    const Eigen::Matrix3d m = Eigen::Quaterniond::FromTwoVectors(from, to).toRotationMatrix();
    for (int r = 0; r < 3; ++r)
      for (int col = 0; col < 3; ++col) R[r * 3 + col] = static_cast<float>(m(r, col));
    return;
  }
  const float k = 1 / (1 + c);
  // [v]x^2 = v v^T - |v|^2 I, with v_z = 0.
  const float v2 = vx * vx + vy * vy;
  R[0] = 1 + k * (vx * vx - v2), R[1] = k * vx * vy, R[2] = vy;
  R[3] = k * vx * vy, R[4] = 1 + k * (vy * vy - v2), R[5] = -vx;
  R[6] = -vy, R[7] = vx, R[8] = 1 - k * v2;
}

namespace {

/// The invariants of the characteristic polynomial det(l I - C) = l^3 - i1 l^2 + i2 l - i3.
struct Invariants {
  double i1 = 0, i2 = 0, i3 = 0;
  Invariants() = default;
  explicit Invariants(const double c[6]) {
    const double c00 = c[0], c11 = c[1], c22 = c[2], c01 = c[3], c02 = c[4], c12 = c[5];
    i1 = c00 + c11 + c22;
    i2 = c00 * c11 + c11 * c22 + c22 * c00 - c01 * c01 - c02 * c02 - c12 * c12;
    i3 = c00 * c11 * c22 + 2 * c01 * c02 * c12 - c12 * c12 * c00 - c02 * c02 * c11 - c01 * c01 * c22;
  }
};

/// One Newton step towards the smallest root l0 from l (below it): g(l) = det(l I - C) is
/// negative, increasing and concave left of l0, so Newton's method from 0 climbs to l0 without
/// ever passing it. Sets `stop` when the iteration ends, `converged` if it found the root.
inline void newtonStep(const Invariants& q, double& l, bool& converged, bool& stop) {
  const double g = ((l - q.i1) * l + q.i2) * l - q.i3, dg = (3 * l - 2 * q.i1) * l + q.i2;
  if (!(dg > 0)) {
    stop = true;
    return;
  }
  const double step = -g / dg;
  if (!(step >= 0)) {  // at the root (rounding)
    converged = stop = true;
    return;
  }
  l += step;
  converged = stop = step <= 1e-13 * q.i1;
}

/// From the converged root l0 = l: false where the next eigenvalue is close (a line or a blob,
/// not a surface: Newton's answer and the eigenvector are ill-conditioned), else the eigenvector.
bool eigenvectorOf(const double c[6], const Invariants& q, double l, double& lambda, double v[3]) {
  const double c00 = c[0], c11 = c[1], c22 = c[2], c01 = c[3], c02 = c[4], c12 = c[5];
  // The other two eigenvalues are the roots of t^2 - (i1 - l) t + (i2 - l (i1 - l)).
  const double s = q.i1 - l, p = q.i2 - l * s, disc = std::max(0.0, s * s - 4 * p);
  const double l1 = 0.5 * (s - std::sqrt(disc));
  if (!(l1 - l > 1e-4 * q.i1)) return false;
  lambda = l;
  // Orthogonal to the rows of C - l I: the largest cross product of two of them.
  const double r0[3] = {c00 - l, c01, c02}, r1[3] = {c01, c11 - l, c12}, r2[3] = {c02, c12, c22 - l};
  auto cross = [](const double* a, const double* b, double* out) {
    out[0] = a[1] * b[2] - a[2] * b[1], out[1] = a[2] * b[0] - a[0] * b[2], out[2] = a[0] * b[1] - a[1] * b[0];
    return out[0] * out[0] + out[1] * out[1] + out[2] * out[2];
  };
  double a[3], b[3], d[3];
  const double na = cross(r0, r1, a), nb = cross(r0, r2, b), nd = cross(r1, r2, d);
  const double* best = na >= nb && na >= nd ? a : nb >= nd ? b : d;
  const double nbest = std::max({na, nb, nd});
  if (!(nbest > 0)) return false;
  const double inv = 1 / std::sqrt(nbest);
  for (int k = 0; k < 3; ++k) v[k] = best[k] * inv;
  return true;
}

constexpr int kNewtonIterations = 64;

}  // namespace

bool smallestEigenpair(const double c[6], double& lambda, double v[3]) {
  unsigned char ok = 0;
  smallestEigenpairs(1, c, &lambda, v, &ok);
  return ok != 0;
}

void smallestEigenpairs(int n, const double* c, double* lambda, double* v, unsigned char* ok) {
  // In groups of 8 whose Newton iterations run side by side: each matrix takes the steps it
  // would take alone, but the divisions of different matrices overlap instead of queueing.
  constexpr int kGroup = 8;
  for (int g0 = 0; g0 < n; g0 += kGroup) {
    const int m = std::min(kGroup, n - g0);
    Invariants q[kGroup];
    double l[kGroup];
    bool converged[kGroup], stop[kGroup];
    int running = 0;
    for (int k = 0; k < m; ++k) {
      q[k] = Invariants(c + 6 * (g0 + k));
      l[k] = 0;
      converged[k] = q[k].i1 > 0 && -q[k].i3 >= 0;  // l0 <= 0 (rounding of a flat neighbourhood): it is 0
      stop[k] = converged[k] || !(q[k].i1 > 0);
      running += !stop[k];
    }
    for (int it = 0; it < kNewtonIterations && running > 0; ++it)
      for (int k = 0; k < m; ++k)
        if (!stop[k]) {
          newtonStep(q[k], l[k], converged[k], stop[k]);
          running -= stop[k];
        }
    for (int k = 0; k < m; ++k) {
      const int i = g0 + k;
      ok[i] = q[k].i1 > 0 && converged[k] && eigenvectorOf(c + 6 * i, q[k], l[k], lambda[i], v + 3 * i);
    }
  }
}

namespace {

/// Moments of a neighbourhood: count, sums, sums of products (relative to a reference point
/// to keep the arithmetic well conditioned).
struct Moments {
  double n = 0, x = 0, y = 0, z = 0, xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
};

/// n floats set to NaN, four at a time (a plain loop is not vectorised at -O2).
void fillNaN(float* out, int n) {
  const __m128 nan = _mm_set1_ps(NAN);
  int i = 0;
  for (; i + 4 <= n; i += 4) _mm_storeu_ps(out + i, nan);
  for (; i < n; ++i) out[i] = NAN;
}

/// The covariance of a neighbourhood (c00 c11 c22 c01 c02 c12).
void covarianceOf(const Moments& m, double c[6]) {
  const double mx = m.x / m.n, my = m.y / m.n, mz = m.z / m.n;
  c[0] = m.xx / m.n - mx * mx;
  c[1] = m.yy / m.n - my * my;
  c[2] = m.zz / m.n - mz * mz;
  c[3] = m.xy / m.n - mx * my;
  c[4] = m.xz / m.n - mx * mz;
  c[5] = m.yz / m.n - my * mz;
}

/// Normal, shape and rotation from the covariance c of the neighbourhood of point p, given the
/// smallest eigenpair (l0, eigenvector) where `solved` (smallestEigenpair's answer); otherwise
/// Eigen's closed-form solver finds it here.
void writeGeometry(const double c[6], bool solved, double l0, const double eigenvector[3], const cv::Vec3f& p,
                   cv::Vec3f& normal, cv::Vec4f& shape, float* R) {
  double nv[3] = {eigenvector[0], eigenvector[1], eigenvector[2]};
  if (!solved) {
    Eigen::Matrix3d C;
    C << c[0], c[3], c[4], c[3], c[1], c[5], c[4], c[5], c[2];
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(C);
    l0 = std::max(0.0, es.eigenvalues()[0]);  // ascending
    const Eigen::Vector3d e = es.eigenvectors().col(0).normalized();
    for (int k = 0; k < 3; ++k) nv[k] = e[k];
  }
  if (nv[0] * p[0] + nv[1] * p[1] + nv[2] * p[2] > 0)
    for (double& e : nv) e = -e;  // towards the viewpoint (origin)
  normal = cv::Vec3f(static_cast<float>(nv[0]), static_cast<float>(nv[1]), static_cast<float>(nv[2]));
  const double c200 = c[0], c020 = c[1], c002 = c[2], c110 = c[3], c101 = c[4], c011 = c[5];
  const double i1 = c200 + c020 + c002;
  const double i2 = c200 * c020 + c020 * c002 + c002 * c200 - c011 * c011 - c101 * c101 - c110 * c110;
  const double i3 = c200 * c020 * c002 + 2 * c011 * c101 * c110 - c011 * c011 * c200 - c101 * c101 * c020 -
                    c110 * c110 * c002;
  // Curvature: the smallest eigenvalue over the sum of all three, which is the trace, i1.
  shape = cv::Vec4f(static_cast<float>(i1 > 0 ? std::abs(l0 / i1) : 0.0), static_cast<float>(i1),
                    static_cast<float>(i2), static_cast<float>(i3));
  rotationOntoSurface(normal.val, R);
}

/// The cloud as three planes of floats (X, Y, Z; NaN invalid), each row padded by kPlanePad
/// NaNs: the sphere searches below read four (SSE) or eight (AVX2) columns at a time from a
/// window's column, so up to kWidestRead - 1 past its last one; on the last row that is past the
/// plane's end unless the pad covers it (a 4-float pad: ASan's unknown-crash in
/// latticeSphereMomentsAvx2, GuardPages.SurfaceOnALatticeReadsNothingPastItsPlanes).
constexpr int kWidestRead = 8;
constexpr int kPlanePad = 8;
static_assert(kPlanePad >= kWidestRead - 1, "a row's widest read from its last column must stay in the row's pad");
struct CloudPlanes {
  size_t stride = 0;
  std::vector<float> x, y, z;
};

/// The planes of every k-th row and column (k = 1: the whole cloud): sample (i, j) is pixel (k i, k j).
CloudPlanes planesOf(const cv::Mat& points, int k = 1) {
  CloudPlanes c;
  const int cols = (points.cols + k - 1) / k, rowsK = (points.rows + k - 1) / k;
  c.stride = static_cast<size_t>(cols + kPlanePad);
  for (auto* plane : {&c.x, &c.y, &c.z}) plane->assign(c.stride * static_cast<size_t>(rowsK), NAN);
  tbb::parallel_for(tbb::blocked_range<int>(0, rowsK, 16), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y != rows.end(); ++y) {
      const cv::Vec3f* p = points.ptr<cv::Vec3f>(y * k);
      const size_t row = static_cast<size_t>(y) * c.stride;
      for (int x = 0; x < cols; ++x) {
        const cv::Vec3f& q = p[x * k];
        c.x[row + x] = q[0], c.y[row + x] = q[1], c.z[row + x] = q[2];
      }
    }
  });
  return c;
}

constexpr int kMaxLatticeStride = 32;

/// (a0 + a1) + (a2 + a3): the same order everywhere.
inline double horizontalSum(__m128 a) {
  float v[4];
  _mm_storeu_ps(v, a);
  return static_cast<double>((v[0] + v[1]) + (v[2] + v[3]));
}

/// Moments of the cloud's points within the sphere of squared radius r2 around p, over the
/// window columns x0..x1 of rows y0..y1, relative to p: four columns at a time (SSE), the same
/// distance test as a plain loop (so the same neighbours); each row's sums in float (a few
/// terms of offsets under the radius), added up over the rows in double.
Moments sphereMoments(const CloudPlanes& c, int x0, int x1, int y0, int y1, const cv::Vec3f& p, float r2) {
  const __m128 px = _mm_set1_ps(p[0]), py = _mm_set1_ps(p[1]), pz = _mm_set1_ps(p[2]), radius2 = _mm_set1_ps(r2);
  const __m128 lane = _mm_setr_ps(0, 1, 2, 3), one = _mm_set1_ps(1);
  Moments m;
  for (int yy = y0; yy <= y1; ++yy) {
    const size_t row = static_cast<size_t>(yy) * c.stride;
    const float *rx = &c.x[row], *ry = &c.y[row], *rz = &c.z[row];
    __m128 n = _mm_setzero_ps(), sx = n, sy = n, sz = n, sxx = n, sxy = n, sxz = n, syy = n, syz = n, szz = n;
    for (int xx = x0; xx <= x1; xx += 4) {
      __m128 dx = _mm_sub_ps(_mm_loadu_ps(rx + xx), px), dy = _mm_sub_ps(_mm_loadu_ps(ry + xx), py),
             dz = _mm_sub_ps(_mm_loadu_ps(rz + xx), pz);
      const __m128 d2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
      __m128 in = _mm_cmplt_ps(d2, radius2);  // false for NaN
      if (xx + 3 > x1) in = _mm_and_ps(in, _mm_cmple_ps(lane, _mm_set1_ps(static_cast<float>(x1 - xx))));
      dx = _mm_and_ps(dx, in), dy = _mm_and_ps(dy, in), dz = _mm_and_ps(dz, in);
      n = _mm_add_ps(n, _mm_and_ps(in, one));
      sx = _mm_add_ps(sx, dx), sy = _mm_add_ps(sy, dy), sz = _mm_add_ps(sz, dz);
      sxx = _mm_add_ps(sxx, _mm_mul_ps(dx, dx)), sxy = _mm_add_ps(sxy, _mm_mul_ps(dx, dy)), sxz = _mm_add_ps(sxz, _mm_mul_ps(dx, dz));
      syy = _mm_add_ps(syy, _mm_mul_ps(dy, dy)), syz = _mm_add_ps(syz, _mm_mul_ps(dy, dz)), szz = _mm_add_ps(szz, _mm_mul_ps(dz, dz));
    }
    m.n += horizontalSum(n);
    m.x += horizontalSum(sx), m.y += horizontalSum(sy), m.z += horizontalSum(sz);
    m.xx += horizontalSum(sxx), m.xy += horizontalSum(sxy), m.xz += horizontalSum(sxz);
    m.yy += horizontalSum(syy), m.yz += horizontalSum(syz), m.zz += horizontalSum(szz);
  }
  return m;
}

/// sphereMoments over a lattice's samples (stride 2 and more: windows of a few samples a row),
/// for speed: the float sums run on over up to kRowsPerFlush rows before they are added up in
/// double (sphereMoments reduces every row, which costs more than a short row's four-column
/// steps). The same samples pass the same sphere test; only the order of the float additions
/// differs (relative differences of about 1e-7 in the moments).
constexpr int kRowsPerFlush = 8;
Moments latticeSphereMoments(const CloudPlanes& c, int x0, int x1, int y0, int y1, const cv::Vec3f& p, float r2) {
  const __m128 px = _mm_set1_ps(p[0]), py = _mm_set1_ps(p[1]), pz = _mm_set1_ps(p[2]), radius2 = _mm_set1_ps(r2);
  const __m128 one = _mm_set1_ps(1);
  // The last step's lanes past x1 are masked once for every row.
  const int tail = (x1 - x0 + 1) % 4;
  const __m128 lane = _mm_setr_ps(0, 1, 2, 3);
  const __m128 tailMask = tail == 0 ? _mm_castsi128_ps(_mm_set1_epi32(-1)) : _mm_cmplt_ps(lane, _mm_set1_ps(static_cast<float>(tail)));
  const int lastStep = x0 + ((x1 - x0) / 4) * 4;
  Moments m;
  for (int r0 = y0; r0 <= y1; r0 += kRowsPerFlush) {
    __m128 n = _mm_setzero_ps(), sx = n, sy = n, sz = n, sxx = n, sxy = n, sxz = n, syy = n, syz = n, szz = n;
    const int r1 = std::min(y1, r0 + kRowsPerFlush - 1);
    for (int yy = r0; yy <= r1; ++yy) {
      const size_t row = static_cast<size_t>(yy) * c.stride;
      const float *rx = &c.x[row], *ry = &c.y[row], *rz = &c.z[row];
      for (int xx = x0; xx <= x1; xx += 4) {
        __m128 dx = _mm_sub_ps(_mm_loadu_ps(rx + xx), px), dy = _mm_sub_ps(_mm_loadu_ps(ry + xx), py),
               dz = _mm_sub_ps(_mm_loadu_ps(rz + xx), pz);
        const __m128 d2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
        __m128 in = _mm_cmplt_ps(d2, radius2);  // false for NaN
        if (xx == lastStep) in = _mm_and_ps(in, tailMask);
        dx = _mm_and_ps(dx, in), dy = _mm_and_ps(dy, in), dz = _mm_and_ps(dz, in);
        n = _mm_add_ps(n, _mm_and_ps(in, one));
        sx = _mm_add_ps(sx, dx), sy = _mm_add_ps(sy, dy), sz = _mm_add_ps(sz, dz);
        sxx = _mm_add_ps(sxx, _mm_mul_ps(dx, dx)), sxy = _mm_add_ps(sxy, _mm_mul_ps(dx, dy)), sxz = _mm_add_ps(sxz, _mm_mul_ps(dx, dz));
        syy = _mm_add_ps(syy, _mm_mul_ps(dy, dy)), syz = _mm_add_ps(syz, _mm_mul_ps(dy, dz)), szz = _mm_add_ps(szz, _mm_mul_ps(dz, dz));
      }
    }
    m.n += horizontalSum(n);
    m.x += horizontalSum(sx), m.y += horizontalSum(sy), m.z += horizontalSum(sz);
    m.xx += horizontalSum(sxx), m.xy += horizontalSum(sxy), m.xz += horizontalSum(sxz);
    m.yy += horizontalSum(syy), m.yz += horizontalSum(syz), m.zz += horizontalSum(szz);
  }
  return m;
}

#if defined(__x86_64__) && defined(__GNUC__)
#define TOF_SURFACE_AVX2 1
/// The eight lanes' sum: (a0 + a4) + (a1 + a5) ... as horizontalSum adds four.
__attribute__((target("avx2"))) inline double horizontalSum8(__m256 a) {
  return horizontalSum(_mm_add_ps(_mm256_castps256_ps128(a), _mm256_extractf128_ps(a, 1)));
}

/// latticeSphereMoments eight columns at a time, for processors with AVX2 (chosen at run time;
/// no FMA, so that each product is rounded as in the four-column version).
__attribute__((target("avx2"))) Moments latticeSphereMomentsAvx2(const CloudPlanes& c, int x0, int x1, int y0, int y1,
                                                                 const cv::Vec3f& p, float r2) {
  const __m256 px = _mm256_set1_ps(p[0]), py = _mm256_set1_ps(p[1]), pz = _mm256_set1_ps(p[2]), radius2 = _mm256_set1_ps(r2);
  const __m256 one = _mm256_set1_ps(1);
  const int tail = (x1 - x0 + 1) % 8;
  const __m256 lane = _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256 tailMask = tail == 0 ? _mm256_castsi256_ps(_mm256_set1_epi32(-1))
                                    : _mm256_cmp_ps(lane, _mm256_set1_ps(static_cast<float>(tail)), _CMP_LT_OQ);
  const int lastStep = x0 + ((x1 - x0) / 8) * 8;
  Moments m;
  for (int r0 = y0; r0 <= y1; r0 += kRowsPerFlush) {
    __m256 n = _mm256_setzero_ps(), sx = n, sy = n, sz = n, sxx = n, sxy = n, sxz = n, syy = n, syz = n, szz = n;
    const int r1 = std::min(y1, r0 + kRowsPerFlush - 1);
    for (int yy = r0; yy <= r1; ++yy) {
      const size_t row = static_cast<size_t>(yy) * c.stride;
      const float *rx = &c.x[row], *ry = &c.y[row], *rz = &c.z[row];
      for (int xx = x0; xx <= x1; xx += 8) {
        __m256 dx = _mm256_sub_ps(_mm256_loadu_ps(rx + xx), px), dy = _mm256_sub_ps(_mm256_loadu_ps(ry + xx), py),
               dz = _mm256_sub_ps(_mm256_loadu_ps(rz + xx), pz);
        const __m256 d2 = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_mul_ps(dy, dy)), _mm256_mul_ps(dz, dz));
        __m256 in = _mm256_cmp_ps(d2, radius2, _CMP_LT_OQ);  // false for NaN
        if (xx == lastStep) in = _mm256_and_ps(in, tailMask);
        dx = _mm256_and_ps(dx, in), dy = _mm256_and_ps(dy, in), dz = _mm256_and_ps(dz, in);
        n = _mm256_add_ps(n, _mm256_and_ps(in, one));
        sx = _mm256_add_ps(sx, dx), sy = _mm256_add_ps(sy, dy), sz = _mm256_add_ps(sz, dz);
        sxx = _mm256_add_ps(sxx, _mm256_mul_ps(dx, dx)), sxy = _mm256_add_ps(sxy, _mm256_mul_ps(dx, dy));
        sxz = _mm256_add_ps(sxz, _mm256_mul_ps(dx, dz)), syy = _mm256_add_ps(syy, _mm256_mul_ps(dy, dy));
        syz = _mm256_add_ps(syz, _mm256_mul_ps(dy, dz)), szz = _mm256_add_ps(szz, _mm256_mul_ps(dz, dz));
      }
    }
    m.n += horizontalSum8(n);
    m.x += horizontalSum8(sx), m.y += horizontalSum8(sy), m.z += horizontalSum8(sz);
    m.xx += horizontalSum8(sxx), m.xy += horizontalSum8(sxy), m.xz += horizontalSum8(sxz);
    m.yy += horizontalSum8(syy), m.yz += horizontalSum8(syz), m.zz += horizontalSum8(szz);
  }
  return m;
}
#endif

}  // namespace

int latticeStride(double latticeSpacing, double fx, double z, int windowHalf) {
  if (!(latticeSpacing > 0) || !(z > 0)) return 1;
  const double metric = std::floor(latticeSpacing * fx / z);
  const double k = std::min(metric, static_cast<double>(windowHalf / kMinLatticeSamples));
  return k < 1 ? 1 : k > kMaxLatticeStride ? kMaxLatticeStride : static_cast<int>(k);
}

void sphereWindow(double radius, double fx, double fy, double X, double Y, double Z, int cap, int& halfX, int& halfY) {
  if (!(Z > radius)) {
    halfX = halfY = cap;
    return;
  }
  const double k = radius / (Z - radius);
  halfX = std::clamp(static_cast<int>(std::ceil(fx * k * std::sqrt(1 + (X / Z) * (X / Z)))), 1, cap);
  halfY = std::clamp(static_cast<int>(std::ceil(fy * k * std::sqrt(1 + (Y / Z) * (Y / Z)))), 1, cap);
}

SurfaceGeometry computeSurface(const cv::Mat& points, const CameraModel& camera, const SurfaceSettings& s,
                               const SurfaceEvaluation& e) {
  s.validate();
  if (e.step < 1) throw InvalidArgumentError("the surface grid step must be at least 1");
  if (!(e.latticeSpacing >= 0)) throw InvalidArgumentError("the surface lattice spacing must not be negative");
  if (points.type() != CV_32FC3) throw InvalidArgumentError("surface geometry needs an organized CV_32FC3 cloud");
  if (points.cols != camera.width() || points.rows != camera.height())
    throw InvalidArgumentError("the cloud (" + std::to_string(points.cols) + "x" + std::to_string(points.rows) +
                               ") does not match camera '" + camera.name() + "'");
  const int W = points.cols, H = points.rows;
  SurfaceGeometry g;
  // Huge pages: at 640x480 the three maps are 20 MB, and their first touch 4 KiB at a time
  // took a fifth of a lattice frame in page faults.
  g.normals = memory::hugePageMat(H, W, CV_32FC3);
  g.shape = memory::hugePageMat(H, W, CV_32FC4);
  g.rotation = memory::hugePageMat(H, W, CV_32FC(9));
  const double fx = camera.intrinsics().fx, fy = camera.intrinsics().fy;
  // The exact sphere's test d2 < radius^2 in float, with the float threshold that accepts the
  // same float distances as the double radius^2 (the smallest float not below it).
  const double radius2 = s.radius * s.radius;
  float r2 = static_cast<float>(radius2);
  if (static_cast<double>(r2) < radius2) r2 = std::nextafter(r2, INFINITY);

  // Integral images of the moments, relative to the cloud's mean point.
  // Not zero-filled (at 640x480 that alone takes milliseconds): the row pass writes every cell
  // but the first row and column, which are zeroed here and there.
  std::unique_ptr<std::array<double, 10>[]> integral;
  cv::Vec3d ref(0, 0, 0);
  if (s.neighbourhood == Neighbourhood::IntegralImage) {
    int n = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const cv::Vec3f p = points.at<cv::Vec3f>(y, x);
        if (std::isfinite(p[2])) ref += cv::Vec3d(p[0], p[1], p[2]), ++n;
      }
    if (n > 0) ref /= n;
    integral.reset(new std::array<double, 10>[static_cast<size_t>((W + 1) * (H + 1))]);
    std::fill(integral.get(), integral.get() + W + 1, std::array<double, 10>{});
    // Sums along each row, then down each column: rows, then columns, on every core.
    tbb::parallel_for(tbb::blocked_range<int>(0, H, 8), [&](const tbb::blocked_range<int>& rows) {
      for (int y = rows.begin(); y != rows.end(); ++y) {
        std::array<double, 10> rowSum{};
        integral[static_cast<size_t>((y + 1) * (W + 1))] = rowSum;
        for (int x = 0; x < W; ++x) {
          const cv::Vec3f p = points.at<cv::Vec3f>(y, x);
          if (std::isfinite(p[2])) {
            const double px = p[0] - ref[0], py = p[1] - ref[1], pz = p[2] - ref[2];
            const double v[10] = {1, px, py, pz, px * px, px * py, px * pz, py * py, py * pz, pz * pz};
            for (int k = 0; k < 10; ++k) rowSum[static_cast<size_t>(k)] += v[k];
          }
          integral[static_cast<size_t>((y + 1) * (W + 1) + x + 1)] = rowSum;
        }
      }
    });
    tbb::parallel_for(tbb::blocked_range<int>(1, W + 1, 32), [&](const tbb::blocked_range<int>& cols) {
      for (int y = 1; y < H; ++y) {
        const auto* above = &integral[static_cast<size_t>(y * (W + 1))];
        auto* cell = &integral[static_cast<size_t>((y + 1) * (W + 1))];
        for (int x = cols.begin(); x != cols.end(); ++x)
          for (size_t k = 0; k < 10; ++k) cell[x][k] += above[x][k];
      }
    });
  }

  // The exact sphere's planes: the whole cloud, or on a lattice one set of planes per stride in use.
  const int step = e.step;
  const bool lattice = s.neighbourhood == Neighbourhood::Exact && e.latticeSpacing > 0;
  // One lattice per stride, anchored at pixel (0, 0): a lattice centred on each pixel was tried and
  // is biased (its symmetric samples overstate the window's spread: I1 +6 % on a real Kinect frame,
  // +13 % at 1280x720, against 2.6 % / 4 % for the anchored one, whose offset varies from pixel to
  // pixel).
  std::vector<CloudPlanes> planes(kMaxLatticeStride + 1);
  if (s.neighbourhood == Neighbourhood::Exact) {
    std::vector<char> used(kMaxLatticeStride + 1, 0);
    if (!lattice) used[1] = 1;
    else
      for (int y = 0; y < H; y += step) {
        const cv::Vec3f* row = points.ptr<cv::Vec3f>(y);
        for (int x = 0; x < W; x += step)
          if (std::isfinite(row[x][2])) {
            int hx = 1, hy = 1;
            sphereWindow(s.radius, fx, fy, row[x][0], row[x][1], row[x][2], s.maxWindowHalf, hx, hy);
            used[static_cast<size_t>(latticeStride(e.latticeSpacing, fx, row[x][2], std::min(hx, hy)))] = 1;
          }
      }
    for (int k = 1; k <= kMaxLatticeStride; ++k)
      if (used[static_cast<size_t>(k)]) planes[static_cast<size_t>(k)] = planesOf(points, k);
  }
  std::atomic<int> missing{0};
  tbb::parallel_for(tbb::blocked_range<int>(0, H, 4), [&](const tbb::blocked_range<int>& rows) {
    int localMissing = 0;
    // A row at a time: the covariances of its pixels, then their eigenpairs together.
    std::vector<int> xs(static_cast<size_t>(W));
    std::vector<double> cov(6 * static_cast<size_t>(W)), lambda(static_cast<size_t>(W)), vec(3 * static_cast<size_t>(W));
    std::vector<unsigned char> solved(static_cast<size_t>(W));
    for (int y = rows.begin(); y != rows.end(); ++y) {
      int n = 0;
      // Every cell NaN first, in long runs (pixels off the grid, or without depth, stay so):
      // written one pixel at a time this took half the time of a lattice frame.
      fillNaN(g.normals.ptr<float>(y), 3 * W);
      fillNaN(g.shape.ptr<float>(y), 4 * W);
      fillNaN(g.rotation.ptr<float>(y), 9 * W);
      if (y % step != 0) continue;
      for (int x = 0; x < W; x += step) {
        const cv::Vec3f p = points.at<cv::Vec3f>(y, x);
        if (!std::isfinite(p[2])) continue;
        // The same window as the exact sphere's (capped at maxWindowHalf pixels), read on the lattice.
        int hx = 1, hy = 1;
        sphereWindow(s.radius, fx, fy, p[0], p[1], p[2], s.maxWindowHalf, hx, hy);
        const int ks = lattice ? latticeStride(e.latticeSpacing, fx, p[2], std::min(hx, hy)) : 1;
        const int x0 = std::max(0, x - hx), x1 = std::min(W - 1, x + hx), y0 = std::max(0, y - hy), y1 = std::min(H - 1, y + hy);
        Moments m;
        if (s.neighbourhood == Neighbourhood::IntegralImage) {
          const auto& a = integral[static_cast<size_t>(y0 * (W + 1) + x0)];
          const auto& b = integral[static_cast<size_t>(y0 * (W + 1) + x1 + 1)];
          const auto& c = integral[static_cast<size_t>((y1 + 1) * (W + 1) + x0)];
          const auto& d = integral[static_cast<size_t>((y1 + 1) * (W + 1) + x1 + 1)];
          double v[10];
          for (size_t k = 0; k < 10; ++k) v[k] = d[k] - b[k] - c[k] + a[k];
          m = Moments{v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9]};
        } else {
          // The lattice's samples in the window: columns ceil(x0 / ks) .. floor(x1 / ks), likewise rows.
          const CloudPlanes& c = planes[static_cast<size_t>(ks)];
          if (!lattice) {
            m = sphereMoments(c, x0, x1, y0, y1, p, r2);
          } else {
            const int lx0 = (x0 + ks - 1) / ks, lx1 = x1 / ks, ly0 = (y0 + ks - 1) / ks, ly1 = y1 / ks;
            if (ks == 1) {  // bit for bit the exact sphere
              m = sphereMoments(c, x0, x1, y0, y1, p, r2);
            } else {
#if defined(TOF_SURFACE_AVX2)
              static const bool avx2 = __builtin_cpu_supports("avx2");
              m = avx2 ? latticeSphereMomentsAvx2(c, lx0, lx1, ly0, ly1, p, r2) : latticeSphereMoments(c, lx0, lx1, ly0, ly1, p, r2);
#else
              m = latticeSphereMoments(c, lx0, lx1, ly0, ly1, p, r2);
#endif
            }
          }
        }
        if (m.n < s.minNeighbours) {
          ++localMissing;
          continue;
        }
        covarianceOf(m, &cov[6 * static_cast<size_t>(n)]);
        xs[static_cast<size_t>(n++)] = x;
      }
      smallestEigenpairs(n, cov.data(), lambda.data(), vec.data(), solved.data());
      for (int i = 0; i < n; ++i) {
        const int x = xs[static_cast<size_t>(i)];
        const auto k = static_cast<size_t>(i);
        writeGeometry(&cov[6 * k], solved[k] != 0, lambda[k], &vec[3 * k], points.at<cv::Vec3f>(y, x),
                      g.normals.at<cv::Vec3f>(y, x), g.shape.at<cv::Vec4f>(y, x), g.rotation.ptr<float>(y) + 9 * x);
      }
    }
    missing += localMissing;
  });
  g.withoutNormal = missing;
  return g;
}

double medianNormalAngleDeg(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != CV_32FC3 || b.type() != CV_32FC3)
    throw InvalidArgumentError("normal maps to compare must both be CV_32FC3 of one size");
  std::vector<double> angles;
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x) {
      const cv::Vec3f u = a.at<cv::Vec3f>(y, x), v = b.at<cv::Vec3f>(y, x);
      if (!std::isfinite(u[0]) || !std::isfinite(v[0])) continue;
      angles.push_back(std::acos(std::clamp(static_cast<double>(u.dot(v)), -1.0, 1.0)) * 180.0 / M_PI);
    }
  if (angles.empty()) throw InvalidArgumentError("no pixel has a normal in both maps");
  auto mid = angles.begin() + static_cast<std::ptrdiff_t>(angles.size() / 2);
  std::nth_element(angles.begin(), mid, angles.end());
  return *mid;
}

}  // namespace tof::geometry
