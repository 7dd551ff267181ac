// Helpers shared by the fit tests: cheap bodies, synthetic observations made
// by the simulator (not by the fit library), and look-ups in a FitResult.
#ifndef AEROFIT_TESTS_FIT_FIT_TEST_UTIL_H_
#define AEROFIT_TESTS_FIT_FIT_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "aerofit/camera/camera_model.h"
#include "aerofit/core/flight.h"
#include "aerofit/core/scenario.h"
#include "aerofit/fit/fit.h"
#include "aerofit/fit/observations.h"

namespace aerofit::fittest {

constexpr double kDeg = std::numbers::pi / 180.0;

inline Scenario ScenarioOf(const nlohmann::json& j) {
  return ParseScenario(j, "test.json", "", "");
}

// A tennis-like ball on a cheap mesh (96 surface patches), spin in the world
// frame. `cm` is the Magnus coefficient of `law` ("paper" or "linear").
inline nlohmann::json BallJson(const std::string& law = "paper", double cm = 0.02) {
  return {{"format", "aerofit.scenario/1"},
          {"name", "ball"},
          {"body",
           {{"kind", "sphere"}, {"radius", 0.033}, {"mass", 0.057}, {"n_lat", 8}, {"n_lon", 12}}},
          {"coefficients", {{"cd", 0.1}, {"cm", cm}, {"magnus_law", law}}},
          {"launch",
           {{"speed", 20.0},
            {"pitch_deg", 12.0},
            {"heading_deg", 4.0},
            {"height", 1.0},
            {"spin", {0.0, -60.0, 20.0}},
            {"spin_frame", "world"}}}};
}

// A frisbee on a cheap mesh (6 rings x 12 sectors = 72 prism cells).
inline nlohmann::json DiscJson(double spin_z = 108.0) {
  return {{"format", "aerofit.scenario/1"},
          {"name", "disc"},
          {"body",
           {{"kind", "disc"},
            {"radius", 0.13},
            {"thickness", 0.025},
            {"mass", 0.038},
            {"rings", 6},
            {"sectors", 12}}},
          {"coefficients", {{"cd", 0.03}, {"cl", 0.085}, {"cm", 0.05}}},
          {"launch",
           {{"speed", 9.0},
            {"pitch_deg", 11.0},
            {"height", 1.0},
            {"spin", {0.0, 0.0, spin_z}},
            {"spin_frame", "body"}}}};
}

// Positions of the true flight at measurement times `times` (flight time
// t - t0), straight from SimulateFlight, plus Gaussian noise of `noise` m per
// coordinate when rng is given; the observations carry sigma `sigma`.
inline std::vector<PointObservation> PointsOf(const Scenario& truth,
                                              const std::vector<double>& times, double sigma,
                                              double t0 = 0.0, std::mt19937* rng = nullptr,
                                              double noise = 0.0) {
  FlightOptions options = truth.options;
  options.event.kind = EventKind::kNone;
  std::vector<double> flight_times;
  for (double t : times) flight_times.push_back(t - t0);
  options.max_time = flight_times.back() + 1e-3;
  const FlightResult<double> r = SimulateFlight(truth.Model(), truth.launch, options, flight_times);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<PointObservation> points;
  for (std::size_t k = 0; k < times.size(); ++k) {
    EXPECT_TRUE(r.samples[k].valid);
    PointObservation p;
    p.t = times[k];
    p.position = r.samples[k].p_W;
    if (rng) {
      for (int i = 0; i < 3; ++i) p.position[i] += noise * gauss(*rng);
    }
    p.sigma = sigma;
    points.push_back(p);
  }
  return points;
}

// Times t_first, t_first + 1/rate, ... (n of them).
inline std::vector<double> FrameTimes(int n, double rate_hz, double t_first = 0.0) {
  std::vector<double> t;
  for (int k = 0; k < n; ++k) t.push_back(t_first + k / rate_hz);
  return t;
}

inline EndpointObservation Endpoint(const std::string& quantity, double value, double sigma) {
  EndpointObservation e;
  if (!ParseEndpointQuantity(quantity, &e.quantity)) throw std::invalid_argument(quantity);
  e.value = value;
  e.sigma = sigma;
  e.key = "endpoints." + quantity;
  return e;
}

inline FlightObservations FlightOf(const std::string& name, const Scenario& start,
                                   std::vector<std::string> free_launch) {
  FlightObservations f;
  f.name = name;
  f.object = name;
  f.scenario = start;
  f.scenario.name = name;
  f.free_launch = std::move(free_launch);
  f.source = "in-memory test: " + name;
  return f;
}

inline Observations ObservationsOf(std::vector<FlightObservations> flights,
                                   std::vector<CameraModel> cameras = {}) {
  Observations o;
  o.file = "in-memory.json";
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    o.camera_index[cameras[i].name] = static_cast<int>(i);
  }
  o.cameras = std::move(cameras);
  o.flights = std::move(flights);
  return o;
}

// The free parameter called `name` ("surface.cd", "ball.speed"); fails the
// test when absent.
inline const FitParameter* ParameterOf(const FitResult& r, const std::string& name) {
  for (const FitParameter& p : r.parameters) {
    if (p.name == name) return &p;
  }
  ADD_FAILURE() << "no free parameter " << name;
  return nullptr;
}

// A tennis-like ball under the linear Magnus law (so that |w| and its axis
// both move the flight), spinning mostly across its flight.
inline Scenario SpinningBall(const Eigen::Vector3d& spin, double speed, double pitch_deg,
                             double heading_deg) {
  Scenario s = ScenarioOf(BallJson("linear", 0.2));
  s.launch.speed = speed;
  s.launch.pitch = pitch_deg * kDeg;
  s.launch.heading = heading_deg * kDeg;
  s.launch.spin = spin;
  return s;
}

inline double RelativeError(double estimate, double truth) {
  return std::abs(estimate - truth) / std::abs(truth);
}

}  // namespace aerofit::fittest

#endif  // AEROFIT_TESTS_FIT_FIT_TEST_UTIL_H_
