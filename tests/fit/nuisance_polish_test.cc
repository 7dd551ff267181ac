// The nuisance polish (nuisance_polish.h, fit --polish): each flight's
// launch nuisances refitted alone at the pooled coefficients from several
// starts. A flight whose data disagree with its measured spin axis leaves
// the pooled solve in a minimum its start leads to; the polish's turned
// starts find the best one, and the fit no longer depends on where the
// coefficients started. On a fit already at its minimum it changes nothing.
#include "aerofit/fit/nuisance_polish.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "aerofit/fit/fit.h"
#include "aerofit/fit/fit_report.h"
#include "aerofit/fit/launch_parameters.h"
#include "aerofit/fit/observations.h"
#include "fit_test_util.h"

namespace aerofit {
namespace {

using fittest::FlightOf;
using fittest::FrameTimes;
using fittest::kDeg;
using fittest::ObservationsOf;
using fittest::ParameterOf;
using fittest::PointsOf;
using fittest::SpinningBall;

SpinPrior PriorAt(const Eigen::Vector3d& w) {
  SpinPrior p;
  p.value = w;
  p.relative_sigma = 0.05;
  p.angle_sigma = 2.4 * kDeg;
  p.gyro_sigma = 2.4 * kDeg;
  p.key = "spin_prior";
  return p;
}

// Four flights at 1 mm, each with a spin_prior (sigma 2.4 degrees on the
// axis, SpinDOE's) at its measured spin, which is also the given launch
// spin. Flight 1's measured spin is the true one turned by `turn_deg` about
// x: the data disagree with it, as they do for the SpinDOE flights that
// end 50-125 degrees from their measured axes.
Observations Flights(double turn_deg = 0.0) {
  const Eigen::Vector3d spins[4] = {
      {0.0, -140.0, 40.0}, {10.0, 120.0, -60.0}, {-5.0, -90.0, -110.0}, {20.0, 150.0, 30.0}};
  const double speeds[4] = {20.0, 17.0, 23.0, 19.0}, pitches[4] = {12.0, 6.0, 9.0, 14.0},
               headings[4] = {4.0, -3.0, 0.0, 2.0};
  std::mt19937 rng(11);
  std::vector<FlightObservations> flights;
  for (int k = 0; k < 4; ++k) {
    const Scenario truth = SpinningBall(spins[k], speeds[k], pitches[k], headings[k]);
    const Eigen::Vector3d measured =
        k == 1 ? Eigen::Vector3d(Eigen::AngleAxisd(turn_deg * kDeg, Eigen::Vector3d::UnitX()) *
                                 spins[k])
               : spins[k];
    Scenario start = truth;
    start.coefficients.cd = 0.12;
    start.coefficients.cm = 0.25;
    start.launch.spin = measured;
    FlightObservations f = FlightOf("F" + std::to_string(k), start,
                                    {"speed", "pitch_deg", "heading_deg", "height", "spin"});
    f.object = "ball";
    f.points = PointsOf(truth, FrameTimes(40, 80.0), 0.001, 0.0, &rng, 0.001);
    f.spin_prior = PriorAt(measured);
    flights.push_back(f);
  }
  return ObservationsOf(flights);
}

FitResult Fit(const Observations& o, bool polish) {
  FitSettings s;
  s.free = {"cd", "cm"};
  s.polish_nuisances = polish;
  return FitObservations({o}, s);
}

// Flight 1's measured axis 165 degrees from the truth: started there, the
// pooled solve stops in a minimum other than the best. The polish's
// starts with the axis turned find a lower one, at least as low as the
// best of six whole pooled fits started from each turned axis (the brute
// force the polish replaces). A reversed given spin with a right prior
// needs no polish: the prior's gradient turns it back (checked while
// writing this test).
TEST(NuisancePolish, AFlightWhoseDataDisagreeWithItsMeasuredAxisFindsItsBestMinimum) {
  const Observations o = Flights(165.0);
  const FitResult stuck = Fit(o, false);
  const FitResult polished = Fit(o, true);
  ASSERT_TRUE(stuck.converged && polished.converged);
  // The brute force: flight 1 given each of the six axes.
  const Eigen::Vector3d w = o.flights[1].spin_prior->value;
  const Eigen::Vector3d p1 = w.unitOrthogonal() * w.norm(), p2 = w.normalized().cross(p1);
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& axis :
       {w, Eigen::Vector3d(-w), p1, Eigen::Vector3d(-p1), p2, Eigen::Vector3d(-p2)}) {
    Observations started = o;
    started.flights[1].scenario.launch.spin = axis;
    const FitResult r = Fit(started, false);
    if (r.converged) best = std::min(best, r.chi2);
  }
  // The case the polish is for (measured with the solver's first trust
  // region at 1e8, bounded_solve.h, and the tilt-vector prior: 3 656 from
  // the measured axis, 3 286 polished; the stuck cases of the old solver
  // and prior, 150 and 110 degrees, the solver now leaves by itself).
  ASSERT_GT(stuck.chi2, best + 100.0) << "the measured start found the best minimum by itself";
  EXPECT_LT(polished.chi2, best + kPolishChi2Tolerance);
  ASSERT_FALSE(polished.polish.empty());
  const PolishRound& first = polished.polish.front();
  EXPECT_EQ(first.flights, 4);
  EXPECT_GE(first.moved, 1);
  // Found from a start other than where the pooled solve stopped (here the
  // measured spin with the pooled nuisances; when the test was written with
  // the old prior, a turned axis).
  EXPECT_LT(first.moved_from[static_cast<int>(PolishStart::kPooled)], first.moved);
  EXPECT_LT(first.chi2_polished, first.chi2_before - 100.0);
  EXPECT_LE(first.chi2_solved, first.chi2_polished + 1e-6);
  // It stopped because its last round gained nothing, or ran out of rounds.
  const PolishRound& last = polished.polish.back();
  EXPECT_TRUE(last.chi2_before - last.chi2_polished < kPolishChi2Tolerance ||
              polished.polish.size() == static_cast<std::size_t>(kMaxPolishRounds));
  // The report and the summary carry the rounds; an unpolished report has
  // no "polish".
  const nlohmann::json& j = polished.report.at("polish").at("rounds");
  ASSERT_EQ(j.size(), polished.polish.size());
  EXPECT_EQ(j[0].at("moved").get<int>(), first.moved);
  EXPECT_EQ(j[0].at("moved_from").at("turned_spin").get<int>(),
            first.moved_from[static_cast<int>(PolishStart::kTurnedSpin)]);
  EXPECT_NE(FitSummary(polished).find("nuisance polish"), std::string::npos);
  // Unpolished, the summary says the polish exists; polished, it does not.
  EXPECT_NE(FitSummary(stuck).find("4 flight(s) have the spin free within a spin_prior and were "
                                   "not polished"),
            std::string::npos);
  EXPECT_EQ(FitSummary(polished).find("not polished"), std::string::npos);
  EXPECT_FALSE(stuck.report.contains("polish"));
}

// Two starts of the coefficients that leave the nuisances in different
// minima (flight 1's axis 150 degrees off; cm from 0.02: chi2 3 431; from
// 0.1: 3 217, as measured with the solver's first trust region at 1e8 and
// the tilt-vector prior) end, polished, at the same fit.
TEST(NuisancePolish, TheFitNoLongerDependsOnTheCoefficientsStart) {
  Observations a = Flights(150.0), b = a;
  for (FlightObservations& f : a.flights) f.scenario.coefficients.cm = 0.02;
  for (FlightObservations& f : b.flights) f.scenario.coefficients.cm = 0.1;
  const FitResult ua = Fit(a, false), ub = Fit(b, false);
  ASSERT_TRUE(ua.converged && ub.converged);
  ASSERT_GT(std::abs(ua.chi2 - ub.chi2), 1.0) << "the two starts reach the same minimum anyway";
  const FitResult pa = Fit(a, true), pb = Fit(b, true);
  ASSERT_TRUE(pa.converged && pb.converged);
  EXPECT_NEAR(pa.chi2, pb.chi2, kPolishChi2Tolerance);
  // Within the solver's resolution: it stops once two steps are each worth
  // less than 0.02 in chi2, about 0.14 sigma (bounded_solve.h; measured
  // 0.08 sigma in cm).
  for (const char* name : {"surface.cd", "surface.cm"}) {
    const FitParameter* x = ParameterOf(pa, name);
    const FitParameter* y = ParameterOf(pb, name);
    ASSERT_TRUE(x && y);
    EXPECT_NEAR(x->value, y->value, 0.15 * x->sigma) << name;
  }
}

// A first solve stopped by the iteration limit, then polished to a
// converged end, is reported converged with a warning that says so (the
// polished SpinDOE spline fit settled 800 in chi2 above the minimum a
// longer first solve reaches, docs/REAL_DATA.md); a fit whose solves all
// converged has no such warning.
TEST(NuisancePolish, ASolveStoppedByTheIterationLimitIsReported) {
  const Observations o = Flights(150.0);
  // Caps from 10 up, until both outcomes were seen: a capped fit that did
  // not converge (no warning: its own status says it), and one that did.
  int warned = 0, capped_unconverged = 0;
  for (int cap = 10; cap <= 16 && (warned == 0 || capped_unconverged == 0); ++cap) {
    FitSettings s;
    s.free = {"cd", "cm"};
    s.polish_nuisances = true;
    s.max_iterations = cap;
    FitResult r;
    try {
      r = FitObservations({o}, s);
    } catch (const std::exception&) {
      continue;  // a solve too short to be usable
    }
    bool warning = false;
    for (const std::string& w : r.warnings) {
      warning = warning || w.find("stopped at the iteration limit (" + std::to_string(cap) + ")") !=
                               std::string::npos;
    }
    EXPECT_EQ(warning, r.converged && r.capped_solves > 0) << "cap " << cap;
    warned += warning;
    capped_unconverged += !r.converged && r.capped_solves > 0;
  }
  const FitResult full = Fit(o, true);
  ASSERT_TRUE(full.converged);
  EXPECT_EQ(full.capped_solves, 0);
  for (const std::string& w : full.warnings)
    EXPECT_EQ(w.find("stopped at the iteration limit"), std::string::npos) << w;
  EXPECT_GT(warned, 0) << "no cap gave a capped solve followed by a converged one";
}

TEST(NuisancePolish, AFitAtItsMinimumIsLeftAsItWas) {
  const Observations o = Flights();
  const FitResult plain = Fit(o, false);
  const FitResult polished = Fit(o, true);
  ASSERT_TRUE(plain.converged && polished.converged);
  ASSERT_EQ(polished.polish.size(), 1u);
  const PolishRound& r = polished.polish.front();
  // Nothing gained: the pooled solve had already found each flight's best.
  EXPECT_LT(r.chi2_before - r.chi2_polished, kPolishChi2Tolerance);
  EXPECT_GE(r.chi2_before - r.chi2_polished, 0.0);
  EXPECT_EQ(r.failed, 0);
  EXPECT_NEAR(polished.chi2, plain.chi2, kPolishChi2Tolerance);
  for (const char* name : {"surface.cd", "surface.cm"}) {
    const FitParameter* a = ParameterOf(polished, name);
    const FitParameter* b = ParameterOf(plain, name);
    ASSERT_TRUE(a && b);
    EXPECT_NEAR(a->value, b->value, 0.05 * b->sigma) << name;
    EXPECT_NEAR(a->sigma, b->sigma, 0.01 * b->sigma) << name;
  }
}

// Nothing but coefficients free: no flight has nuisances to polish.
TEST(NuisancePolish, NoFreeNuisancesNoWork) {
  Observations o = Flights();
  for (FlightObservations& f : o.flights) {
    f.free_launch.clear();
    f.spin_prior.reset();
  }
  const FitResult r = Fit(o, true);
  ASSERT_EQ(r.polish.size(), 1u);
  EXPECT_EQ(r.polish.front().flights, 0);
  EXPECT_EQ(r.polish.front().moved, 0);
  EXPECT_EQ(r.polish.front().simulations, 0);
}

}  // namespace
}  // namespace aerofit
