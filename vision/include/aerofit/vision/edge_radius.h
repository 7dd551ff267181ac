// The apparent radius of a ball from the edge of its (motion-blurred) image,
// not from its area: the summed coverage of a streak is pi R^2 only when the
// coverage is exact, and the detector's is not (its core pixels count as
// fully covered, noise is clamped at 0 and 1), which biases sqrt(area / pi).
//
// Along a direction n the coverage summed across n (the marginal profile
// P(s), s = (p - c) . n) of a convex object moving along m, perpendicular to
// n, is its chord length at s whatever the blur: each instant of the
// exposure adds the same chord. For a disc or the ellipse a sphere projects
// to that is k sqrt(h^2 - (s - s0)^2), h the half-width of the image along
// n (its support half-width: half its extent n . u). The radius is h,
// fitted to the profile's edges: P(s) is binned at 0.25 px, each pixel's
// coverage spread over its 1 px footprint in s, and the model is the
// semicircle convolved with a Gaussian of variance 1/12 (the pixel) + 1/12
// (the spreading), fitted in s0, h and k by Gauss-Newton.
//
// Its standard deviation comes from the fit's residuals (so compression
// noise, which is far from the sensor's, is measured where it is), scaled
// for the bins' correlation and calibrated on rendered clips (TRACKING.md).
#ifndef AEROFIT_VISION_EDGE_RADIUS_H_
#define AEROFIT_VISION_EDGE_RADIUS_H_

#include <Eigen/Core>
#include <vector>

namespace aerofit {

struct CoverageSample {
  Eigen::Vector2d uv;  // pixel centre [px]
  double alpha;        // coverage estimate, 0..1 plus noise: not clamped (see .cc)
};

struct EdgeRadius {
  bool ok = false;
  double radius_px = 0.0;     // h, the half-width along `axis`
  double sigma_px = 0.0;      // its standard deviation
  double offset_px = 0.0;     // s0: the profile's centre minus `centre`, along `axis`
  double residual_rms = 0.0;  // of the profile fit, coverage x px per px
};

// The profile FitEdgeRadius fits: the pixels' coverage binned along `axis`
// (a unit vector) about `centre`; no bins when there are too few pixels or
// the profile is too short or too long to fit.
struct EdgeProfile {
  double s_lo = 0.0;  // the first bin's start along the axis [px]
  Eigen::VectorXd b;  // coverage per bin
};
EdgeProfile BinEdgeProfile(const std::vector<CoverageSample>& pixels, const Eigen::Vector2d& centre,
                           const Eigen::Vector2d& axis);
// The fit of a binned profile: FitEdgeRadius is
// FitEdgeProfile(BinEdgeProfile(pixels, centre, axis), guess_px).
EdgeRadius FitEdgeProfile(const EdgeProfile& profile, double guess_px);

// Fits the profile across `axis` (a unit vector: for a motion-blurred ball
// the minor axis of its image, perpendicular to the motion) about `centre`;
// `guess_px` is a first radius (the moment ellipse's minor semi-axis).
EdgeRadius FitEdgeRadius(const std::vector<CoverageSample>& pixels, const Eigen::Vector2d& centre,
                         const Eigen::Vector2d& axis, double guess_px);

}  // namespace aerofit

#endif  // AEROFIT_VISION_EDGE_RADIUS_H_
