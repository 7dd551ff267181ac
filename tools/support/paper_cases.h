// The paper's test cases (datasets/paper/cases.json, `aerofit.paper_cases/1`):
// each case's scenario, the paper's simulated values, the experiment, and the
// paper's inconsistencies, kept visible.
#ifndef AEROFIT_TOOLS_SUPPORT_PAPER_CASES_H_
#define AEROFIT_TOOLS_SUPPORT_PAPER_CASES_H_

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "aerofit/core/scenario.h"

namespace aerofit::cli {

// An experimental value: a value with sigma, an interval [a, b] (fitted as
// its midpoint with sigma (b - a)/sqrt(12)), or an upper bound.
struct Measured {
  std::optional<double> value, sigma, low, high, upper;
  bool IsInterval() const { return low.has_value(); }
  // Midpoint and sigma as fitted; nullopt for a bound.
  std::optional<double> Centre() const;
  std::optional<double> Sigma() const;
  // Whether x is consistent with it (inside the interval, under the bound,
  // or within 2 sigma).
  bool Accepts(double x) const;
  std::string Describe() const;
};

struct PaperCase {
  std::string id, object, scenario_path;
  Scenario scenario;
  std::map<std::string, double> paper_simulation;  // x_end, y_end, ...
  std::map<std::string, double> paper_text;
  std::map<std::string, Measured> experiment;
  std::vector<std::string> inconsistencies;
  std::string experiment_note;
  bool chaotic = false;
};

struct PaperCases {
  std::string dir, source, interval_rule;
  std::vector<PaperCase> cases;
};

// Reads DIR/cases.json and every scenario it names. Throws InputError.
PaperCases LoadPaperCases(const std::string& dir);

// The quantities the paper reports for a flight: x_end, y_end, t_end at the
// event; y_at_plane when a plane_x event was reached.
std::map<std::string, double> FlightQuantities(const FlightResult<double>& r);

}  // namespace aerofit::cli

#endif  // AEROFIT_TOOLS_SUPPORT_PAPER_CASES_H_
