// EndpointResidual: the endpoints of one flight (paper Tables 1-4).
//
// Measurement model: one simulation of the flight to its event gives
// q = x_end, y_end, t_end at the event, or y_at_plane: y where the flight
// crosses its event's plane x = X;
//   residual_k = w_k (q_k(coef, launch) - value_k) / sigma_k.
// A y_at_plane observation also says the flight reached the plane, so it
// adds a second residual, the shortfall (X - x_ground)/sigma when the ball
// lands first (0 when it reaches X), and then uses y at the ground: both
// residuals are continuous where "reached" switches.
// Parameter blocks: coefficients [cd, cl, cm] (or [CL0 ... CNr]), launch [kLaunchBlockSize]
// (launch_parameters.h).
#ifndef AEROFIT_FIT_ENDPOINT_RESIDUAL_H_
#define AEROFIT_FIT_ENDPOINT_RESIDUAL_H_

#include <ceres/ceres.h>

#include <memory>
#include <vector>

#include "aerofit/fit/differentiation.h"
#include "aerofit/fit/flight_instances.h"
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
      num_residuals_ += e.residual_count();
      if (e.quantity == EndpointQuantity::kYAtPlane) options_.event.stop_at_ground = true;
    }
  }

  template <typename T>
  bool operator()(const T* coef, const T* launch, T* residuals) const {
    if (counter_) counter_->Count<T>();
    const FlightResult<T> r =
        SimulateWithBlocks<T>(*scenario_, magnus_law_, coef, launch, options_, {});
    if (r.end.kind == EndKind::kTimeLimit) return false;
    int out = 0;
    for (std::size_t k = 0; k < endpoints_.size(); ++k) {
      const EndpointObservation& e = endpoints_[k];
      const T q = e.quantity == EndpointQuantity::kXEnd   ? r.end.state.p_W[0]
                  : e.quantity == EndpointQuantity::kTEnd ? r.end.state.t
                                                          : r.end.state.p_W[1];
      const double w = weights_ ? weights_->weight[k] : 1.0;
      residuals[out++] = T(w / e.sigma) * (q - T(e.value));
      if (e.quantity == EndpointQuantity::kYAtPlane) {
        residuals[out++] = r.end.reached
                               ? T(0)
                               : T(w / e.sigma) * (T(options_.event.plane_x) - r.end.state.p_W[0]);
      }
    }
    return true;
  }

  // Residuals per observation k: 1, or 2 for y_at_plane.
  int num_residuals() const { return num_residuals_; }

  static ceres::CostFunction* Create(
      const Scenario* scenario, MagnusLaw magnus_law, std::vector<EndpointObservation> endpoints,
      std::shared_ptr<ResidualWeights> weights, std::shared_ptr<SimulationCounter> counter,
      Differentiation differentiation = Differentiation::kAutomatic) {
    auto* f = new EndpointResidual(scenario, magnus_law, std::move(endpoints), std::move(weights),
                                   std::move(counter));
    if (CoefficientBlockSizeOf(*scenario) == kLumpedBlockSize) {
      return MakeCostFunction<EndpointResidual, kLumpedBlockSize, kLaunchBlockSize>(
          f, f->num_residuals(), differentiation);
    }
    return MakeCostFunction<EndpointResidual, kCoefficientBlockSize, kLaunchBlockSize>(
        f, f->num_residuals(), differentiation);
  }

 private:
  const Scenario* scenario_;
  MagnusLaw magnus_law_;
  std::vector<EndpointObservation> endpoints_;
  std::shared_ptr<ResidualWeights> weights_;
  std::shared_ptr<SimulationCounter> counter_;
  FlightOptions options_;
  int num_residuals_ = 0;
};

}  // namespace aerofit

#endif  // AEROFIT_FIT_ENDPOINT_RESIDUAL_H_
