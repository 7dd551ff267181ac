#include "aerofit/fit/static_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>

namespace aerofit {
namespace {

std::string FmtZeroed(double v, int digits = 4) {
  if (std::abs(v) < 1e-12) v = 0.0;  // a sum of cancelling terms: no "-2e-17"
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

// "alpha_deg -10 to -2" or "alpha_deg 4".
std::string RangeText(const std::string& variable, double a, double b) {
  return variable + " " + FmtZeroed(a) + (a == b ? "" : " to " + FmtZeroed(b));
}

// The findings of one curve, its rows sorted along the variable.
void Describe(std::vector<const StaticFitResidual*> rows, StaticCurveFit& c) {
  std::sort(rows.begin(), rows.end(),
            [](const StaticFitResidual* a, const StaticFitResidual* b) { return a->x < b->x; });
  double sum2 = 0.0, unmoved_chi2 = 0.0;
  double unmoved_low = HUGE_VAL, unmoved_high = -HUGE_VAL;
  for (const StaticFitResidual* r : rows) {
    c.chi2 += r->z * r->z;
    sum2 += (r->model - r->value) * (r->model - r->value);
    if (std::abs(r->z) > 3.0) ++c.beyond_3_sigma;
    if (!r->moved) {
      ++c.out_of_reach;
      unmoved_chi2 += r->z * r->z;
      unmoved_low = std::min(unmoved_low, r->model);
      unmoved_high = std::max(unmoved_high, r->model);
    }
  }
  c.rows = static_cast<int>(rows.size());
  c.rms = std::sqrt(sum2 / std::max(1, c.rows));
  const std::string what =
      c.quantity + (c.table.empty() ? "" : " (" + c.table + ")") + " against " + c.variable;
  c.findings.push_back(what + ": chi2 " + FmtZeroed(c.chi2) + " over " + std::to_string(c.rows) +
                       " rows, rms(model - table) " + FmtZeroed(c.rms, 3));
  if (c.out_of_reach > 0) {
    c.findings.push_back(what + ": no free coefficient moves the element model's " + c.quantity +
                         " at " + std::to_string(c.out_of_reach) + " of " + std::to_string(c.rows) +
                         " rows (it is " +
                         (FmtZeroed(unmoved_low, 3) == FmtZeroed(unmoved_high, 3)
                              ? FmtZeroed(unmoved_low, 3)
                              : FmtZeroed(unmoved_low, 3) + " to " + FmtZeroed(unmoved_high, 3)) +
                         " there at any value): out of the model's reach, chi2 " +
                         FmtZeroed(unmoved_chi2) + " of them");
  }
  // Runs of consecutive rows missed by more than 3 sigma on the same side.
  for (std::size_t i = 0; i < rows.size();) {
    const double z = rows[i]->z;
    if (std::abs(z) <= 3.0) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < rows.size() && std::abs(rows[j + 1]->z) > 3.0 &&
           (rows[j + 1]->z > 0) == (z > 0)) {
      ++j;
    }
    c.findings.push_back(what + ": the model is " + (z > 0 ? "above" : "below") +
                         " the table by more than 3 sigma at " +
                         RangeText(c.variable, rows[i]->x, rows[j]->x) + " (" +
                         std::to_string(j - i + 1) + (j == i ? " row" : " rows") + ")");
    i = j + 1;
  }
}

}  // namespace

void SetStaticResiduals(FitProblem& problem, const std::vector<std::vector<double>>& normalised,
                        FitResult* out) {
  for (std::size_t b = 0; b < normalised.size(); ++b) {
    const ResidualBlock& r = problem.residual_blocks()[b];
    if (r.kind != ObservationKind::kStatic) continue;
    const FitFlight& flight = problem.flights()[r.flight];
    const FlightObservations& f = *flight.observations;
    const ParameterBlock& coef = *problem.coefficients(flight.block);
    // d residual / d coefficient at the solution (row-major, n x 3), from
    // the cost function itself: every entry, free, held or fixed.
    const int n = r.num_residuals();
    std::vector<double> res(n), jac(static_cast<std::size_t>(n) * coef.size());
    double* jacobians[] = {jac.data()};
    const double* parameters[] = {coef.data()};
    problem.problem().GetCostFunctionForResidualBlock(r.id)->Evaluate(parameters, res.data(),
                                                                      jacobians);
    for (int k = 0; k < n; ++k) {
      const StaticObservation& o = f.statics[r.source[r.observation_of[k]]];
      StaticFitResidual s;
      s.flight = f.name;
      s.key = o.key;
      s.table = o.table;
      s.quantity = QuantityName(o.quantity);
      s.variable = o.variable;
      s.x = o.x;
      s.alpha_deg = o.alpha_deg;
      s.speed = o.speed;
      s.spin = o.spin;
      s.reynolds = o.reynolds;
      s.spin_ratio = o.spin_ratio;
      s.value = o.value;
      s.sigma = o.sigma;
      s.z = normalised[b][k];
      s.model = o.value + s.z * o.sigma;
      const double w = r.weights ? r.weights->weight[r.observation_of[k]] : 1.0;
      s.moved = false;
      for (int e = 0; e < coef.size(); ++e) {
        const double d = w > 0 ? jac[k * coef.size() + e] / w : 0.0;
        if (coef.free[e] && std::abs(d) > kStaticUnmovedJacobian) s.moved = true;
      }
      out->static_rows.push_back(s);
    }
  }
  // Curves: by flight, table and quantity, in the order they first appear.
  std::vector<std::tuple<std::string, std::string, std::string>> order;
  std::map<std::tuple<std::string, std::string, std::string>, std::vector<const StaticFitResidual*>>
      curves;
  for (const StaticFitResidual& s : out->static_rows) {
    const auto key = std::make_tuple(s.flight, s.table, s.quantity);
    if (curves.find(key) == curves.end()) order.push_back(key);
    curves[key].push_back(&s);
  }
  for (const auto& key : order) {
    StaticCurveFit c;
    std::tie(c.flight, c.table, c.quantity) = key;
    c.variable = curves[key].front()->variable;
    Describe(curves[key], c);
    out->static_curves.push_back(c);
  }
}

}  // namespace aerofit
