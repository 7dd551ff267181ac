// A measured spin with its error (spin_prior_residual.h, MODEL.md "Spin
// prior"): the three residuals' values in the cases they are defined by,
// their Jets against central differences, the isotropic case, the fit's
// warning when the spin is not free as a whole, and a synthetic recovery:
// flights of a spinning ball whose measured axis is 2 sigma off the truth.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "aerofit/core/error.h"
#include "aerofit/fit/fit.h"
#include "aerofit/fit/launch_parameters.h"
#include "aerofit/fit/observations.h"
#include "aerofit/fit/spin_prior_residual.h"
#include "fit_test_util.h"

namespace aerofit {
namespace {

using fittest::FlightOf;
using fittest::FrameTimes;
using fittest::kDeg;
using fittest::ObservationsOf;
using fittest::PointsOf;
using fittest::SpinningBall;

SpinPrior Prior(const Eigen::Vector3d& w, double rel, double angle_deg, double gyro_deg) {
  SpinPrior p;
  p.value = w;
  p.relative_sigma = rel;
  p.angle_sigma = angle_deg * kDeg;
  p.gyro_sigma = gyro_deg * kDeg;
  p.key = "flights[0].spin_prior";
  return p;
}

// The three residuals at spin w (the rest of the launch block arbitrary).
std::array<double, 3> Residuals(const SpinPriorResidual& f, const Eigen::Vector3d& w) {
  std::array<double, kLaunchBlockSize> block{};
  block[kSpeed] = 20.0;
  block[kSpinX] = w.x();
  block[kSpinY] = w.y();
  block[kSpinZ] = w.z();
  std::array<double, 3> r{};
  f(block.data(), r.data());
  return r;
}

// A measured backspin-like axis, the flight along x: u = -y, e_g = x,
// e_t = u x e_g = z.
const Eigen::Vector3d kMeasured(0.0, -150.0, 0.0);
const Eigen::Vector3d kVelocity(1.0, 0.0, 0.0);
constexpr double kPi = std::numbers::pi;

TEST(SpinPriorResidual, FrameFollowsTheMeasuredAxisAndTheFlight) {
  const SpinPrior p = Prior(kMeasured, 0.05, 5.0, 30.0);
  const SpinPriorFrame f = MakeSpinPriorFrame(p, kVelocity);
  EXPECT_FALSE(f.isotropic);
  EXPECT_NEAR((f.u - Eigen::Vector3d(0, -1, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((f.e_g - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((f.e_t - Eigen::Vector3d(0, 0, 1)).norm(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(f.magnitude, 150.0);
  EXPECT_DOUBLE_EQ(f.gyro_sigma, 30.0 * kDeg);
  // A velocity with a part along the axis: e_g is its perpendicular part.
  const SpinPriorFrame g = MakeSpinPriorFrame(p, Eigen::Vector3d(1.0, -1.0, 0.0));
  EXPECT_NEAR((g.e_g - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-15);
}

TEST(SpinPriorResidual, ZeroAtTheMeasuredSpin) {
  const SpinPrior p = Prior(Eigen::Vector3d(20.0, -180.0, 90.0), 0.01, 2.4, 2.4);
  const SpinPriorResidual f(p, MakeSpinPriorFrame(p, Eigen::Vector3d(0.2, 0.97, 0.1)));
  for (double r : Residuals(f, p.value)) EXPECT_NEAR(r, 0.0, 1e-12);
}

TEST(SpinPriorResidual, AngleAcrossTheFlightTowardsItAndMagnitude) {
  const SpinPrior p = Prior(kMeasured, 0.05, 5.0, 30.0);
  const SpinPriorResidual f(p, MakeSpinPriorFrame(p, kVelocity));
  const double a = 7.0 * kDeg;
  // Across the flight: a rotation about the velocity (x) by a.
  const Eigen::Vector3d across = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()) * kMeasured;
  std::array<double, 3> r = Residuals(f, across);
  EXPECT_NEAR(r[0], 0.0, 1e-12);
  EXPECT_NEAR(std::abs(r[1]), a / (5.0 * kDeg), 1e-12);
  EXPECT_NEAR(r[2], 0.0, 1e-12);
  // Towards the flight: a rotation about e_t (z), the axis tilts into x.
  const Eigen::Vector3d towards = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) * kMeasured;
  ASSERT_GT(towards.x(), 0.0);  // towards +x, the velocity
  r = Residuals(f, towards);
  EXPECT_NEAR(r[0], 0.0, 1e-12);
  EXPECT_NEAR(r[1], 0.0, 1e-12);
  EXPECT_NEAR(r[2], a / (30.0 * kDeg), 1e-12);
  // Away from the flight: the sign turns.
  EXPECT_NEAR(Residuals(f, Eigen::AngleAxisd(-a, Eigen::Vector3d::UnitZ()) * kMeasured)[2],
              -a / (30.0 * kDeg), 1e-12);
  // The magnitude, relative: |w| = 1.08 |w_m| is 0.08 / 0.05 sigmas.
  r = Residuals(f, 1.08 * kMeasured);
  EXPECT_NEAR(r[0], 0.08 / 0.05, 1e-12);
  EXPECT_NEAR(r[1], 0.0, 1e-12);
  EXPECT_NEAR(r[2], 0.0, 1e-12);
  // The misfit reported: the angle between the axes and the ratio.
  const SpinPriorMisfit m = SpinMisfit(p, 1.08 * towards);
  EXPECT_NEAR(m.angle_deg, 7.0, 1e-10);
  EXPECT_NEAR(m.magnitude_ratio, 1.08, 1e-12);
  EXPECT_DOUBLE_EQ(f.sigma(0), 0.05);
  EXPECT_DOUBLE_EQ(f.sigma(1), 5.0 * kDeg);
  EXPECT_DOUBLE_EQ(f.sigma(2), 30.0 * kDeg);
}

TEST(SpinPriorResidual, IsotropicWhenTheFlightIsAlongTheAxis) {
  const SpinPrior p = Prior(kMeasured, 0.05, 5.0, 30.0);
  const SpinPriorFrame f = MakeSpinPriorFrame(p, Eigen::Vector3d(0.0, -1.0, 0.001));
  EXPECT_TRUE(f.isotropic);
  // No gyro direction: both angles with the axis sigma, a right-handed
  // orthonormal frame about u.
  EXPECT_DOUBLE_EQ(f.gyro_sigma, 5.0 * kDeg);
  EXPECT_NEAR(f.u.dot(f.e_g), 0.0, 1e-15);
  EXPECT_NEAR(f.e_g.norm(), 1.0, 1e-15);
  EXPECT_NEAR((f.u.cross(f.e_g) - f.e_t).norm(), 0.0, 1e-15);
  const SpinPriorResidual res(p, f);
  // Any tilt by a, in any direction, is a / s_angle in all.
  for (const double phi : {0.0, 0.7, 2.0, 4.0}) {
    const Eigen::Vector3d about = std::cos(phi) * f.e_g + std::sin(phi) * f.e_t;
    const std::array<double, 3> r =
        Residuals(res, Eigen::AngleAxisd(3.0 * kDeg, about) * kMeasured);
    EXPECT_NEAR(std::hypot(r[1], r[2]), 3.0 / 5.0, 2e-3) << phi;
  }
  // A velocity of exactly the axis, and the opposite one.
  EXPECT_TRUE(MakeSpinPriorFrame(p, kMeasured).isotropic);
  EXPECT_TRUE(MakeSpinPriorFrame(p, -kMeasured).isotropic);
}

// The tilt residuals are the tilt as a vector: for any direction and any
// angle to 180 degrees, r1^2 s_angle^2 + r2^2 s_gyro^2 is the angle between
// the axes squared, and (r1 s_angle, r2 s_gyro) points the way the axis
// tilted; the magnitude residual does not see the tilt.
TEST(SpinPriorResidual, TheTiltIsTheAngleBetweenTheAxesInItsDirectionTo180Degrees) {
  const SpinPrior p = Prior(kMeasured, 0.05, 5.0, 30.0);
  const SpinPriorFrame frame = MakeSpinPriorFrame(p, kVelocity);
  const SpinPriorResidual f(p, frame);
  for (const double b_deg : {10.0, 60.0, 89.9, 90.0, 90.1, 135.0, 179.0}) {
    for (const double phi : {0.0, 0.4, 1.5, 2.5, 4.0, 5.5}) {
      // The axis tilted by b towards cos(phi) e_t + sin(phi) e_g.
      const Eigen::Vector3d towards = std::cos(phi) * frame.e_t + std::sin(phi) * frame.e_g;
      const Eigen::Vector3d w = Eigen::AngleAxisd(b_deg * kDeg, frame.u.cross(towards)) * kMeasured;
      const std::array<double, 3> r = Residuals(f, w);
      const double across = r[1] * 5.0 * kDeg, gyro = r[2] * 30.0 * kDeg;
      EXPECT_NEAR(std::hypot(across, gyro), b_deg * kDeg, 1e-12) << b_deg << " " << phi;
      EXPECT_NEAR(across, b_deg * kDeg * std::cos(phi), 1e-12) << b_deg << " " << phi;
      EXPECT_NEAR(gyro, b_deg * kDeg * std::sin(phi), 1e-12) << b_deg << " " << phi;
      EXPECT_NEAR(r[0], 0.0, 1e-12);
    }
  }
  // The reversed axis: pi across (no direction to tilt in).
  const std::array<double, 3> r = Residuals(f, -kMeasured);
  EXPECT_NEAR(r[1] * 5.0 * kDeg, kPi, 1e-12);
  EXPECT_EQ(r[2], 0.0);
}

// Jets against central differences at generic spins, through the cost
// function the fit uses (MakeCostFunction, the launch block).
TEST(SpinPriorResidual, JetsAgreeWithCentralDifferences) {
  const SpinPrior p = Prior(Eigen::Vector3d(20.0, -180.0, 90.0), 0.03, 4.0, 20.0);
  const SpinPriorFrame frame = MakeSpinPriorFrame(p, Eigen::Vector3d(0.3, 0.9, 0.2));
  std::unique_ptr<ceres::CostFunction> cost(MakeCostFunction<SpinPriorResidual, kLaunchBlockSize>(
      new SpinPriorResidual(p, frame), 3, Differentiation::kAutomatic));
  // An axis perpendicular to the measured spin: turning about it tilts
  // the spin by the angle turned.
  const Eigen::Vector3d kTiltAxis =
      Eigen::Vector3d(20.0, -180.0, 90.0).cross(Eigen::Vector3d(0.6, 0.0, 0.8)).normalized();
  for (const Eigen::Vector3d& w :
       {Eigen::Vector3d(20.0, -180.0, 90.0), Eigen::Vector3d(35.0, -170.0, 70.0),
        Eigen::Vector3d(-10.0, -120.0, 140.0), Eigen::Vector3d(0.5, -0.3, 0.2),
        // Tilted by 90 degrees (w . u = 0, where the projection angles of
        // before stop 26 were singular), by 135 and by 179.
        Eigen::Vector3d(Eigen::AngleAxisd(kPi / 2, kTiltAxis) *
                        Eigen::Vector3d(20.0, -180.0, 90.0)),
        Eigen::Vector3d(Eigen::AngleAxisd(0.75 * kPi, kTiltAxis) *
                        Eigen::Vector3d(20.0, -180.0, 90.0)),
        Eigen::Vector3d(Eigen::AngleAxisd(179.0 * kDeg, kTiltAxis) *
                        Eigen::Vector3d(20.0, -180.0, 90.0))}) {
    std::array<double, kLaunchBlockSize> block{};
    block[kSpinX] = w.x();
    block[kSpinY] = w.y();
    block[kSpinZ] = w.z();
    const double* params[] = {block.data()};
    std::array<double, 3> r{};
    std::array<double, 3 * kLaunchBlockSize> jac{};
    double* jacs[] = {jac.data()};
    ASSERT_TRUE(cost->Evaluate(params, r.data(), jacs));
    const std::array<double, 3> r0 = Residuals(SpinPriorResidual(p, frame), w);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r[i], r0[i], 1e-12);
    for (int j = 0; j < kLaunchBlockSize; ++j) {
      const bool spin = j >= kSpinX && j <= kSpinZ;
      const double h = 1e-6 * std::max(1.0, w.norm());
      std::array<double, kLaunchBlockSize> up = block, down = block;
      up[j] += h;
      down[j] -= h;
      double rp[3], rm[3];
      const double* pu[] = {up.data()};
      const double* pd[] = {down.data()};
      ASSERT_TRUE(cost->Evaluate(pu, rp, nullptr));
      ASSERT_TRUE(cost->Evaluate(pd, rm, nullptr));
      for (int i = 0; i < 3; ++i) {
        const double fd = (rp[i] - rm[i]) / (2 * h);
        const double ad = jac[i * kLaunchBlockSize + j];
        if (!spin) {
          EXPECT_EQ(ad, 0.0) << "residual " << i << " depends on launch entry " << j;
          continue;
        }
        EXPECT_NEAR(ad, fd, 1e-6 * std::max(1.0, std::abs(fd)))
            << "residual " << i << ", entry " << j << ", w " << w.transpose();
      }
    }
  }
  // At w = 0 (no axis) the Jets stay finite.
  std::array<double, kLaunchBlockSize> zero{};
  const double* pz[] = {zero.data()};
  std::array<double, 3> r{};
  std::array<double, 3 * kLaunchBlockSize> jac{};
  double* jacs[] = {jac.data()};
  ASSERT_TRUE(cost->Evaluate(pz, r.data(), jacs));
  for (double v : jac) EXPECT_TRUE(std::isfinite(v));
}

// --- In a fit ----------------------------------------------------------

struct SpinCase {
  Eigen::Vector3d truth, measured;
  double speed, pitch_deg, heading_deg;
};

// Three flights with points at 1 mm (noise of 1 mm, seeded), spin free in
// a spin_prior at `measured` of sigmas (rel, angle, gyro); the start is the
// measured spin.
FitResult FitWithSpinPrior(const std::vector<SpinCase>& cases, double rel, double angle_deg,
                           double gyro_deg) {
  std::mt19937 rng(7);
  std::vector<FlightObservations> flights;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const SpinCase& c = cases[k];
    const Scenario truth = SpinningBall(c.truth, c.speed, c.pitch_deg, c.heading_deg);
    Scenario start = truth;
    start.launch.spin = c.measured;
    start.coefficients.cd = 0.12;
    start.coefficients.cm = 0.25;
    FlightObservations f = FlightOf("F" + std::to_string(k), start,
                                    {"speed", "pitch_deg", "heading_deg", "height", "spin"});
    f.object = "ball";
    f.points = PointsOf(truth, FrameTimes(40, 80.0), 0.001, 0.0, &rng, 0.001);
    f.spin_prior = Prior(c.measured, rel, angle_deg, gyro_deg);
    flights.push_back(f);
  }
  FitSettings settings;
  settings.free = {"cd", "cm"};
  return FitObservations({ObservationsOf(flights)}, settings);
}

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) / kDeg;
}

// The measured axes: the truth turned 2 sigma (10 deg) about the flight,
// i.e. across it, where the data tell the axis best.
std::vector<SpinCase> TwoSigmaOff() {
  std::vector<SpinCase> cases;
  const Eigen::Vector3d truths[3] = {
      {0.0, -140.0, 40.0}, {10.0, 120.0, -60.0}, {-5.0, -90.0, -110.0}};
  const double speeds[3] = {20.0, 17.0, 23.0}, pitches[3] = {12.0, 6.0, 9.0},
               headings[3] = {4.0, -3.0, 0.0};
  for (int k = 0; k < 3; ++k) {
    const Scenario s = SpinningBall(truths[k], speeds[k], pitches[k], headings[k]);
    const Eigen::Vector3d v = Eigen::Vector3d(std::cos(s.launch.pitch) * std::cos(s.launch.heading),
                                              std::cos(s.launch.pitch) * std::sin(s.launch.heading),
                                              std::sin(s.launch.pitch));
    cases.push_back({truths[k], Eigen::AngleAxisd((k % 2 ? -10.0 : 10.0) * kDeg, v) * truths[k],
                     speeds[k], pitches[k], headings[k]});
  }
  return cases;
}

// The angle about the flight direction v between the parts of a and b
// across it [deg]: how far an axis has turned across the flight.
double AcrossAngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                      const Eigen::Vector3d& v) {
  const Eigen::Vector3d n = v.normalized();
  const Eigen::Vector3d pa = a - a.dot(n) * n, pb = b - b.dot(n) * n;
  return AngleDeg(pa, pb);
}

Eigen::Vector3d LaunchDirection(const SpinCase& c) {
  return Eigen::Vector3d(std::cos(c.pitch_deg * kDeg) * std::cos(c.heading_deg * kDeg),
                         std::cos(c.pitch_deg * kDeg) * std::sin(c.heading_deg * kDeg),
                         std::sin(c.pitch_deg * kDeg));
}

// The SpinDOE-like error, the same all round (5 deg): the data turn each
// axis back from 2 sigma off to near the truth, and cd, cm come back within
// 2 sigma (cm with the 5% of |w|: the linear law's force is cm |w_perp|).
TEST(SpinPriorFit, DataPullTheAxisTowardsTheTruthAndTheCoefficientsComeBack) {
  const std::vector<SpinCase> cases = TwoSigmaOff();
  const FitResult r = FitWithSpinPrior(cases, 0.05, 5.0, 5.0);
  ASSERT_TRUE(r.converged) << r.termination;
  ASSERT_EQ(r.fitted_scenarios.size(), cases.size());
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Eigen::Vector3d w = r.fitted_scenarios[k].launch.spin;
    // About 10 deg (the truths are not quite perpendicular to the flight).
    EXPECT_NEAR(AngleDeg(cases[k].measured, cases[k].truth), 10.0, 0.2);
    // More than halfway back (the data's own sigma on the axis is a few
    // degrees: the posterior lies between them and the prior).
    EXPECT_LT(AngleDeg(w, cases[k].truth), 0.5 * AngleDeg(cases[k].measured, cases[k].truth))
        << "flight " << k << ": " << w.transpose();
    // The report's misfit is the fitted axis's angle from the measured one.
    ASSERT_TRUE(r.flight_residuals[k].has_spin_prior);
    EXPECT_NEAR(r.flight_residuals[k].spin_angle_deg, AngleDeg(w, cases[k].measured), 1e-9);
    EXPECT_NEAR(r.flight_residuals[k].spin_magnitude_ratio, w.norm() / cases[k].measured.norm(),
                1e-12);
  }
  const FitParameter* cd = fittest::ParameterOf(r, "surface.cd");
  const FitParameter* cm = fittest::ParameterOf(r, "surface.cm");
  ASSERT_TRUE(cd && cm);
  EXPECT_NEAR(cd->value, 0.1, 2 * cd->sigma);
  EXPECT_NEAR(cm->value, 0.2, 2 * cm->sigma);
  // The prior counts: 3 residuals per flight.
  int points = 0;
  for (const FlightFitResiduals& f : r.flight_residuals) points += f.n_points;
  EXPECT_EQ(r.observations, 3 * points + 3 * static_cast<int>(cases.size()));
}

// The Statcast-like error, wide towards the flight (30 deg): across the
// flight the data still turn the axis back; towards it (the gyro part, which
// the linear law's force hardly sees) it may wander within the prior.
TEST(SpinPriorFit, AWideGyroSigmaStillTurnsTheAxisBackAcrossTheFlight) {
  const std::vector<SpinCase> cases = TwoSigmaOff();
  const FitResult r = FitWithSpinPrior(cases, 0.05, 5.0, 30.0);
  ASSERT_TRUE(r.converged) << r.termination;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Eigen::Vector3d w = r.fitted_scenarios[k].launch.spin;
    const Eigen::Vector3d v = LaunchDirection(cases[k]);
    EXPECT_GT(AcrossAngleDeg(cases[k].measured, cases[k].truth, v), 9.9);
    EXPECT_LT(AcrossAngleDeg(w, cases[k].truth, v),
              0.5 * AcrossAngleDeg(cases[k].measured, cases[k].truth, v))
        << "flight " << k;
  }
  const FitParameter* cm = fittest::ParameterOf(r, "surface.cm");
  ASSERT_TRUE(cm);
  EXPECT_NEAR(cm->value, 0.2, 2 * cm->sigma);
}

TEST(SpinPriorFit, TinySigmasHoldTheSpinAtTheMeasuredOne) {
  const std::vector<SpinCase> cases = TwoSigmaOff();
  const FitResult r = FitWithSpinPrior(cases, 1e-5, 1e-3, 1e-3);
  ASSERT_TRUE(r.converged) << r.termination;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Eigen::Vector3d w = r.fitted_scenarios[k].launch.spin;
    EXPECT_LT(AngleDeg(w, cases[k].measured), 0.01) << "flight " << k;
    EXPECT_NEAR(w.norm() / cases[k].measured.norm(), 1.0, 1e-4);
  }
}

TEST(SpinPriorFit, DroppedWithAWarningWhenTheSpinIsNotFreeAsAWhole) {
  Scenario s = SpinningBall(Eigen::Vector3d(0.0, -140.0, 40.0), 20.0, 12.0, 4.0);
  FlightObservations f = FlightOf("F0", s, {"speed", "spin_y"});
  f.points = PointsOf(s, FrameTimes(20, 80.0), 0.001);
  f.spin_prior = Prior(s.launch.spin, 0.05, 5.0, 30.0);
  FitSettings settings;
  settings.free = {"cd"};
  const FitResult r = FitObservations({ObservationsOf({f})}, settings);
  bool warned = false;
  for (const std::string& w : r.warnings) {
    warned |= w.find("spin_prior") != std::string::npos &&
              w.find("flights[0].spin_prior") != std::string::npos;
  }
  EXPECT_TRUE(warned);
  EXPECT_FALSE(r.flight_residuals.at(0).has_spin_prior);
  EXPECT_EQ(r.observations, 3 * 20);  // no prior residuals
}

}  // namespace
}  // namespace aerofit
