// The refit of the paper (the reproduce command's refit columns): the prism
// and surface coefficients fitted to the paper's experiments
// (datasets/paper/observations/*.json), and each case predicted with them.
#ifndef AEROFIT_TOOLS_SUPPORT_REPRODUCE_REFIT_H_
#define AEROFIT_TOOLS_SUPPORT_REPRODUCE_REFIT_H_

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "aerofit/core/scenario.h"
#include "support/paper_cases.h"

namespace aerofit::cli {

struct PaperRefit {
  // Case id -> quantities predicted with the refit coefficients.
  std::map<std::string, std::map<std::string, double>> predictions;
  // Case id -> its scenario with the refit coefficients.
  std::map<std::string, Scenario> scenarios;
  nlohmann::json report;  // per observation file: the aerofit.fit/1 result
  std::string summary;    // human table
};

// Fits every observations/*.json of the paper directory. Throws WorkError if
// a fit fails to converge.
PaperRefit RefitPaper(const PaperCases& paper);

}  // namespace aerofit::cli

#endif  // AEROFIT_TOOLS_SUPPORT_REPRODUCE_REFIT_H_
