// Per-observation weights shared between a fit and its residual functors:
// 1 by default, lowered by the robust (Huber, Cauchy) reweighting of
// fit_problem.cc, and a counter of simulations for reports and benchmarks.
#ifndef AEROFIT_FIT_RESIDUAL_WEIGHTS_H_
#define AEROFIT_FIT_RESIDUAL_WEIGHTS_H_

#include <atomic>
#include <memory>
#include <type_traits>
#include <vector>

namespace aerofit {

struct ResidualWeights {
  std::vector<double> weight;  // one per observation of the functor
  explicit ResidualWeights(std::size_t n) : weight(n, 1.0) {}
};

struct SimulationCounter {
  std::atomic<long> simulations{0};
  std::atomic<long> with_derivatives{0};  // of those, with Jets
  template <typename T>
  void Count() {
    ++simulations;
    if constexpr (!std::is_same_v<T, double>) ++with_derivatives;
  }
};

}  // namespace aerofit

#endif  // AEROFIT_FIT_RESIDUAL_WEIGHTS_H_
