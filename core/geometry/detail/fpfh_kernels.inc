// The FPFH kernels of core/geometry/fpfh.cpp, included there three times: as they are (SSE, four
// lanes), under `#pragma GCC target("avx2")` (eight lanes, TOF_FPFH_AVX2 defined) and under
// `#pragma GCC target("avx512f,avx512dq")` (sixteen lanes, TOF_FPFH_AVX512), chosen at run time.
// All copies do the same float operations on each lane in the same order (ISO C++: no fused
// multiply-adds), so they give the same histograms bit for bit. Included inside a namespace,
// after fpfh.cpp's GridCloud, AngleBoundaries, kBins, kRow and kGridPad; no #include here.

#if defined(TOF_FPFH_AVX512)
// AVX-512 compares give bit masks; here they are widened to lanes of all ones (as SSE's and
// AVX's compares give), so that the kernels below read the same in every copy.
using V = __m512;
using Vi = __m512i;
constexpr int kLanes = 16;
inline V vset1(float a) { return _mm512_set1_ps(a); }
inline V vzero() { return _mm512_setzero_ps(); }
inline V vload(const float* p) { return _mm512_loadu_ps(p); }
inline void vstore(float* p, V a) { _mm512_storeu_ps(p, a); }
inline V vadd(V a, V b) { return _mm512_add_ps(a, b); }
inline V vsub(V a, V b) { return _mm512_sub_ps(a, b); }
inline V vmul(V a, V b) { return _mm512_mul_ps(a, b); }
inline V vdiv(V a, V b) { return _mm512_div_ps(a, b); }
inline V vsqrt(V a) { return _mm512_sqrt_ps(a); }
inline V vmin(V a, V b) { return _mm512_min_ps(a, b); }
inline V vmax(V a, V b) { return _mm512_max_ps(a, b); }
inline V vand(V a, V b) { return _mm512_and_ps(a, b); }
inline V vandnot(V a, V b) { return _mm512_andnot_ps(a, b); }
inline V vor(V a, V b) { return _mm512_or_ps(a, b); }
inline V vxor(V a, V b) { return _mm512_xor_ps(a, b); }
inline V vfromMask(__mmask16 m) { return _mm512_castsi512_ps(_mm512_movm_epi32(m)); }
inline V vlt(V a, V b) { return vfromMask(_mm512_cmp_ps_mask(a, b, _CMP_LT_OS)); }
inline V vle(V a, V b) { return vfromMask(_mm512_cmp_ps_mask(a, b, _CMP_LE_OS)); }
inline V vgt(V a, V b) { return vfromMask(_mm512_cmp_ps_mask(a, b, _CMP_GT_OS)); }
inline V vge(V a, V b) { return vfromMask(_mm512_cmp_ps_mask(a, b, _CMP_GE_OS)); }
inline V vneq(V a, V b) { return vfromMask(_mm512_cmp_ps_mask(a, b, _CMP_NEQ_UQ)); }
inline int vmask(V a) { return static_cast<int>(_mm512_movepi32_mask(_mm512_castps_si512(a))); }
inline V vlaneIndex() { return _mm512_set_ps(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0); }
inline V vfromBits(int bits) { return _mm512_castsi512_ps(_mm512_set1_epi32(bits)); }
inline Vi vbits(V a) { return _mm512_castps_si512(a); }
inline V vsign31(V a) { return _mm512_castsi512_ps(_mm512_srai_epi32(_mm512_castps_si512(a), 31)); }
inline Vi viand5(V mask) { return _mm512_and_si512(_mm512_castps_si512(mask), _mm512_set1_epi32(5)); }
inline Vi visub(Vi a, Vi b) { return _mm512_sub_epi32(a, b); }
inline Vi vtrunc(V a) { return _mm512_cvttps_epi32(a); }
inline void vstorei(int* p, Vi a) { _mm512_storeu_si512(reinterpret_cast<void*>(p), a); }
#elif defined(TOF_FPFH_AVX2)
using V = __m256;
using Vi = __m256i;
constexpr int kLanes = 8;
inline V vset1(float a) { return _mm256_set1_ps(a); }
inline V vzero() { return _mm256_setzero_ps(); }
inline V vload(const float* p) { return _mm256_loadu_ps(p); }
inline void vstore(float* p, V a) { _mm256_storeu_ps(p, a); }
inline V vadd(V a, V b) { return _mm256_add_ps(a, b); }
inline V vsub(V a, V b) { return _mm256_sub_ps(a, b); }
inline V vmul(V a, V b) { return _mm256_mul_ps(a, b); }
inline V vdiv(V a, V b) { return _mm256_div_ps(a, b); }
inline V vsqrt(V a) { return _mm256_sqrt_ps(a); }
inline V vmin(V a, V b) { return _mm256_min_ps(a, b); }
inline V vmax(V a, V b) { return _mm256_max_ps(a, b); }
inline V vand(V a, V b) { return _mm256_and_ps(a, b); }
inline V vandnot(V a, V b) { return _mm256_andnot_ps(a, b); }
inline V vor(V a, V b) { return _mm256_or_ps(a, b); }
inline V vxor(V a, V b) { return _mm256_xor_ps(a, b); }
inline V vlt(V a, V b) { return _mm256_cmp_ps(a, b, _CMP_LT_OS); }
inline V vle(V a, V b) { return _mm256_cmp_ps(a, b, _CMP_LE_OS); }
inline V vgt(V a, V b) { return _mm256_cmp_ps(a, b, _CMP_GT_OS); }
inline V vge(V a, V b) { return _mm256_cmp_ps(a, b, _CMP_GE_OS); }
inline V vneq(V a, V b) { return _mm256_cmp_ps(a, b, _CMP_NEQ_UQ); }
inline int vmask(V a) { return _mm256_movemask_ps(a); }
inline V vlaneIndex() { return _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7); }
inline V vfromBits(int bits) { return _mm256_castsi256_ps(_mm256_set1_epi32(bits)); }
inline Vi vbits(V a) { return _mm256_castps_si256(a); }
inline V vsign31(V a) { return _mm256_castsi256_ps(_mm256_srai_epi32(_mm256_castps_si256(a), 31)); }
inline Vi viand5(V mask) { return _mm256_and_si256(_mm256_castps_si256(mask), _mm256_set1_epi32(5)); }
inline Vi visub(Vi a, Vi b) { return _mm256_sub_epi32(a, b); }
inline Vi vtrunc(V a) { return _mm256_cvttps_epi32(a); }
inline void vstorei(int* p, Vi a) { _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), a); }
#else
using V = __m128;
using Vi = __m128i;
constexpr int kLanes = 4;
inline V vset1(float a) { return _mm_set1_ps(a); }
inline V vzero() { return _mm_setzero_ps(); }
inline V vload(const float* p) { return _mm_loadu_ps(p); }
inline void vstore(float* p, V a) { _mm_storeu_ps(p, a); }
inline V vadd(V a, V b) { return _mm_add_ps(a, b); }
inline V vsub(V a, V b) { return _mm_sub_ps(a, b); }
inline V vmul(V a, V b) { return _mm_mul_ps(a, b); }
inline V vdiv(V a, V b) { return _mm_div_ps(a, b); }
inline V vsqrt(V a) { return _mm_sqrt_ps(a); }
inline V vmin(V a, V b) { return _mm_min_ps(a, b); }
inline V vmax(V a, V b) { return _mm_max_ps(a, b); }
inline V vand(V a, V b) { return _mm_and_ps(a, b); }
inline V vandnot(V a, V b) { return _mm_andnot_ps(a, b); }
inline V vor(V a, V b) { return _mm_or_ps(a, b); }
inline V vxor(V a, V b) { return _mm_xor_ps(a, b); }
inline V vlt(V a, V b) { return _mm_cmplt_ps(a, b); }
inline V vle(V a, V b) { return _mm_cmple_ps(a, b); }
inline V vgt(V a, V b) { return _mm_cmpgt_ps(a, b); }
inline V vge(V a, V b) { return _mm_cmpge_ps(a, b); }
inline V vneq(V a, V b) { return _mm_cmpneq_ps(a, b); }
inline int vmask(V a) { return _mm_movemask_ps(a); }
inline V vlaneIndex() { return _mm_setr_ps(0, 1, 2, 3); }
inline V vfromBits(int bits) { return _mm_castsi128_ps(_mm_set1_epi32(bits)); }
inline Vi vbits(V a) { return _mm_castps_si128(a); }
inline V vsign31(V a) { return _mm_castsi128_ps(_mm_srai_epi32(_mm_castps_si128(a), 31)); }
inline Vi viand5(V mask) { return _mm_and_si128(_mm_castps_si128(mask), _mm_set1_epi32(5)); }
inline Vi visub(Vi a, Vi b) { return _mm_sub_epi32(a, b); }
inline Vi vtrunc(V a) { return _mm_cvttps_epi32(a); }
inline void vstorei(int* p, Vi a) { _mm_storeu_si128(reinterpret_cast<__m128i*>(p), a); }
#endif
/// The vectors that hold an SPFH's 33 bins (the row's zeros after them fill the last one).
constexpr int kRowVectors = (3 * kBins + kLanes - 1) / kLanes;
static_assert(kRowVectors * kLanes <= kRow && kGridPad >= kLanes, "an SPFH row and the grid's padding hold whole vectors");

/// The neighbours of the point (px0, py0, pz0) on cloud c within the sphere, the point itself
/// included where it is on c (as PCL's search returns it), in one pass over the window of half
/// sizes (hx, hy) around cell (gx, gy), row by row and left to right: `visit(j, squared
/// distance)` for each. kLanes distances at a time, each computed as the plain
/// (dx^2 + dy^2) + dz^2.
template <class Visit>
inline void forEachNeighbourOf(const GridCloud& c, float px0, float py0, float pz0, int gx, int gy, int hx, int hy, float r2,
                               Visit&& visit) {
  const V qx = vset1(px0), qy = vset1(py0), qz = vset1(pz0), radius2 = vset1(r2), lane = vlaneIndex();
  const int x0 = std::max(0, gx - hx), x1 = std::min(c.gw - 1, gx + hx);
  for (int y = std::max(0, gy - hy); y <= std::min(c.gh - 1, gy + hy); ++y) {
    const size_t row = static_cast<size_t>(y) * static_cast<size_t>(c.gw);
    const float *px = &c.x[row], *py = &c.y[row], *pz = &c.z[row];
    for (int x = x0; x <= x1; x += kLanes) {
      const V dx = vsub(vload(px + x), qx), dy = vsub(vload(py + x), qy), dz = vsub(vload(pz + x), qz);
      const V d = vadd(vadd(vmul(dx, dx), vmul(dy, dy)), vmul(dz, dz));
      V in = vle(d, radius2);  // false for NaN
      if (x + kLanes - 1 > x1) in = vand(in, vle(lane, vset1(static_cast<float>(x1 - x))));
      int hits = vmask(in);
      if (!hits) continue;
      alignas(64) float dist[kLanes];
      vstore(dist, d);
      for (; hits; hits &= hits - 1) {
        const int k = __builtin_ctz(static_cast<unsigned>(hits));
        visit(static_cast<int>(row) + x + k, dist[k]);
      }
    }
  }
}

inline V dot3(const V a[3], const V b[3]) { return vadd(vadd(vmul(a[0], b[0]), vmul(a[1], b[1])), vmul(a[2], b[2])); }
/// PCL's dot products of 4-vectors (4th component 0) add as (x + z) + y (Eigen's SSE reduction):
/// the same order here gives the same angles, hence the same choice of which point is first.
inline V dotPcl(const V a[3], const V b[3]) { return vadd(vadd(vmul(a[0], b[0]), vmul(a[2], b[2])), vmul(a[1], b[1])); }
inline void cross3(const V a[3], const V b[3], V out[3]) {
  out[0] = vsub(vmul(a[1], b[2]), vmul(a[2], b[1]));
  out[1] = vsub(vmul(a[2], b[0]), vmul(a[0], b[2]));
  out[2] = vsub(vmul(a[0], b[1]), vmul(a[1], b[0]));
}
inline V select(V mask, V a, V b) { return vor(vand(mask, a), vandnot(mask, b)); }
/// f in [-1, 1]: bin floor(11 (f + 1) / 2), clamped (truncation is floor from 0 up).
inline Vi binOf(V f) {
  return vtrunc(vmin(vmax(vmul(vadd(f, vset1(1.0f)), vset1(0.5f * kBins)), vzero()), vset1(static_cast<float>(kBins - 1))));
}

/// kLanes pairs' feature bins at once: PCL's pcl::computePairFeatures (features/src/pfh.cpp) and
/// its binning into 11 bins a feature, for point 1 (p1, n1) and kLanes neighbours (SoA, p2[k]
/// and n2[k] for coordinate k). Returns the mask of lanes whose pair has features (PCL skips a
/// pair of coincident points or of a normal along the line between them); b1, b2, b3 get the
/// bins. The same geometry as PCL's, written without its three inverse trigonometric functions:
/// - PCL swaps the points where acos|angle1| > acos|angle2|: where |angle1| < |angle2|, but for
///   near ties and values over 1, where acos decides as in PCL;
/// - f1 = atan2(w . n2, u . n2) only picks a bin of 2 pi / 11, so the bin is found from the
///   side of each bin boundary that direction lies on (its components scaled by |v| alike);
/// - f2 = v . n2 / |v| with the unnormalised v.
/// Bins can differ from PCL's where a value lies within float rounding of a bin boundary.
inline int pairBins(const V p1[3], const V n1[3], const V p2[3], const V n2[3], const AngleBoundaries& ab, int b1[kLanes],
                    int b2[kLanes], int b3[kLanes]) {
  const V zero = vzero(), absMask = vfromBits(0x7fffffff), sign = vfromBits(static_cast<int>(0x80000000u));
  V d[3] = {vsub(p2[0], p1[0]), vsub(p2[1], p1[1]), vsub(p2[2], p1[2])};
  const V f4 = vsqrt(dotPcl(d, d));
  const V angle1 = vdiv(dotPcl(n1, d), f4), angle2 = vdiv(dotPcl(n2, d), f4);
  const V abs1 = vand(angle1, absMask), abs2 = vand(angle2, absMask);
  V swap = vlt(abs1, abs2);
  // acos is decreasing, but in float two close values can share an arc cosine (then PCL keeps the
  // order), and over 1 it is NaN (PCL keeps it too): those rare lanes ask acos itself.
  const int unsure = vmask(vand(swap, vor(vlt(vsub(abs2, abs1), vset1(4e-7f)), vgt(abs2, vset1(1.0f)))));
  if (unsure) {
    alignas(64) float a1[kLanes], a2[kLanes], m[kLanes];
    vstore(a1, abs1), vstore(a2, abs2), vstore(m, swap);
    for (int lane = 0; lane < kLanes; ++lane)
      if (unsure >> lane & 1) {
        const std::uint32_t keep = std::acos(a1[lane]) > std::acos(a2[lane]) ? 0xffffffffu : 0u;
        std::memcpy(&m[lane], &keep, sizeof keep);
      }
    swap = vload(m);
  }
  V a[3], b[3];
  for (int k = 0; k < 3; ++k) {
    a[k] = select(swap, n2[k], n1[k]), b[k] = select(swap, n1[k], n2[k]);
    d[k] = vxor(d[k], vand(swap, sign));
  }
  const V f3 = select(swap, vxor(angle2, sign), angle1);
  V v[3], w[3];
  cross3(d, a, v);
  const V vn = vsqrt(dot3(v, v));
  const V f2 = vdiv(dot3(v, b), vn);
  cross3(a, v, w);
  // f1's direction turned by pi (bins count from -pi): -(u . n2, w . n2 / |v|), both scaled by |v|.
  const V x = vxor(vmul(dot3(a, b), vn), sign), y = vxor(dot3(w, b), sign);
  // Upper half plane (angle in [0, pi]): boundaries 1-5 passed; lower: 5 + boundaries 6-10 passed.
  // Lower by the sign bit: w . n2 = +0 with u . n2 < 0 is atan2's +pi, bin 10.
  const V lower = vsign31(y);
  Vi bin1 = viand5(lower);
  for (int k = 0; k < 5; ++k) {
    const V c = select(lower, vset1(ab.c[k + 5]), vset1(ab.c[k]));
    const V s = select(lower, vset1(ab.s[k + 5]), vset1(ab.s[k]));
    const V passed = vge(vsub(vmul(c, y), vmul(s, x)), zero);
    bin1 = visub(bin1, vbits(passed));  // all ones: -1
  }
  vstorei(b1, bin1);
  vstorei(b2, binOf(f2));
  vstorei(b3, binOf(f3));
  // Coincident points (f4 = 0) and a normal along the line between them (v = 0): no features.
  return vmask(vand(vneq(f4, zero), vneq(vn, zero)));
}

/// The SPFH (kRow floats a row, the bins scaled by PCL's increment) of every point of `sites`,
/// from its neighbours on `surface` within the radius: site i is cell (i % gw, i / gw) of
/// `sites`, which is cell (ratio x, ratio y) of `surface` (ratio 1: the same cloud). `window`
/// gets each site's search window on `surface` where `keepWindow`.
inline void spfhPass(const GridCloud& sites, const GridCloud& surface, int ratio, double radius, double fxSurface,
                     double fySurface, const AngleBoundaries& boundaries, std::vector<float>& spfh,
                     std::vector<std::array<int, 2>>* window) {
  const int n = sites.gw * sites.gh;
  const float r2 = static_cast<float>(radius * radius);
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 64), [&](const tbb::blocked_range<int>& range) {
    std::vector<float> soa;  // the neighbours' points and normals, six planes of `capacity`
    for (int i = range.begin(); i != range.end(); ++i) {
      const auto u = static_cast<size_t>(i);
      if (!std::isfinite(sites.x[u])) continue;
      int hx = 1, hy = 1;
      sphereWindow(radius, fxSurface, fySurface, sites.x[u], sites.y[u], sites.z[u], 64, hx, hy);
      if (window) (*window)[u] = {hx, hy};
      const size_t capacity = static_cast<size_t>((2 * hx + 1) * (2 * hy + 1) + kLanes);
      if (soa.size() < 6 * capacity) soa.resize(6 * capacity);
      float* plane[6];
      for (size_t k = 0; k < 6; ++k) plane[k] = soa.data() + k * capacity;
      int count = 0, neighbours = 0;
      // The site on its search surface, itself there (skipped for pairs, counted as PCL counts it).
      const int sx = (i % sites.gw) * ratio, sy = (i / sites.gw) * ratio, self = sy * surface.gw + sx;
#if defined(TOF_FPFH_AVX512)
      // The same neighbours in the same order as forEachNeighbourOf below, sixteen candidates at
      // a time: those in the sphere (but the site itself) packed to the front of a register
      // (vcompressps) and stored whole; the next store starts where they end.
      {
        const V qx = vset1(sites.x[u]), qy = vset1(sites.y[u]), qz = vset1(sites.z[u]), radius2 = vset1(r2);
        const int x0 = std::max(0, sx - hx), x1 = std::min(surface.gw - 1, sx + hx);
        const float* const source[6] = {surface.x.data(), surface.y.data(), surface.z.data(),
                                        surface.nx.data(), surface.ny.data(), surface.nz.data()};
        for (int y = std::max(0, sy - hy); y <= std::min(surface.gh - 1, sy + hy); ++y) {
          const int row = y * surface.gw;
          for (int x = x0; x <= x1; x += kLanes) {
            const int at = row + x;
            const V dx = vsub(vload(source[0] + at), qx), dy = vsub(vload(source[1] + at), qy), dz = vsub(vload(source[2] + at), qz);
            const V d = vadd(vadd(vmul(dx, dx), vmul(dy, dy)), vmul(dz, dz));
            __mmask16 in = _mm512_cmp_ps_mask(d, radius2, _CMP_LE_OS);  // false for NaN
            if (x + kLanes - 1 > x1) in = static_cast<__mmask16>(in & ((1u << (x1 - x + 1)) - 1u));
            if (!in) continue;
            neighbours += __builtin_popcount(in);
            if (self >= at && self < at + kLanes) in = static_cast<__mmask16>(in & ~(1u << (self - at)));
            for (int k = 0; k < 6; ++k) vstore(plane[k] + count, _mm512_maskz_compress_ps(in, vload(source[k] + at)));
            count += __builtin_popcount(in);
          }
        }
      }
#else
      forEachNeighbourOf(surface, sites.x[u], sites.y[u], sites.z[u], sx, sy, hx, hy, r2, [&](int j, float) {
        ++neighbours;
        if (j == self) return;
        const auto v = static_cast<size_t>(j);
        plane[0][count] = surface.x[v], plane[1][count] = surface.y[v], plane[2][count] = surface.z[v];
        plane[3][count] = surface.nx[v], plane[4][count] = surface.ny[v], plane[5][count] = surface.nz[v];
        ++count;
      });
#endif
      if (neighbours < 2) continue;
      for (int k = count; k % kLanes != 0; ++k)  // padding lanes: coincident with the point, no features
        plane[0][k] = sites.x[u], plane[1][k] = sites.y[u], plane[2][k] = sites.z[u], plane[3][k] = plane[4][k] = plane[5][k] = 1;
      const V p1[3] = {vset1(sites.x[u]), vset1(sites.y[u]), vset1(sites.z[u])};
      const V n1[3] = {vset1(sites.nx[u]), vset1(sites.ny[u]), vset1(sites.nz[u])};
      // Counted in four histograms, by lane modulo 4 (neighbours on a surface mostly share bins:
      // one histogram makes each increment wait for the last one's store), added at the end.
      int histogram[4][3 * kBins] = {};
      for (int k = 0; k < count; k += kLanes) {
        const V p2[3] = {vload(plane[0] + k), vload(plane[1] + k), vload(plane[2] + k)};
        const V n2[3] = {vload(plane[3] + k), vload(plane[4] + k), vload(plane[5] + k)};
        int b1[kLanes], b2[kLanes], b3[kLanes];
        const int valid = pairBins(p1, n1, p2, n2, boundaries, b1, b2, b3);
        for (int lane = 0; lane < kLanes; ++lane)
          if (valid >> lane & 1) {
            int* hl = histogram[lane & 3];
            ++hl[b1[lane]], ++hl[kBins + b2[lane]], ++hl[2 * kBins + b3[lane]];
          }
      }
      const float incr = 100.0f / static_cast<float>(neighbours - 1);
      float* h = &spfh[u * kRow];
      for (int b = 0; b < 3 * kBins; ++b) h[b] = static_cast<float>(histogram[0][b] + histogram[1][b] + histogram[2][b] + histogram[3][b]) * incr;
    }
  });
}

/// Each point of `rows` (a grid cloud) gets its FPFH in row i of `out`: the SPFHs of the points
/// of `lattice` within the radius weighted by 1 / squared distance (a point at distance 0, the
/// point itself, skipped as PCL skips it), each angle's histogram normalised to sum 100. Cell
/// (x, y) of `rows` is near cell (x / ratio, y / ratio) of `lattice`; `window` (one per row
/// point, lattice cells) where given, else from the radius, one cell wider for the rounding.
inline void fpfhPass(const GridCloud& rows, const GridCloud& lattice, int ratio, const std::vector<float>& spfh, double radius,
                     double fxLattice, double fyLattice, const std::vector<std::array<int, 2>>* window, cv::Mat& out) {
  const int n = rows.gw * rows.gh;
  const float r2 = static_cast<float>(radius * radius);
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 64), [&](const tbb::blocked_range<int>& range) {
    for (int i = range.begin(); i != range.end(); ++i) {
      const auto u = static_cast<size_t>(i);
      if (!std::isfinite(rows.x[u])) continue;
      int hx = 1, hy = 1, lx = i % rows.gw, ly = i / rows.gw;
      if (window) {
        hx = (*window)[u][0], hy = (*window)[u][1];
      } else {
        sphereWindow(radius, fxLattice, fyLattice, rows.x[u], rows.y[u], rows.z[u], 64, hx, hy);
        ++hx, ++hy;
        lx = std::min((lx + ratio / 2) / ratio, lattice.gw - 1), ly = std::min((ly + ratio / 2) / ratio, lattice.gh - 1);
      }
      // The sums kept in registers (the loops over them unrolled): a sum in memory made each
      // neighbour's additions wait for the last one's store (perf: 56 % of the pass on one store).
      V acc[kRowVectors];
#pragma GCC unroll 16
      for (V& a : acc) a = vzero();
      forEachNeighbourOf(lattice, rows.x[u], rows.y[u], rows.z[u], lx, ly, hx, hy, r2, [&](int j, float d2) {
        if (d2 == 0.0f) return;
        const V w = vset1(1.0f / d2);
        const float* h = &spfh[static_cast<size_t>(j) * kRow];
#pragma GCC unroll 16
        for (int b = 0; b < kRowVectors; ++b) acc[b] = vadd(acc[b], vmul(vload(h + kLanes * b), w));
      });
      float a[kRow];
      for (int b = 0; b < kRowVectors; ++b) vstore(a + kLanes * b, acc[b]);
      float* row = out.ptr<float>(i);
      for (int g = 0; g < 3; ++g) {
        float sum = 0;
        for (int b = 0; b < kBins; ++b) sum += a[g * kBins + b];
        for (int b = 0; b < kBins; ++b) row[g * kBins + b] = sum != 0.0f ? a[g * kBins + b] * (100.0f / sum) : 0.0f;
      }
    }
  });
}
