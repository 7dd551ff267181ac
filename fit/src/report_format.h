// Number formatting shared by the fit library's text and JSON reports.
#ifndef AEROFIT_FIT_REPORT_FORMAT_H_
#define AEROFIT_FIT_REPORT_FORMAT_H_

#include <nlohmann/json.hpp>
#include <string>

namespace aerofit::report {

// v with `digits` significant digits (printf's %g).
std::string Fmt(double v, int digits = 4);

// v, or null where it is NaN or infinite: JSON has no NaN.
nlohmann::json FiniteOrNull(double v);

}  // namespace aerofit::report

#endif  // AEROFIT_FIT_REPORT_FORMAT_H_
