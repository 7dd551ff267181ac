#include "aerofit/fit/robust_reweighting.h"

#include <cmath>
#include <cstdio>

#include "aerofit/fit/fit_problem.h"
#include "report_format.h"

namespace aerofit {

using report::Fmt;

const char* RobustLossName(RobustLoss loss) {
  switch (loss) {
    case RobustLoss::kNone:
      return "none";
    case RobustLoss::kHuber:
      return "huber";
    case RobustLoss::kCauchy:
      return "cauchy";
  }
  return "?";
}

bool ParseRobustLoss(const std::string& name, RobustLoss* loss) {
  for (RobustLoss l : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy}) {
    if (name == RobustLossName(l)) {
      *loss = l;
      return true;
    }
  }
  return false;
}

double ReweightObservations(FitProblem* problem, RobustLoss loss, double scale) {
  const std::vector<std::vector<double>> residuals = problem->NormalisedResiduals();
  double change = 0.0;
  for (std::size_t b = 0; b < residuals.size(); ++b) {
    const ResidualBlock& r = problem->residual_blocks()[b];
    if (!r.weights) continue;
    const std::size_t nobs = r.weights->weight.size();
    std::vector<double> s2(nobs, 0.0);
    std::vector<int> count(nobs, 0);
    for (int j = 0; j < r.num_residuals(); ++j) {
      s2[r.observation_of[j]] += residuals[b][j] * residuals[b][j];
      ++count[r.observation_of[j]];
    }
    for (std::size_t o = 0; o < nobs; ++o) {
      const double z = std::sqrt(s2[o] / count[o]);
      const double w = loss == RobustLoss::kHuber    ? (z <= scale ? 1.0 : scale / z)
                       : loss == RobustLoss::kCauchy ? 1.0 / (1.0 + (z / scale) * (z / scale))
                                                     : 1.0;
      const double new_weight = std::sqrt(w);
      change = std::max(change, std::abs(new_weight - r.weights->weight[o]));
      r.weights->weight[o] = new_weight;
    }
  }
  return change;
}

std::vector<std::string> DownweightedObservations(const FitProblem& problem) {
  std::vector<std::string> out;
  for (const ResidualBlock& r : problem.residual_blocks()) {
    if (r.kind == ObservationKind::kPrior || !r.weights) continue;
    const FlightObservations& f = *problem.flights()[r.flight].observations;
    for (std::size_t o = 0; o < r.weights->weight.size(); ++o) {
      const double w = r.weights->weight[o];
      if (w >= 0.999) continue;
      const int j = r.source[o];
      const std::string what =
          r.kind == ObservationKind::kEndpoints
              ? std::string("endpoint ") + EndpointQuantityName(f.endpoints[j].quantity)
          : r.kind == ObservationKind::kPoints ? "point at t = " + Fmt(f.points[j].t)
          : r.kind == ObservationKind::kStatic ? "static row " + f.statics[j].key
                                               : "pixel at t = " + Fmt(f.pixels[j].t);
      out.push_back(f.name + ": " + what + " (weight " + Fmt(w * w, 3) + ")");
    }
  }
  return out;
}

}  // namespace aerofit
