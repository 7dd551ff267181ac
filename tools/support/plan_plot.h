// The picture of a plan (`plan --plot`): per sweep, each coefficient's
// predicted relative sigma against the swept quantity; without a sweep,
// against the number of copies of the design (the throws).
#ifndef AEROFIT_TOOLS_SUPPORT_PLAN_PLOT_H_
#define AEROFIT_TOOLS_SUPPORT_PLAN_PLOT_H_

#include <string>
#include <vector>

#include "aerofit/fit/plan.h"

namespace aerofit::cli {

// One swept quantity and the plan at each of its values (unset where the
// design point failed).
struct PlanSweepResult {
  std::string quantity;
  std::vector<double> values;
  std::vector<PlanResult> plans;
  std::vector<std::string> errors;  // "" where the point was planned
};

// Writes the PNG (atomically). Throws InputError when the file cannot be
// written.
void WritePlanPlot(const std::string& path, const PlanResult& base,
                   const std::vector<PlanSweepResult>& sweeps);

}  // namespace aerofit::cli

#endif  // AEROFIT_TOOLS_SUPPORT_PLAN_PLOT_H_
