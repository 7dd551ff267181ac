// SpinPriorResidual: a measured spin with the measurement's error, on the
// launch block's spin (indices kSpinX..kSpinZ, rad/s, the scenario's spin
// frame). Three residuals (MODEL.md, priors and nuisances):
//   r0 = (|w| - |w_m|) / (s_rel |w_m|)          the magnitude
//   r1 = theta (t . e_t) / s_angle               the axis, across the flight
//   r2 = theta (t . e_g) / s_gyro                the axis, towards the flight
// with u = w_m / |w_m|, e_g the unit part of the nominal launch velocity
// direction perpendicular to u (tilting the axis towards it adds gyro spin:
// the spin efficiency), e_t = u x e_g; theta in [0, pi] the angle between w
// and u, and t the unit direction of w's part perpendicular to u: the axis's
// tilt as a vector (the sphere's logarithm at u), smooth everywhere but at
// the reversed axis. (Until stop 26 r1, r2 were atan2(w . e_t, w . u) and
// atan2(w . e_g, w . u): the same to first order, but both saturate at
// pi/2 on the circle 90 degrees from u, where their derivatives vanish or
// diverge; Gauss-Newton steps parked SpinDOE flights there, at 90.0000
// degrees with a singular Jacobian.) When the velocity is along u there is
// no gyro direction: any perpendicular pair, both with s_angle.
// Parameter block: the launch block.
#ifndef AEROFIT_FIT_SPIN_PRIOR_RESIDUAL_H_
#define AEROFIT_FIT_SPIN_PRIOR_RESIDUAL_H_

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <cmath>
#include <numbers>

#include "aerofit/core/scalar.h"
#include "aerofit/core/scenario.h"
#include "aerofit/fit/differentiation.h"
#include "aerofit/fit/launch_parameters.h"
#include "aerofit/fit/observations.h"

namespace aerofit {

// The frame of a spin prior: u along the measured spin, e_g, e_t as above,
// and the sigma of the gyro angle that applies (s_angle when isotropic).
struct SpinPriorFrame {
  Eigen::Vector3d u = Eigen::Vector3d::UnitX(), e_g = Eigen::Vector3d::UnitY(),
                  e_t = Eigen::Vector3d::UnitZ();
  double magnitude = 1.0;  // |w_m|
  double gyro_sigma = 0.0;
  bool isotropic = false;
};

// The nominal launch velocity direction of `s` in its spin frame.
Eigen::Vector3d LaunchDirectionInSpinFrame(const Scenario& s);
// The frame for `prior` and a launch direction `v` (in the spin frame).
SpinPriorFrame MakeSpinPriorFrame(const SpinPrior& prior, const Eigen::Vector3d& v);

// How far a spin is from the measured one: the angle between the axes
// [deg] and |w| / |w_m|.
struct SpinPriorMisfit {
  double angle_deg = 0.0, magnitude_ratio = 0.0;
};
SpinPriorMisfit SpinMisfit(const SpinPrior& prior, const Eigen::Vector3d& w);

class SpinPriorResidual {
 public:
  SpinPriorResidual(const SpinPrior& prior, const SpinPriorFrame& frame)
      : prior_(prior), frame_(frame) {}

  template <typename T>
  bool operator()(const T* launch, T* residual) const {
    using std::atan2;
    const Vec3<T> w(launch[kSpinX], launch[kSpinY], launch[kSpinZ]);
    const T along = w.dot(CastVec<T>(frame_.u));
    const T gyro = w.dot(CastVec<T>(frame_.e_g));
    const T across = w.dot(CastVec<T>(frame_.e_t));
    residual[0] = (SafeNorm(w) - T(frame_.magnitude)) / T(prior_.relative_sigma * frame_.magnitude);
    T tilt_across, tilt_gyro;
    Tilt(along, gyro, across, &tilt_across, &tilt_gyro);
    residual[1] = tilt_across / T(prior_.angle_sigma);
    residual[2] = tilt_gyro / T(frame_.gyro_sigma);
    return true;
  }

  // The sigmas of the three residuals, in their units (1, rad, rad).
  double sigma(int i) const {
    return i == 0 ? prior_.relative_sigma : i == 1 ? prior_.angle_sigma : frame_.gyro_sigma;
  }

  static ceres::CostFunction* Create(const SpinPrior& prior, const Scenario& scenario,
                                     Differentiation differentiation) {
    return MakeCostFunction<SpinPriorResidual, kLaunchBlockSize>(
        new SpinPriorResidual(prior,
                              MakeSpinPriorFrame(prior, LaunchDirectionInSpinFrame(scenario))),
        3, differentiation);
  }

 private:
  // The tilt theta t (above) in components across and towards the flight:
  // (across, gyro) theta / p, with p = |(gyro, across)| the part of w
  // perpendicular to u and theta = atan2(p, along). Near the axis (p below
  // 1e-6 of |along|) theta / p is taken as its limit 1 / along (the same to
  // 1e-12), which keeps a Jet's derivative finite where p's is not. The
  // reversed axis has no direction of tilt: there the tilt is pi across
  // (a constant; the data move the spin off it). A spin too small to have an
  // axis has no tilt.
  template <typename T>
  static void Tilt(const T& along, const T& gyro, const T& across, T* tilt_across, T* tilt_gyro) {
    using std::atan2;
    using std::sqrt;
    const double a = ValueOf(along),
                 p2 = ValueOf(gyro) * ValueOf(gyro) + ValueOf(across) * ValueOf(across);
    if (a * a + p2 <= 1e-24) {
      *tilt_across = T(0.0);
      *tilt_gyro = T(0.0);
    } else if (p2 <= 1e-12 * a * a && a < 0.0) {
      *tilt_across = T(std::numbers::pi);
      *tilt_gyro = T(0.0);
    } else if (p2 <= 1e-12 * a * a) {
      const T scale = T(1.0) / along;
      *tilt_across = across * scale;
      *tilt_gyro = gyro * scale;
    } else {
      const T p = sqrt(gyro * gyro + across * across);
      const T scale = atan2(p, along) / p;
      *tilt_across = across * scale;
      *tilt_gyro = gyro * scale;
    }
  }

  SpinPrior prior_;
  SpinPriorFrame frame_;
};

}  // namespace aerofit

#endif  // AEROFIT_FIT_SPIN_PRIOR_RESIDUAL_H_
