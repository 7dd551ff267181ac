#include "report_format.h"

#include <cmath>
#include <cstdio>

namespace aerofit::report {

std::string Fmt(double v, int digits) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

nlohmann::json FiniteOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace aerofit::report
