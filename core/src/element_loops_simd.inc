// The cell-average element loop on vectors of W cells, included by
// element_loops.cc once per instruction set, inside a `#pragma GCC target`
// region, with AEROFIT_SIMD_W (cells per vector) and AEROFIT_SIMD_NS (the
// namespace of this version) defined. Compiled for that target from the
// start (a template called from a target function would first be lowered
// for the baseline, which splits the vector selects into scalar branches).

namespace AEROFIT_SIMD_NS {

constexpr int W = AEROFIT_SIMD_W;
typedef double V __attribute__((vector_size(8 * W)));

inline V Load(const double* p) {
  V v;
  std::memcpy(&v, p, sizeof(V));
  return v;
}
inline V Sqrt(V x) {
  V r;
  for (int j = 0; j < W; ++j) r[j] = std::sqrt(x[j]);
  return r;
}
// Whether every lane of x is above t (one mask test per vector).
inline bool AllAbove(V x, V t) {
#if AEROFIT_SIMD_W == 8
  // No lane "not above" (NaN is not above): one kortest.
  return _mm512_cmp_pd_mask(reinterpret_cast<__m512d>(x), reinterpret_cast<__m512d>(t),
                            _CMP_NGT_UQ) == 0;
#elif AEROFIT_SIMD_W == 4
  return _mm256_movemask_pd(_mm256_cmp_pd(reinterpret_cast<__m256d>(x),
                                          reinterpret_cast<__m256d>(t), _CMP_GT_OQ)) == 0xf;
#else
  return _mm_movemask_pd(
             _mm_cmpgt_pd(reinterpret_cast<__m128d>(x), reinterpret_cast<__m128d>(t))) == 0x3;
#endif
}
// The lanes' sum, halves first: for 8 lanes ((l0 + l4) + (l2 + l6)) +
// ((l1 + l5) + (l3 + l7)), the order of GCC's vectorised reductions.
inline double LaneSum(V v) {
  double h[W];
  std::memcpy(h, &v, sizeof(V));
  for (int width = W / 2; width >= 1; width /= 2) {
    for (int j = 0; j < width; ++j) h[j] += h[j + width];
  }
  return h[0];
}

// element_loops.h's ElementLoop<LiftRule::kCellAverage>, W cells at a
// time: a vector whose cells all have n_up^2 > T (OutsideBandThreshold)
// takes the weight's outside-band formula, the sign, without the band's
// width and the degenerate-flow tests; the others take
// LiftWeightOverNorm<true> whole.
// Both give LiftWeightOverNorm's value. The last, partial vector is padded
// with cells of zero area at c = 0, which add nothing.
__attribute__((flatten)) void CellAverageLoop(const ElementMesh& mesh, const Vec3<double>& U,
                                              const Vec3<double>& w, const Vec3<double>& up,
                                              ElementSums<double>* sums) {
  constexpr double r2 = kDegenerateRatio * kDegenerateRatio;
  const StraddleGradient<double> g(U, w, up);
  const OutsideBand bound(mesh, U, w, up, g);
  const double Ux = U[0], Uy = U[1], Uz = U[2];
  const double wx = w[0], wy = w[1], wz = w[2];
  const double upx = up[0], upy = up[1], upz = up[2];
  const int n = static_cast<int>(mesh.size());
  V du0{}, du1{}, du2{}, dc0{}, dc1{}, dc2{};
  V ln0{}, ln1{}, ln2{}, lc0{}, lc1{}, lc2{};
  auto cells = [&](V c0, V c1, V c2, V A, V Acc, const double* N0, const double* N1,
                   const double* N2) {
    // u = U + w x c
    const V ux = Ux + wy * c2 - wz * c1;
    const V uy = Uy + wz * c0 - wx * c2;
    const V uz = Uz + wx * c1 - wy * c0;
    const V s2 = ux * ux + uy * uy + uz * uz;
    const V kd = A * Sqrt(s2);
    du0 += kd * ux;
    du1 += kd * uy;
    du2 += kd * uz;
    // n = u x c; the drag's c x u is -n.
    const V nx = uy * c2 - uz * c1;
    const V ny = uz * c0 - ux * c2;
    const V nz = ux * c1 - uy * c0;
    dc0 -= kd * nx;
    dc1 -= kd * ny;
    dc2 -= kd * nz;
    const V n2 = nx * nx + ny * ny + nz * nz;
    const V n_up = nx * upx + ny * upy + nz * upz;
    const V nup2 = n_up * n_up;
    const V outside = bound.kc * Acc + (bound.ka * A + bound.degenerate);
    // The weight over |n| as LiftWeightOverNorm<true> computes it where a
    // cell has lift: outside the band rq = +-1/|n|, inside q = 1/(|n| D)
    // and rq = n_up q (3 - x^2)/2.
    auto weight = [&](auto inside, V D2) {
      const V q = 1.0 / Sqrt(inside ? n2 * D2 : n2);
      const V sign = n_up < 0.0 ? -q : q;
      return inside ? (n_up * q) * (1.5 - nup2 * ((0.5 * n2) * (q * q))) : sign;
    };
    V rq;
    if (AllAbove(nup2, outside)) {
      const V q = 1.0 / Sqrt(n2);  // outside the band: the sign
      rq = n_up < 0.0 ? -q : q;
    } else {
      const V N0v = Load(N0), N1v = Load(N1), N2v = Load(N2);
      // StraddleGradient::Width2, grouped as GCC grouped it in the generic loop.
      const V g0 = (g.a0 + g.m02 * c2) + (g.m00 * c0 + g.m01 * c1);
      const V g1 = (g.a1 + g.m12 * c2) + (g.m01 * c0 + g.m11 * c1);
      const V g2 = (g.a2 + g.m22 * c2) + (g.m02 * c0 + g.m12 * c1);
      const V gN = g0 * N0v + g1 * N1v + g2 * N2v;
      const V D2 =
          ((g2 * g2 - gN * gN) + (g0 * g0 + g1 * g1)) * (kCellAverageBand * kCellAverageBand * A);
      if (AllAbove(nup2, V{} + bound.degenerate)) {
        // Every cell has lift (the degenerate-flow tests pass).
        rq = weight(nup2 < D2, D2);
      } else {
        // LiftWeightOverNorm<true>, lane by lane.
        const V cc = c0 * c0 + c1 * c1 + c2 * c2;
        const auto has_direction = n2 > (r2 * cc) * s2;
        const auto has_up_side = nup2 > r2 * n2;
        const auto inside = nup2 < D2;
        const auto has_lift = has_direction & (has_up_side | (inside & (D2 > r2 * n2)));
        rq = has_lift ? weight(inside, D2) : V{};
      }
    }
    const V k = (rq * A) * s2;
    ln0 += k * nx;
    ln1 += k * ny;
    ln2 += k * nz;
    lc0 += k * (c1 * nz - c2 * ny);
    lc1 += k * (c2 * nx - c0 * nz);
    lc2 += k * (c0 * ny - c1 * nx);
  };
  int e = 0;
  for (; e + W <= n; e += W) {
    cells(Load(&mesh.cx[e]), Load(&mesh.cy[e]), Load(&mesh.cz[e]), Load(&mesh.area[e]),
          Load(&mesh.area_centroid2[e]), &mesh.nx[e], &mesh.ny[e], &mesh.nz[e]);
  }
  if (e < n) {
    double pad[8][W] = {};
    for (int j = 0; j < n - e; ++j) {
      pad[0][j] = mesh.cx[e + j];
      pad[1][j] = mesh.cy[e + j];
      pad[2][j] = mesh.cz[e + j];
      pad[3][j] = mesh.area[e + j];
      pad[4][j] = mesh.nx[e + j];
      pad[5][j] = mesh.ny[e + j];
      pad[6][j] = mesh.nz[e + j];
      pad[7][j] = mesh.area_centroid2[e + j];
    }
    cells(Load(pad[0]), Load(pad[1]), Load(pad[2]), Load(pad[3]), Load(pad[7]), pad[4], pad[5],
          pad[6]);
  }
  sums->drag_u += Vec3<double>(LaneSum(du0), LaneSum(du1), LaneSum(du2));
  sums->drag_cu += Vec3<double>(LaneSum(dc0), LaneSum(dc1), LaneSum(dc2));
  sums->lift_n += Vec3<double>(LaneSum(ln0), LaneSum(ln1), LaneSum(ln2));
  sums->lift_cn += Vec3<double>(LaneSum(lc0), LaneSum(lc1), LaneSum(lc2));
}

}  // namespace AEROFIT_SIMD_NS
