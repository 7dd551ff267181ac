// The flight of a fit sampled at measurement times, shared by the world-point
// and pixel residuals: flight time = measurement time - t0 (t0 in the launch
// block, so a video's time offset can be fitted), event `none`, run to just
// after the last time. Before the launch (t < t0) the state is extrapolated
// ballistically-free as p0 + v0 (t - t0).
#ifndef AEROFIT_FIT_SAMPLED_FLIGHT_H_
#define AEROFIT_FIT_SAMPLED_FLIGHT_H_

#include <algorithm>
#include <vector>

#include "aerofit/fit/flight_instances.h"
#include "aerofit/fit/launch_parameters.h"

namespace aerofit {

template <typename T>
bool SampledPositions(const Scenario& scenario, MagnusLaw magnus_law, const T* coef,
                      const T* launch, const std::vector<double>& times,
                      std::vector<Vec3<T>>* positions) {
  std::vector<T> flight_times;
  flight_times.reserve(times.size());
  double t_max = 0.0;
  for (double t : times) {
    flight_times.push_back(T(t) - launch[kT0]);
    t_max = std::max(t_max, ValueOf(flight_times.back()));
  }
  FlightOptions options = scenario.options;
  options.event.kind = EventKind::kNone;
  options.max_time = t_max + 1e-3;
  const FlightResult<T> r =
      SimulateWithBlocks<T>(scenario, magnus_law, coef, launch, options, flight_times);
  positions->resize(times.size());
  for (std::size_t k = 0; k < times.size(); ++k) {
    const FlightSample<T>& s = r.samples[k];
    if (!s.valid) return false;
    if (ValueOf(flight_times[k]) < 0.0) {
      // Before the launch: p0 + v0 t (SimulateFlight clamps to the launch).
      (*positions)[k] = s.p_W + s.v_W * flight_times[k];
    } else {
      (*positions)[k] = s.p_W;
    }
  }
  return true;
}

}  // namespace aerofit

#endif  // AEROFIT_FIT_SAMPLED_FLIGHT_H_
