#include "aerofit/vision/edge_radius.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <vector>

namespace aerofit {
namespace {

constexpr double kBinPx = 0.25;
// Each bin shares a pixel's noise with the 1 / kBinPx bins its footprint
// covers: the effective number of independent bins is that much smaller.
constexpr double kBinCorrelation = 1.0 / kBinPx;
// Measured on rendered clips (TRACKING.md): the residual-based variance times
// this gives error / sigma an RMS near 1 (compression noise is correlated
// over a few pixels along the edge, too).
constexpr double kCalibration = 2.0;
// Discretisation, the ball's shading at the rim and the like.
constexpr double kFloorPx = 0.05;

// Compiled for AVX-512, AVX2 and baseline x86-64, the CPU's chosen at load
// time. The file is compiled without contraction of a multiply and an add
// into an FMA (-ffp-contract=off, vision/CMakeLists.txt; AVX-512 has FMA),
// so each target computes the same doubles.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    !defined(AEROFIT_NO_TARGET_CLONES) && !defined(__SANITIZE_ADDRESS__)
#define AEROFIT_EDGE_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define AEROFIT_EDGE_CLONES
#endif

// The profile's shape: sqrt(h^2 - x^2) convolved with a Gaussian of variance
// 1/12 + 1/12 px^2 (nine nodes: offset g, weight w).
const std::array<std::pair<double, double>, 9>& ShapeNodes() {
  static const std::array<std::pair<double, double>, 9> nodes = [] {
    std::array<std::pair<double, double>, 9> n{};
    const double sigma = std::sqrt(1.0 / 6.0);
    double sum = 0;
    for (int i = 0; i < 9; ++i) {
      const double z = -2.0 + 0.5 * i;
      n[i] = {sigma * z, std::exp(-0.5 * z * z)};
      sum += n[i].second;
    }
    for (auto& e : n) e.second /= sum;
    return n;
  }();
  return nodes;
}

// GCC's and Clang's vector extension: 8 doubles, which each target splits
// into the vectors it has.
typedef double Lanes __attribute__((vector_size(64)));
constexpr int kLanes = sizeof(Lanes) / sizeof(double);

// out[j] = kBinPx * Shape(centre[j] - s0, h) for j < n, where
//   Shape(x, h) = sum over the nodes of w sqrt(h^2 - (x - g)^2), the terms
//   with h^2 - (x - g)^2 <= 0 (or NaN) left out,
// 8 bins at a time and without branches: a left-out term adds +0 here,
// which leaves the (non-negative) sum as it was, and the rest are the same
// operations in the same order, so every bit is that of the sum term by
// term. `centre` holds n rounded up to a multiple of kLanes values.
AEROFIT_EDGE_CLONES
void ShapeBins(const double* centre, int n, double s0, double h, double* out) {
  const auto& nodes = ShapeNodes();
  const double hh = h * h;
  const Lanes zero = {};
  for (int j = 0; j < n; j += kLanes) {
    Lanes x;
    std::memcpy(&x, centre + j, sizeof x);
    x = x - s0;
    Lanes m = zero;
    for (const auto& [g, w] : nodes) {
      const Lanes t = x - g;
      const Lanes d = hh - t * t;
      const Lanes pos = d > zero ? d : zero;
      Lanes root;
      for (int l = 0; l < kLanes; ++l) root[l] = std::sqrt(pos[l]);
      m += w * root;
    }
    m = kBinPx * m;
    std::memcpy(out + j, &m, sizeof(double) * std::min(kLanes, n - j));
  }
}

struct Profile {
  double s_lo = 0;
  Eigen::VectorXd b;            // coverage per bin
  std::vector<double> centres;  // of the bins, padded to a multiple of kLanes
  double Centre(int j) const { return s_lo + (j + 0.5) * kBinPx; }
};

// Residuals b - k M(s0, h) with the best k, and k.
Eigen::VectorXd Residual(const Profile& p, double s0, double h, double* k_out) {
  const int n = static_cast<int>(p.b.size());
  Eigen::VectorXd m(n);
  ShapeBins(p.centres.data(), n, s0, h, m.data());
  const double mm = m.squaredNorm();
  const double k = mm > 0 ? m.dot(p.b) / mm : 0.0;
  if (k_out) *k_out = k;
  return p.b - k * m;
}

}  // namespace

EdgeProfile BinEdgeProfile(const std::vector<CoverageSample>& pixels, const Eigen::Vector2d& centre,
                           const Eigen::Vector2d& axis) {
  EdgeProfile out;
  if (pixels.size() < 9) return out;
  const Eigen::Vector2d n = axis.normalized();
  double s_min = 1e300, s_max = -1e300;
  for (const CoverageSample& c : pixels) {
    const double s = (c.uv - centre).dot(n);
    s_min = std::min(s_min, s);
    s_max = std::max(s_max, s);
  }
  const double s_lo = s_min - 0.5 - kBinPx;
  const int bins = static_cast<int>(std::ceil((s_max + 0.5 + kBinPx - s_lo) / kBinPx));
  if (bins < 12 || bins > 20000) return out;
  out.s_lo = s_lo;
  out.b = Eigen::VectorXd::Zero(bins);
  // Each pixel's coverage spread uniformly over its footprint [s - 0.5, s + 0.5].
  for (const CoverageSample& c : pixels) {
    const double a = (c.uv - centre).dot(n) - 0.5 - s_lo;
    const int j0 = static_cast<int>(std::floor(a / kBinPx));
    for (int j = std::max(j0, 0); j <= std::min(j0 + 4, bins - 1); ++j) {
      const double lo = std::max(a, j * kBinPx), hi = std::min(a + 1.0, (j + 1) * kBinPx);
      if (hi > lo) out.b[j] += c.alpha * (hi - lo);
    }
  }
  return out;
}

EdgeRadius FitEdgeProfile(const EdgeProfile& profile, double guess_px) {
  EdgeRadius out;
  const int bins = static_cast<int>(profile.b.size());
  if (bins == 0 || !(guess_px > 0.5)) return out;
  Profile p;
  p.s_lo = profile.s_lo;
  p.b = profile.b;
  p.centres.resize((bins + kLanes - 1) / kLanes * kLanes);
  for (int j = 0; j < static_cast<int>(p.centres.size()); ++j) p.centres[j] = p.Centre(j);
  // Gauss-Newton in (s0, h), k eliminated. The residual the line search
  // accepts is the next iteration's: s0 + step[0] there and s0 += step[0]
  // after it are the same sum, so it is kept rather than computed again.
  double s0 = 0.0, h = guess_px;
  Eigen::MatrixXd J(bins, 2);
  Eigen::VectorXd r, accepted;
  double accepted_k = 0;
  bool have_accepted = false;
  for (int it = 0; it < 20; ++it) {
    if (have_accepted) {
      r = std::move(accepted);
    } else {
      r = Residual(p, s0, h, nullptr);
    }
    const double e = 1e-4;
    J.col(0) = (Residual(p, s0 + e, h, nullptr) - Residual(p, s0 - e, h, nullptr)) / (2 * e);
    J.col(1) = (Residual(p, s0, h + e, nullptr) - Residual(p, s0, h - e, nullptr)) / (2 * e);
    const Eigen::Matrix2d JtJ = J.transpose() * J;
    if (!(std::abs(JtJ.determinant()) > 0)) return out;
    Eigen::Vector2d step = -JtJ.ldlt().solve(J.transpose() * r);
    const double len = step.norm();
    if (!std::isfinite(len)) return out;
    if (len > 1.0) step /= len;
    // Halve until the residual does not grow.
    double rss = r.squaredNorm();
    have_accepted = false;
    for (int halving = 0; halving < 8; ++halving) {
      Eigen::VectorXd trial = Residual(p, s0 + step[0], h + step[1], &accepted_k);
      if (trial.squaredNorm() <= rss) {
        accepted = std::move(trial);
        have_accepted = true;
        break;
      }
      step *= 0.5;
    }
    s0 += step[0];
    h += step[1];
    if (!(h > 0.5) || std::abs(s0) > guess_px) return out;
    if (step.norm() < 1e-5) break;
  }
  double k = 0;
  if (have_accepted) {
    r = std::move(accepted);
    k = accepted_k;
  } else {
    r = Residual(p, s0, h, &k);
  }
  const double e = 1e-4;
  J.col(0) = (Residual(p, s0 + e, h, nullptr) - Residual(p, s0 - e, h, nullptr)) / (2 * e);
  J.col(1) = (Residual(p, s0, h + e, nullptr) - Residual(p, s0, h - e, nullptr)) / (2 * e);
  const double dof = std::max(1, bins - 3);
  const double var_res = r.squaredNorm() / dof;
  const Eigen::Matrix2d cov = var_res * (J.transpose() * J).inverse();
  if (!(k > 0) || !(cov(1, 1) >= 0)) return out;
  out.ok = true;
  out.radius_px = h;
  out.offset_px = s0;
  out.residual_rms = std::sqrt(var_res) / kBinPx;
  out.sigma_px = std::sqrt(kCalibration * kBinCorrelation * cov(1, 1) + kFloorPx * kFloorPx);
  return out;
}

EdgeRadius FitEdgeRadius(const std::vector<CoverageSample>& pixels, const Eigen::Vector2d& centre,
                         const Eigen::Vector2d& axis, double guess_px) {
  if (pixels.size() < 9 || !(guess_px > 0.5)) return EdgeRadius();
  return FitEdgeProfile(BinEdgeProfile(pixels, centre, axis), guess_px);
}

}  // namespace aerofit
