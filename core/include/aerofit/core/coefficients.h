// Elemental aerodynamic coefficients of one element family (MODEL.md 4).
#ifndef AEROFIT_CORE_COEFFICIENTS_H_
#define AEROFIT_CORE_COEFFICIENTS_H_

#include <string>

namespace aerofit {

// How the Magnus force scales with spin (MODEL.md section 4).
enum class MagnusLaw {
  kPaper,   // rho Cm A_M |V|^2 (w x V)/|w x V|: independent of spin rate
  kLinear,  // rho Cm A_M r_M (w x V): smooth, proportional to spin
};

const char* MagnusLawName(MagnusLaw law);  // "paper" or "linear"
// Parses "paper" / "linear"; returns false otherwise.
bool ParseMagnusLaw(const std::string& name, MagnusLaw* law);

template <typename T>
struct Coefficients {
  T cd = T(0);  // elemental drag
  T cl = T(0);  // elemental lift (prism cells only)
  T cm = T(0);  // Magnus
  MagnusLaw magnus_law = MagnusLaw::kPaper;

  template <typename U>
  Coefficients<U> cast() const {
    return Coefficients<U>{U(cd), U(cl), U(cm), magnus_law};
  }
};

}  // namespace aerofit

#endif  // AEROFIT_CORE_COEFFICIENTS_H_
