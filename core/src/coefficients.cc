#include "aerofit/core/coefficients.h"

namespace aerofit {

const char* MagnusLawName(MagnusLaw law) {
  return law == MagnusLaw::kLinear ? "linear" : "paper";
}

bool ParseMagnusLaw(const std::string& name, MagnusLaw* law) {
  if (name == "paper") {
    *law = MagnusLaw::kPaper;
    return true;
  }
  if (name == "linear") {
    *law = MagnusLaw::kLinear;
    return true;
  }
  return false;
}

}  // namespace aerofit
