// The plan's predicted sigmas (plan.h) are the fit's: equal to the fit's
// formal sigmas on the design's noise-free observations, right about
// repeated throws, and borne out by Monte Carlo (many fits of the design's
// pixels with the tracker's noise: the spread of the estimates is the
// predicted sigma within 15%). A design that cannot determine cm says so.
#include "aerofit/fit/plan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "aerofit/core/error.h"
#include "aerofit/fit/design.h"
#include "aerofit/fit/design_sweep.h"
#include "aerofit/fit/fit.h"
#include "aerofit/fit/fit_report.h"
#include "aerofit/fit/tracker_sigma.h"
#include "fit_test_util.h"

namespace aerofit {
namespace {

using fittest::BallJson;
using fittest::DiscJson;

// A side camera square on to the flight, 60 fps, the tracker's model.
nlohmann::json BallSideDesign() {
  nlohmann::json ball = BallJson("paper", 0.02);
  ball["launch"]["spin"] = {0.0, -60.0, 0.0};  // backspin: lift in the image plane
  ball["launch"]["heading_deg"] = 0.0;
  return {{"format", "aerofit.design/1"},
          {"scenario", ball},
          {"duration", 0.8},
          {"cameras",
           {{"side",
             {{"focal", 1400},
              {"distance", 15},
              {"height", 1.5},
              {"resolution", {1920, 1080}},
              {"fps", 30},
              {"exposure", 0.004}}}}},
          {"tracker", {{"model", "blob"}, {"noise", 2}, {"contrast", 60}}},
          {"free", {"cd", "speed"}}};
}

// A frisbee seen by two cameras: one square on, one from behind and above.
nlohmann::json DiscTwoCameraDesign() {
  nlohmann::json disc = DiscJson();
  disc["body"]["rings"] = 3;  // 24 cells: a cheap fit
  disc["body"]["sectors"] = 8;
  return {{"format", "aerofit.design/1"},
          {"scenario", disc},
          {"duration", 0.6},
          {"cameras",
           {{"side",
             {{"focal", 1200},
              {"distance", 8},
              {"x", 2.5},
              {"height", 1.2},
              {"resolution", {1280, 720}},
              {"fps", 30}}},
            {"back",
             {{"focal", 1000},
              {"distance", 0.5},
              {"yaw_deg", 80},
              {"pitch_deg", -10},
              {"x", -4},
              {"height", 2.0},
              {"resolution", {1280, 720}},
              {"fps", 30}}}}},
          {"tracker", {{"sigma_px", 0.4}}},
          {"free", {"cd", "cl"}}};
}

// cm barely seen: sidespin, whose Magnus force is across the flight plane,
// seen by the side camera only through perspective (from 40 m, a long
// lens) and traded against the heading (two_camera_test.cc).
nlohmann::json WeakCmDesign() {
  nlohmann::json d = BallSideDesign();
  d["scenario"]["launch"]["spin"] = {0.0, 0.0, 60.0};
  d["cameras"]["side"]["focal"] = 3000;
  d["cameras"]["side"]["distance"] = 40;
  d["tracker"] = {{"sigma_px", 0.5}};
  d["free"] = {"cd", "cm", "heading_deg"};
  return d;
}

Design DesignOf(const nlohmann::json& j) { return ParseDesign(j, "design.json", ""); }

FitSettings SettingsOf(const Design& d) {
  FitSettings s;
  s.free = d.free;
  return s;
}

int MonteCarloFits() {
  const char* env = std::getenv("AEROFIT_MONTE_CARLO_FITS");
  const int n = env ? std::atoi(env) : 0;
  return n >= 20 ? n : 200;
}

TEST(Plan, PredictedSigmasAreTheFitsOwnOnNoiseFreeData) {
  for (const nlohmann::json& j : {BallSideDesign(), DiscTwoCameraDesign(), WeakCmDesign()}) {
    const Design d = DesignOf(j);
    const FitSettings settings = SettingsOf(d);
    const Observations obs = DesignObservations(d);
    const PlanResult plan = PlanObservations({obs}, settings);
    SCOPED_TRACE(PlanSummary(plan));
    ASSERT_TRUE(plan.identifiable);
    const FitResult fit = FitObservations({NoiseFreeObservations(obs, settings)}, settings);
    SCOPED_TRACE(FitSummary(fit));
    ASSERT_TRUE(fit.converged);
    EXPECT_LT(fit.chi2, 1e-10);  // the noise-free values are the model's
    ASSERT_EQ(fit.parameters.size(), plan.parameters.size());
    for (std::size_t i = 0; i < plan.parameters.size(); ++i) {
      EXPECT_EQ(fit.parameters[i].name, plan.parameters[i].name);
      EXPECT_NEAR(plan.parameters[i].sigma, fit.parameters[i].sigma, 1e-6 * fit.parameters[i].sigma)
          << plan.parameters[i].name;
      EXPECT_NEAR(plan.parameters[i].value, fit.parameters[i].value,
                  1e-6 * std::abs(fit.parameters[i].value) + 1e-12);
    }
    EXPECT_EQ(plan.rank, fit.rank);
    EXPECT_NEAR(plan.condition, fit.condition, 1e-6 * fit.condition);
  }
}

TEST(Plan, CopiesOfTheDesignAreExplicitThrows) {
  // Three throws in the design against the information of three copies of
  // one: with and without a camera prior (which does not repeat).
  for (bool camera_free : {false, true}) {
    nlohmann::json j = BallSideDesign();
    if (camera_free) {
      j["free"] = {"cd", "speed", "camera.focal"};
      j["camera_priors"] = {{"side", {{"focal", {{"sigma", 30}}}}}};
    }
    const PlanResult one = PlanDesign(DesignOf(j));
    j["throws"] = 3;
    const PlanResult three = PlanDesign(DesignOf(j));
    ASSERT_TRUE(one.identifiable && three.identifiable);
    const int cd = ParametersNamed(one, "cd").at(0);
    const int cd3 = ParametersNamed(three, "cd").at(0);
    EXPECT_NEAR(SigmaWithCopies(one, cd, 1), one.parameters[cd].sigma,
                1e-8 * one.parameters[cd].sigma);
    EXPECT_NEAR(SigmaWithCopies(one, cd, 3), three.parameters[cd3].sigma,
                1e-6 * three.parameters[cd3].sigma);
    const double ratio = one.parameters[cd].sigma / three.parameters[cd3].sigma;
    if (!camera_free) {
      EXPECT_NEAR(ratio, std::sqrt(3.0), 1e-6);
    } else {
      // The focal length is shared, its prior is not repeated: not 1/sqrt(n)
      // exactly.
      const std::vector<ThrowsNeeded> t = ThrowsForTarget(one, "cd", 0.001, true);
      ASSERT_EQ(t.size(), 1u);
      EXPECT_FALSE(t[0].exact_scaling);
      EXPECT_LE(t[0].sigma, t[0].target_sigma);
      EXPECT_GT(SigmaWithCopies(one, cd, t[0].copies - 1), t[0].target_sigma);
    }
  }
  // Exact scaling: n = ceil((sigma_1 / target)^2), and n - 1 is too few.
  const PlanResult one = PlanDesign(DesignOf(BallSideDesign()));
  const int cd = ParametersNamed(one, "cd").at(0);
  const double target = one.parameters[cd].sigma / 3.5;
  const std::vector<ThrowsNeeded> t = ThrowsForTarget(one, "surface.cd", target, false);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_TRUE(t[0].exact_scaling);
  EXPECT_EQ(t[0].copies, 13);  // 3.5^2 = 12.25
  EXPECT_EQ(t[0].throws, 13);
  EXPECT_THROW(ThrowsForTarget(one, "cm", 0.02, true), InputError);  // cm is not free
}

TEST(Plan, ADesignThatCannotSeeCmSaysSo) {
  // No spin: the Magnus force is zero whatever cm is.
  nlohmann::json j = BallSideDesign();
  j["scenario"]["launch"]["spin"] = {0.0, 0.0, 0.0};
  j["free"] = {"cd", "cm", "speed"};
  const PlanResult plan = PlanDesign(DesignOf(j));
  EXPECT_FALSE(plan.identifiable);
  ASSERT_EQ(plan.no_effect.size(), 1u);
  EXPECT_EQ(plan.no_effect[0], "surface.cm");
  const std::string summary = PlanSummary(plan);
  EXPECT_NE(summary.find("NOT IDENTIFIABLE"), std::string::npos) << summary;
  EXPECT_NE(summary.find("surface.cm has no effect on any observation"), std::string::npos);
  EXPECT_TRUE(std::isinf(LogDetCoefficientCovariance(plan)));
  // The fit of such a shoot says the same: noisy pixels, cm unidentifiable.
  const Design d = DesignOf(j);
  const FitSettings settings = SettingsOf(d);
  Observations noisy = NoiseFreeObservations(DesignObservations(d), settings);
  std::mt19937 rng(15004);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (PixelObservation& p : noisy.flights.at(0).pixels) {
    p.uv += p.sigma_px * Eigen::Vector2d(gauss(rng), gauss(rng));
  }
  const FitResult fit = FitObservations({noisy}, settings);
  EXPECT_FALSE(fit.identifiable) << FitSummary(fit);
  EXPECT_EQ(fit.no_effect, plan.no_effect);
  // And the weak design is identifiable, with a large relative sigma on cm.
  const PlanResult weak = PlanDesign(DesignOf(WeakCmDesign()));
  ASSERT_TRUE(weak.identifiable);
  const FitParameter& cm = weak.parameters.at(ParametersNamed(weak, "cm").at(0));
  const FitParameter& cd = weak.parameters.at(ParametersNamed(weak, "cd").at(0));
  EXPECT_GT(cm.sigma / cm.value, 5.0 * cd.sigma / cd.value);
}

// The spread of `fits` fits of noisy copies of the design's pixels (the
// tracker's sigma of each frame, Gaussian) against the predicted sigma.
void ExpectSpreadMatchesPlan(const nlohmann::json& j, unsigned seed) {
  const Design d = DesignOf(j);
  const FitSettings settings = SettingsOf(d);
  const Observations obs = NoiseFreeObservations(DesignObservations(d), settings);
  const PlanResult plan = PlanObservations({obs}, settings);
  SCOPED_TRACE(PlanSummary(plan));
  ASSERT_TRUE(plan.identifiable);
  const int n = static_cast<int>(plan.parameters.size());
  std::vector<std::vector<double>> estimates(n);
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const int fits = MonteCarloFits();
  for (int k = 0; k < fits; ++k) {
    Observations noisy = obs;
    for (FlightObservations& f : noisy.flights) {
      for (PixelObservation& p : f.pixels) {
        p.uv += p.sigma_px * Eigen::Vector2d(gauss(rng), gauss(rng));
      }
    }
    const FitResult r = FitObservations({noisy}, settings);
    ASSERT_TRUE(r.converged && r.identifiable) << FitSummary(r);
    for (int i = 0; i < n; ++i) estimates[i].push_back(r.parameters[i].value);
  }
  for (int i = 0; i < n; ++i) {
    double mean = 0.0, var = 0.0;
    for (double e : estimates[i]) mean += e / fits;
    for (double e : estimates[i]) var += (e - mean) * (e - mean) / (fits - 1);
    const double spread = std::sqrt(var), predicted = plan.parameters[i].sigma;
    std::printf("[ plan monte carlo ] %-18s predicted %.4g, spread of %d fits %.4g (ratio %.3f)\n",
                plan.parameters[i].name.c_str(), predicted, fits, spread, spread / predicted);
    // 15% (the standard error of a standard deviation from 200 fits is 5%;
    // fewer fits under the sanitizers widen it as sqrt(200 / fits)).
    EXPECT_NEAR(spread / predicted, 1.0, 0.15 * std::sqrt(std::max(1.0, 200.0 / fits)))
        << plan.parameters[i].name;
  }
}

TEST(PlanMonteCarlo, BallSideView) { ExpectSpreadMatchesPlan(BallSideDesign(), 15001); }
TEST(PlanMonteCarlo, FrisbeeTwoCameras) { ExpectSpreadMatchesPlan(DiscTwoCameraDesign(), 15002); }
TEST(PlanMonteCarlo, WeaklyIdentifiedCm) { ExpectSpreadMatchesPlan(WeakCmDesign(), 15003); }

TEST(TrackerSigma, TheDetectorsModelOnASharpDisc) {
  TrackerModel m;
  m.blob_model = true;
  m.noise = 0.0;  // only the rim and the floor are left: sqrt((0.25 / r)^2 + 0.03^2)
  for (double r : {3.0, 6.0, 12.0}) {
    const double s = BlobCentroidSigma(m, r, r, Eigen::Vector2d::Zero());
    EXPECT_NEAR(s, std::hypot(0.25 / r, 0.03), 0.03 * s) << r;
  }
  // Noise: larger for a smaller ball, and grows with a blur streak's
  // longer rim.
  m.noise = 2.0;
  m.contrast = 60.0;
  const double small = BlobCentroidSigma(m, 4, 4, Eigen::Vector2d::Zero());
  const double large = BlobCentroidSigma(m, 12, 12, Eigen::Vector2d::Zero());
  const double blurred = BlobCentroidSigma(m, 4, 4, Eigen::Vector2d(20, 0));
  EXPECT_GT(small, large);
  EXPECT_GT(blurred, small);
  // A large image is computed on a smaller copy (the noise term tends to a
  // constant): the answer barely moves across the switch, and it is quick.
  const double below = BlobCentroidSigma(m, 90, 90, Eigen::Vector2d::Zero());
  const double above = BlobCentroidSigma(m, 110, 110, Eigen::Vector2d::Zero());
  EXPECT_NEAR(above, below, 0.05 * below);
  EXPECT_GT(BlobCentroidSigma(m, 400, 80, Eigen::Vector2d(5000, 300)), 0.0);
  TrackerModel given;
  given.sigma_px = 0.7;
  EXPECT_EQ(BlobCentroidSigma(given, 4, 4, Eigen::Vector2d(3, 0)), 0.7);
}

TEST(Design, BadDesignsNameTheKey) {
  auto message = [](const nlohmann::json& j) -> std::string {
    try {
      DesignObservations(DesignOf(j));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  nlohmann::json j = BallSideDesign();
  j["cameras"]["side"]["fps"] = 0;
  EXPECT_NE(message(j).find("cameras.side.fps"), std::string::npos) << message(j);
  j = BallSideDesign();
  j["cameras"]["side"]["yaw_deg"] = 180;  // looking away
  EXPECT_NE(message(j).find("no camera sees the flight"), std::string::npos) << message(j);
  EXPECT_NE(message(j).find("'cameras'"), std::string::npos) << message(j);
  j = BallSideDesign();
  j["cameras"] = nlohmann::json::object();
  EXPECT_NE(message(j).find("cameras"), std::string::npos) << message(j);
  j = BallSideDesign();
  j["launches"] = {{"speed", {18, 22}}, {"count", 3}, {"speeed", 1}};
  EXPECT_NE(message(j).find("launches.speeed"), std::string::npos) << message(j);
  EXPECT_THROW(ParseDesignSweep("fps=30:20"), InputError);
  EXPECT_THROW(ParseDesignSweep("fps="), InputError);
  EXPECT_THROW(ParseDesignSweep("fps=15:120:0"), InputError);
  EXPECT_THROW(ParseDesignSweep("zoom=1:2"), InputError);
  EXPECT_EQ(ParseDesignSweep("fps=15:120:20").values.size(), 20u);
  EXPECT_EQ(ParseDesignSweep("cameras=1,2").values, (std::vector<double>{1, 2}));
  EXPECT_THROW(SweptDesign(DesignOf(BallSideDesign()), "cameras", 2), InputError);
  // Unknown --free names are the fit's own error.
  Design d = DesignOf(BallSideDesign());
  EXPECT_THROW(PlanDesign(d, {"cdd"}), InputError);
}

TEST(Design, LaunchRangesAndThrowsMakeFlights) {
  nlohmann::json j = BallSideDesign();
  j["launches"] = {{"speed", {18, 22}}, {"pitch_deg", {10, 14}}, {"count", 5}};
  j["throws"] = 2;
  const Observations obs = DesignObservations(DesignOf(j));
  ASSERT_EQ(obs.flights.size(), 10u);
  EXPECT_DOUBLE_EQ(obs.flights[0].scenario.launch.speed, 18.0);
  EXPECT_DOUBLE_EQ(obs.flights[1].scenario.launch.speed, 18.0);  // the second throw
  EXPECT_DOUBLE_EQ(obs.flights[8].scenario.launch.speed, 22.0);
  for (const FlightObservations& f : obs.flights) {
    EXPECT_GE(f.scenario.launch.pitch, 10.0 * fittest::kDeg - 1e-12);
    EXPECT_LE(f.scenario.launch.pitch, 14.0 * fittest::kDeg + 1e-12);
    EXPECT_FALSE(f.pixels.empty());
  }
  // A sweep of the frame rate: more frames, smaller sigma.
  const Design d = DesignOf(BallSideDesign());
  const PlanResult slow = PlanDesign(SweptDesign(d, "fps", 15));
  const PlanResult fast = PlanDesign(SweptDesign(d, "fps", 120));
  EXPECT_GT(slow.parameters[0].sigma, 2.0 * fast.parameters[0].sigma);
}

}  // namespace
}  // namespace aerofit
