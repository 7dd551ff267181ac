// EndpointResidual: the endpoints of one flight (paper Tables 1-4).
//
// Measurement model: one simulation of the flight to its event gives
// q = x_end, y_end, t_end, or y_at_plane (y where the flight crosses the
// event's plane x = X; the flight is continued below the ground for this so
// that the residual stays smooth when the ball would land short);
//   residual_k = w_k (q_k(coef, launch) - value_k) / sigma_k.
// Parameter blocks: coefficients [cd, cl, cm], launch [11] (launch_parameters.h).
#ifndef AEROFIT_FIT_ENDPOINT_RESIDUAL_H_
#define AEROFIT_FIT_ENDPOINT_RESIDUAL_H_

#include <ceres/ceres.h>

#include <memory>
#include <vector>

#include "aerofit/fit/launch_parameters.h"
#include "aerofit/fit/observations.h"
#include "aerofit/fit/residual_weights.h"

namespace aerofit {

class EndpointResidual {
 public:
  EndpointResidual(const Scenario* scenario, MagnusLaw magnus_law,
                   std::vector<EndpointObservation> endpoints,
                   std::shared_ptr<ResidualWeights> weights,
                   std::shared_ptr<SimulationCounter> counter)
      : scenario_(scenario),
        magnus_law_(magnus_law),
        endpoints_(std::move(endpoints)),
        weights_(std::move(weights)),
        counter_(std::move(counter)) {
    options_ = scenario_->options;
    for (const EndpointObservation& e : endpoints_) {
      if (e.quantity == "y_at_plane") options_.event.stop_at_ground = false;
    }
  }

  template <typename T>
  bool operator()(const T* coef, const T* launch, T* residuals) const {
    if (counter_) ++counter_->simulations;
    const FlightResult<T> r = SimulateWithBlocks<T>(
        *scenario_, magnus_law_, coef, launch, options_, {});
    if (r.end.kind == "time_limit") return false;
    for (std::size_t k = 0; k < endpoints_.size(); ++k) {
      const EndpointObservation& e = endpoints_[k];
      T q;
      if (e.quantity == "x_end") {
        q = r.end.state.p_W[0];
      } else if (e.quantity == "y_end" || e.quantity == "y_at_plane") {
        q = r.end.state.p_W[1];
      } else {
        q = r.end.state.t;
      }
      const double w = weights_ ? weights_->weight[k] : 1.0;
      residuals[k] = T(w / e.sigma) * (q - T(e.value));
    }
    return true;
  }

  int num_residuals() const { return static_cast<int>(endpoints_.size()); }

  static ceres::CostFunction* Create(const Scenario* scenario,
                                     MagnusLaw magnus_law,
                                     std::vector<EndpointObservation> endpoints,
                                     std::shared_ptr<ResidualWeights> weights,
                                     std::shared_ptr<SimulationCounter> counter) {
    auto* f = new EndpointResidual(scenario, magnus_law, std::move(endpoints),
                                   std::move(weights), std::move(counter));
    return new ceres::AutoDiffCostFunction<EndpointResidual, ceres::DYNAMIC,
                                           kCoefficientBlockSize,
                                           kLaunchBlockSize>(f, f->num_residuals());
  }

 private:
  const Scenario* scenario_;
  MagnusLaw magnus_law_;
  std::vector<EndpointObservation> endpoints_;
  std::shared_ptr<ResidualWeights> weights_;
  std::shared_ptr<SimulationCounter> counter_;
  FlightOptions options_;
};

}  // namespace aerofit

#endif  // AEROFIT_FIT_ENDPOINT_RESIDUAL_H_
