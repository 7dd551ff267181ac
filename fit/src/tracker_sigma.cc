#include "aerofit/fit/tracker_sigma.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace aerofit {
namespace {

// Detector constants (blob_detector.cc: kNoiseCorrelation, kRimErrorPx).
constexpr double kNoiseCorrelation = 9.0;
constexpr double kRimErrorPx = 0.25;
constexpr int kSub = 4;  // points per pixel along each axis
// The region's growth beyond the coarse component and the coarse
// threshold's floor (blob_detector.cc: kRegionGrowPx; min_threshold).
constexpr int kRegionGrowPx = 2;
constexpr double kMinThreshold = 12.0;
constexpr double kMaxCells = 40000.0;

// The fraction of s in [0, 1] for which |q - s b| <= 1 (unit circle).
double CoveredFraction(const Eigen::Vector2d& q, const Eigen::Vector2d& b) {
  const double bb = b.squaredNorm(), qb = q.dot(b), qq = q.squaredNorm();
  if (bb < 1e-12) return qq <= 1.0 ? 1.0 : 0.0;
  const double disc = qb * qb - bb * (qq - 1.0);
  if (disc <= 0.0) return 0.0;
  const double root = std::sqrt(disc);
  const double s0 = (qb - root) / bb, s1 = (qb + root) / bb;
  return std::max(0.0, std::min(1.0, s1) - std::max(0.0, s0));
}

}  // namespace

double BlobCentroidSigma(const TrackerModel& m, double major_px, double minor_px,
                         const Eigen::Vector2d& blur_px, int detection_scale) {
  if (!m.blob_model) return m.sigma_px;
  double a = std::max(major_px, 0.5), b = std::max(minor_px, 0.5);
  Eigen::Vector2d blur = blur_px;
  const int s = std::max(detection_scale, 1);
  const int grow = kRegionGrowPx + s;
  // A large image (near the camera, a long streak) is computed on a smaller
  // copy of itself: the noise term tends to a constant with the size (the
  // region's pixels and its area grow alike) and the rim term to 0, so a
  // copy of kMaxCells pixels errs by the relative width of the grown band.
  const double cells = (2 * (a + 0.5 * std::abs(blur[0]) + grow + 2) + 1) *
                       (2 * (b + 0.5 * std::abs(blur[1]) + grow + 2) + 1);
  const double shrink = cells > kMaxCells ? std::sqrt(cells / kMaxCells) : 1.0;
  a /= shrink;
  b /= shrink;
  blur /= shrink;
  // In coordinates where the ellipse is the unit circle; the streak starts
  // at -blur/2 and ends at +blur/2 about the frame's centre (0, 0).
  const Eigen::Vector2d scaled_blur(blur[0] / a, blur[1] / b);
  const int hu = static_cast<int>(std::ceil(a + 0.5 * std::abs(blur[0]))) + grow + 2;
  const int hv = static_cast<int>(std::ceil(b + 0.5 * std::abs(blur[1]))) + grow + 2;
  const int nu = 2 * hu + 1, nv = 2 * hv + 1;
  std::vector<double> alpha(nu * nv, 0.0);
  for (int v = -hv; v <= hv; ++v) {
    for (int u = -hu; u <= hu; ++u) {
      double sum = 0.0;
      for (int i = 0; i < kSub; ++i) {
        for (int j = 0; j < kSub; ++j) {
          const double pu = u + (i + 0.5) / kSub - 0.5, pv = v + (j + 0.5) / kSub - 0.5;
          const Eigen::Vector2d q(pu / a + 0.5 * scaled_blur[0], pv / b + 0.5 * scaled_blur[1]);
          sum += CoveredFraction(q, scaled_blur);
        }
      }
      alpha[(v + hv) * nu + (u + hu)] = sum / (kSub * kSub);
    }
  }
  // The detector's region: what differs from the background by its coarse
  // threshold, grown by the dilations (once at the detection scale, then
  // kRegionGrowPx at full resolution): a square window, applied by rows
  // and then by columns.
  const double threshold = std::max(kMinThreshold, 6.0 * m.noise / s) / m.contrast;
  std::vector<char> seed(nu * nv), rows(nu * nv, 0), region(nu * nv, 0);
  for (int k = 0; k < nu * nv; ++k) seed[k] = alpha[k] >= threshold;
  for (int v = 0; v < nv; ++v) {
    for (int u = 0; u < nu; ++u) {
      for (int d = std::max(0, u - grow); d <= std::min(nu - 1, u + grow) && !rows[v * nu + u];
           ++d) {
        rows[v * nu + u] = seed[v * nu + d];
      }
    }
  }
  for (int v = 0; v < nv; ++v) {
    for (int u = 0; u < nu; ++u) {
      for (int d = std::max(0, v - grow); d <= std::min(nv - 1, v + grow) && !region[v * nu + u];
           ++d) {
        region[v * nu + u] = rows[d * nu + u];
      }
    }
  }
  double A = 0, Su = 0, Sv = 0, Suu = 0, Suv = 0, Svv = 0;  // alpha moments
  double N0 = 0, Nu = 0, Nv = 0, Nuu = 0, Nvv = 0;          // noise moments
  const double var_alpha = (m.noise / m.contrast) * (m.noise / m.contrast);
  for (int v = -hv; v <= hv; ++v) {
    for (int u = -hu; u <= hu; ++u) {
      const int k = (v + hv) * nu + (u + hu);
      if (!region[k]) continue;
      // Every pixel of the region carries the noise of its coverage (the
      // colour-line estimate, CoverPixel).
      N0 += var_alpha;
      Nu += var_alpha * u;
      Nv += var_alpha * v;
      Nuu += var_alpha * u * u;
      Nvv += var_alpha * v * v;
      const double al = alpha[k];
      A += al;
      Su += al * u;
      Sv += al * v;
      Suu += al * u * u;
      Suv += al * u * v;
      Svv += al * v * v;
    }
  }
  if (!(A > 0)) return m.sigma_px;
  const double cu = Su / A, cv = Sv / A;
  const double var_u = (Nuu - 2 * cu * Nu + cu * cu * N0) / (A * A);
  const double var_v = (Nvv - 2 * cv * Nv + cv * cv * N0) / (A * A);
  // The moment ellipse's semi-minor axis (2 sqrt of the smaller second
  // moment), as the detector's rim term uses it.
  const double cuu = Suu / A - cu * cu, cvv = Svv / A - cv * cv, cuv = Suv / A - cu * cv;
  const double smaller =
      0.5 * (cuu + cvv) - std::sqrt(0.25 * (cuu - cvv) * (cuu - cvv) + cuv * cuv);
  const double minor = 2.0 * std::sqrt(std::max(smaller, 1.0 / 12.0)) * shrink;
  const double rim = kRimErrorPx / std::max(minor, 0.5);
  return std::sqrt(kNoiseCorrelation * std::max({var_u, var_v, 0.0}) + rim * rim +
                   m.floor_px * m.floor_px + m.extra_px * m.extra_px);
}

int DetectionScale(int width) { return width >= 1800 ? 3 : (width >= 1280 ? 2 : 1); }

std::string DescribeTracker(const TrackerModel& m) {
  char b[240];
  if (!m.blob_model) {
    std::snprintf(b, sizeof b, "sigma %.3g px per axis in every frame", m.sigma_px);
  } else {
    std::snprintf(b, sizeof b,
                  "the blob detector's sigma model: noise %.3g, contrast %.3g grey levels, "
                  "aspect %.3g, floor %.3g px, extra %.3g px",
                  m.noise, m.contrast, m.aspect, m.floor_px, m.extra_px);
  }
  std::string s = b;
  if (m.sigma_radius_px > 0) {
    std::snprintf(b, sizeof b, "; apparent size to %.3g px", m.sigma_radius_px);
    s += b;
  }
  return s;
}

}  // namespace aerofit
