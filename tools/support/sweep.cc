#include "support/sweep.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "aerofit/core/error.h"

namespace aerofit::cli {
double ParseNumber(const std::string& s, const std::string& option, const std::string& item) {
  const char* begin = s.c_str();
  char* end = nullptr;
  const double x = std::strtod(begin, &end);
  if (s.empty() || end != begin + s.size() || !std::isfinite(x)) {
    throw InputError(option + " '" + item + "': '" + s + "' is not a finite number");
  }
  return x;
}

std::vector<double> ParseSweep(const std::string& text, const std::string& option,
                               std::size_t max_values) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  auto add = [&](double x) {
    if (values.size() >= max_values) {
      throw InputError(option + " '" + text + "': more than " + std::to_string(max_values) +
                       " values");
    }
    values.push_back(x);
  };
  while (std::getline(ss, item, ',')) {
    std::vector<std::string> parts;
    std::stringstream is(item);
    for (std::string p; std::getline(is, p, ':');) parts.push_back(p);
    if (!item.empty() && item.back() == ':') parts.push_back("");
    if (parts.size() == 1) {
      add(ParseNumber(parts[0], option, item));
    } else if (parts.size() == 3) {
      const double a = ParseNumber(parts[0], option, item);
      const double b = ParseNumber(parts[1], option, item);
      const double step = ParseNumber(parts[2], option, item);
      if (step == 0.0 || (b - a) * step < 0.0) {
        throw InputError(option + " '" + item + "': the step must be nonzero and lead from " +
                         parts[0] + " to " + parts[1]);
      }
      const double n = std::floor((b - a) / step + 1e-9);
      if (n + 1 > static_cast<double>(max_values)) {
        throw InputError(option + " '" + item + "': more than " + std::to_string(max_values) +
                         " values");
      }
      for (long k = 0; k <= static_cast<long>(n); ++k) add(a + k * step);
    } else {
      throw InputError(option + " '" + item +
                       "': expected a number or a range A:B:STEP (e.g. -10:30:1)");
    }
  }
  if (values.empty()) throw InputError(option + ": no values given");
  return values;
}

}  // namespace aerofit::cli
