// Values swept on the command line: a list of numbers and ranges.
#ifndef AEROFIT_TOOLS_SUPPORT_SWEEP_H_
#define AEROFIT_TOOLS_SUPPORT_SWEEP_H_

#include <string>
#include <vector>

namespace aerofit::cli {

// Parses "-10:30:1", "0,5,10" or "2:8:2,20": comma-separated items, each a
// number or a range A:B:STEP from A to B by STEP (STEP's sign must lead
// from A to B; B is included when it lies on the grid, to 1e-9 of a step).
// Throws InputError naming `option` and the item. At most `max_values`.
std::vector<double> ParseSweep(const std::string& text, const std::string& option,
                               std::size_t max_values = 100000);

// One finite number, all of `s`; else an InputError naming `option` and the
// `item` it came from.
double ParseNumber(const std::string& s, const std::string& option, const std::string& item);

}  // namespace aerofit::cli

#endif  // AEROFIT_TOOLS_SUPPORT_SWEEP_H_
