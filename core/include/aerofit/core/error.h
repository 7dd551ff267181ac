// Errors for bad caller input. The command line turns an InputError into one
// clear line and exit code 2 (FORMATS.md, "The command line").
#ifndef AEROFIT_CORE_ERROR_H_
#define AEROFIT_CORE_ERROR_H_

#include <stdexcept>
#include <string>

namespace aerofit {

// Input that the caller gave is wrong: a file, a key, a value. The message
// names the file and the JSON path (or line, or frame) and what was expected.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

// The work ran but failed (an integration that could not proceed, a fit that
// did not converge): exit code 1.
class WorkError : public std::runtime_error {
 public:
  explicit WorkError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace aerofit

#endif  // AEROFIT_CORE_ERROR_H_
