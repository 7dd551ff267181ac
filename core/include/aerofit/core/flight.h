// A whole flight: launch, integration, events and samples (MODEL.md 6-8),
// generic over T so that a fit can carry derivatives through it.
#ifndef AEROFIT_CORE_FLIGHT_H_
#define AEROFIT_CORE_FLIGHT_H_

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "aerofit/core/dormand_prince8.h"
#include "aerofit/core/error.h"
#include "aerofit/core/integrator.h"
#include "aerofit/core/launch.h"
#include "aerofit/core/rigid_body.h"
#include "aerofit/core/wrench.h"

namespace aerofit {

enum class EventKind { kGround, kPlaneX, kNone };

struct EventSpec {
  EventKind kind = EventKind::kGround;
  double plane_x = 0.0;        // X of the plane_x event [m]
  bool stop_at_ground = true;  // plane_x: stop if the ground comes first
};

struct FlightOptions {
  EventSpec event;
  double max_time = 30.0;  // s
  IntegratorOptions integrator;
};

// A state in the toolkit's output convention: angular velocity in W (w_W).
template <typename T>
struct FlightSample {
  T t = T(0);
  Vec3<T> p_W = Vec3<T>::Zero(), v_W = Vec3<T>::Zero(), w_W = Vec3<T>::Zero();
  Quat<T> q_WB = Quat<T>(T(1), T(0), T(0), T(0));
  bool valid = false;  // false for a requested time after the flight ended
};

// How a flight ended: at its event (the ground, or the plane x = X), or at
// the time limit without one.
enum class EndKind { kGround, kPlaneX, kTimeLimit };

// "ground", "plane_x", "time_limit" (the flight file's event.kind).
inline const char* EndKindName(EndKind kind) {
  switch (kind) {
    case EndKind::kGround:
      return "ground";
    case EndKind::kPlaneX:
      return "plane_x";
    case EndKind::kTimeLimit:
      return "time_limit";
  }
  return "?";
}

template <typename T>
struct FlightEnd {
  EndKind kind = EndKind::kTimeLimit;
  // plane_x: whether the plane was reached before the ground.
  bool reached = false;
  FlightSample<T> state;
};

struct IntegrationStats {
  int steps = 0;
  int rejected = 0;
  int evaluations = 0;  // derivative (wrench) evaluations
  int forced = 0;       // steps accepted at min_step despite the error test
};

template <typename T>
struct FlightResult {
  FlightEnd<T> end;
  std::vector<FlightSample<T>> samples;  // in the order the times were given
  IntegrationStats stats;
};

namespace internal {

template <typename T>
FlightSample<T> SampleOf(const StateVector<T>& y, const T& t) {
  const RigidBodyState<T> s = RigidBodyState<T>::FromVector(y);
  FlightSample<T> out;
  out.t = t;
  out.p_W = s.p_W;
  out.v_W = s.v_W;
  using std::sqrt;
  out.q_WB = s.q_WB / sqrt(s.q_WB.dot(s.q_WB));
  out.w_W = RotationOf(out.q_WB) * s.w_B;
  out.valid = true;
  return out;
}

// Finds theta in [0, 1] where the dense-output component i crosses `level`,
// knowing g(0) and g(1) bracket it (Illinois false position).
template <typename Stepper>
double FindCrossing(const Stepper& stepper, int i, double level) {
  double a = 0.0, b = 1.0;
  double ga = stepper.DenseComponent(i, a) - level;
  double gb = stepper.DenseComponent(i, b) - level;
  if (ga == 0.0) return 0.0;
  if (gb == 0.0) return 1.0;
  int side = 0;
  double c = 0.0;
  for (int it = 0; it < 200; ++it) {
    c = (a * gb - b * ga) / (gb - ga);
    const double gc = stepper.DenseComponent(i, c) - level;
    if (std::abs(gc) < 1e-13 || (b - a) < 1e-15) break;
    if ((gc > 0) == (gb > 0)) {
      b = c;
      gb = gc;
      if (side == -1) ga *= 0.5;
      side = -1;
    } else {
      a = c;
      ga = gc;
      if (side == +1) gb *= 0.5;
      side = +1;
    }
  }
  return c;
}

// The event state with derivatives: from the double root theta*, one Newton
// step in T, t_e = t* - g(t*)/g'(t*), gives d t_e/dp = -(dg/dp)/(dg/dt), then
// the state is evaluated at t_e (MODEL.md section 8).
template <typename T, typename Stepper>
FlightSample<T> RefineEvent(const Stepper& stepper, double t0, int i, int i_rate, double level) {
  const double h = stepper.h();
  const double theta = FindCrossing(stepper, i, level);
  const StateVector<T> y_star = stepper.DenseOutput(theta);
  const T g = y_star[i] - T(level);
  const T g_dot = y_star[i_rate];
  T t_e = T(t0 + theta * h);
  if (ValueOf(g_dot) != 0.0) t_e = t_e - g / g_dot;
  const T th = (t_e - T(t0)) / T(h);
  return SampleOf<T>(stepper.DenseOutput(th), t_e);
}

}  // namespace internal

namespace internal {

// The integration loop for one stepper type (DormandPrince5 or
// DormandPrince853).
template <typename T, typename Stepper>
FlightResult<T> Fly(const FlightModel<T>& model, const LaunchConditions<T>& launch,
                    const FlightOptions& options, const std::vector<T>& sample_times) {
  using Vector = StateVector<T>;
  FlightResult<T> result;
  result.samples.resize(sample_times.size());
  std::vector<int> order(sample_times.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return ValueOf(sample_times[a]) < ValueOf(sample_times[b]); });
  std::size_t next_sample = 0;

  auto f = [&](const Vector& y) {
    ++result.stats.evaluations;
    return StateDerivative(model, y);
  };
  Vector y = InitialState(launch).ToVector();
  Vector fy = f(y);

  // Absolute tolerances: lengths in m, speeds in m/s, spin in rad/s.
  const IntegratorOptions& io = options.integrator;
  Eigen::Matrix<double, kStateSize, 1> atol;
  atol.segment<3>(0).setConstant(io.tolerance * io.position_scale);
  atol.segment<3>(3).setConstant(io.tolerance * io.velocity_scale);
  atol.segment<4>(6).setConstant(io.tolerance * io.orientation_scale);
  atol.segment<3>(10).setConstant(io.tolerance * io.angular_velocity_scale);
  const double rtol = options.integrator.rtol;

  const EventSpec& ev = options.event;
  const bool watch_ground =
      ev.kind == EventKind::kGround || (ev.kind == EventKind::kPlaneX && ev.stop_at_ground);
  const bool watch_plane = ev.kind == EventKind::kPlaneX;
  const double max_time = options.max_time;
  const bool fixed = options.integrator.fixed_step > 0.0;

  // Samples at t = 0 (or before: clamp to the launch).
  while (next_sample < order.size() && ValueOf(sample_times[order[next_sample]]) <= 0.0) {
    const int k = order[next_sample++];
    result.samples[k] = internal::SampleOf<T>(y, sample_times[k]);
  }

  double t = 0.0;
  double h = fixed ? options.integrator.fixed_step
                   : std::min(options.integrator.initial_step, options.integrator.max_step);
  Stepper stepper;
  bool ended = false;
  while (!ended) {
    if (result.stats.steps + result.stats.rejected >= options.integrator.max_steps) {
      throw WorkError("integration took more than " + std::to_string(options.integrator.max_steps) +
                      " steps (t = " + std::to_string(t) + " s)");
    }
    const bool last = t + h >= max_time * (1 - 1e-14);
    const double h_try = last ? max_time - t : h;
    stepper.Step(f, y, fy, h_try);
    double h_next = h;
    if (!fixed) {
      const double err = stepper.ErrorNorm(atol, rtol);
      if (!std::isfinite(err)) {
        throw WorkError("integration produced a non-finite state at t = " + std::to_string(t) +
                        " s");
      }
      h_next = std::min(Stepper::NextStepSize(h_try, err), options.integrator.max_step);
      if (err > 1.0 && h_try > io.min_step) {
        ++result.stats.rejected;
        h = std::max(h_next, io.min_step);
        continue;
      }
      if (err > 1.0) ++result.stats.forced;
    }
    ++result.stats.steps;
    stepper.Accept(f);
    const double t1 = t + h_try;

    // Events inside [t, t1] (seen at the step's ends, then located on the
    // dense output): whichever comes first.
    double theta_event = 2.0;
    int event_index = -1;  // 0: ground, 1: plane
    const double z0 = ValueOf(y[2]), z1 = ValueOf(stepper.y1()[2]);
    if (watch_ground && z0 >= 0.0 && z1 < 0.0) {
      stepper.PrepareDenseOutput(f);
      theta_event = internal::FindCrossing(stepper, 2, 0.0);
      event_index = 0;
    }
    if (watch_plane) {
      const double x0 = ValueOf(y[0]) - ev.plane_x;
      const double x1 = ValueOf(stepper.y1()[0]) - ev.plane_x;
      if ((x0 < 0.0 && x1 >= 0.0) || (x0 > 0.0 && x1 <= 0.0)) {
        stepper.PrepareDenseOutput(f);
        const double th = internal::FindCrossing(stepper, 0, ev.plane_x);
        if (th < theta_event) {
          theta_event = th;
          event_index = 1;
        }
      }
    }
    const double t_end = event_index >= 0 ? t + theta_event * h_try : t1;

    // Samples inside the step, before any event (the dense output only for
    // a step that has one).
    while (next_sample < order.size()) {
      const int k = order[next_sample];
      const double ts = ValueOf(sample_times[k]);
      if (ts > t_end) break;
      stepper.PrepareDenseOutput(f);
      const T th = (sample_times[k] - T(t)) / T(h_try);
      result.samples[k] = internal::SampleOf<T>(stepper.DenseOutput(th), sample_times[k]);
      ++next_sample;
    }

    if (event_index >= 0) {
      const int i = event_index == 0 ? 2 : 0;
      const int i_rate = event_index == 0 ? 5 : 3;
      const double level = event_index == 0 ? 0.0 : ev.plane_x;
      result.end.state = internal::RefineEvent<T>(stepper, t, i, i_rate, level);
      if (event_index == 0) {
        result.end.kind = ev.kind == EventKind::kPlaneX ? EndKind::kPlaneX : EndKind::kGround;
        result.end.reached = ev.kind == EventKind::kGround;
      } else {
        result.end.kind = EndKind::kPlaneX;
        result.end.reached = true;
      }
      ended = true;
      break;
    }

    y = stepper.y1();
    // Renormalise the quaternion after every step (MODEL.md section 6).
    {
      using std::sqrt;
      const T qn = sqrt(y.template segment<4>(6).squaredNorm());
      y.template segment<4>(6) /= qn;
    }
    fy = stepper.f1();
    t = t1;
    h = fixed ? options.integrator.fixed_step : std::max(h_next, io.min_step);
    if (last) {
      result.end.kind = EndKind::kTimeLimit;
      result.end.reached = false;
      result.end.state = internal::SampleOf<T>(y, T(t));
      ended = true;
    }
  }
  return result;
}

}  // namespace internal

// Simulates one flight. `sample_times` may be unsorted and may carry
// derivatives (a video time offset); samples after the end of the flight
// come back with valid = false.
template <typename T>
FlightResult<T> SimulateFlight(const FlightModel<T>& model, const LaunchConditions<T>& launch,
                               const FlightOptions& options,
                               const std::vector<T>& sample_times = {}) {
  using Vector = StateVector<T>;
  if (options.integrator.method == IntegratorMethod::kDormandPrince5) {
    return internal::Fly<T, DormandPrince5<Vector>>(model, launch, options, sample_times);
  }
  return internal::Fly<T, DormandPrince853<Vector>>(model, launch, options, sample_times);
}

// The double flight is compiled once, in the library (flight.cc), not in
// every file that simulates: a file calls that copy (the same code, built
// with the same options). The fit library does the same for its Jets
// (aerofit/fit/flight_instances.h).
extern template FlightResult<double> SimulateFlight<double>(const FlightModel<double>&,
                                                            const LaunchConditions<double>&,
                                                            const FlightOptions&,
                                                            const std::vector<double>&);

}  // namespace aerofit

#endif  // AEROFIT_CORE_FLIGHT_H_
