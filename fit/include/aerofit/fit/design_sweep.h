// One quantity of a design varied over a range (`aerofit plan --sweep`):
// fps, distance, exposure (every camera's), cameras (the first k of the
// design's), speed, pitch_deg (every launch's) or throws.
#ifndef AEROFIT_FIT_DESIGN_SWEEP_H_
#define AEROFIT_FIT_DESIGN_SWEEP_H_

#include <string>
#include <vector>

#include "aerofit/fit/design.h"

namespace aerofit {

struct DesignSweep {
  std::string quantity;
  std::vector<double> values;
};

// "fps=15:120" (10 points), "fps=15:120:20", "cameras=1,2". Throws
// InputError naming --sweep for an unknown quantity or a sweep with no
// points.
DesignSweep ParseDesignSweep(const std::string& text);

// The design with `quantity` set to `value`. Throws InputError (naming
// --sweep) for a value the design cannot take, or a design read from an
// observations file.
Design SweptDesign(const Design& design, const std::string& quantity, double value);

}  // namespace aerofit

#endif  // AEROFIT_FIT_DESIGN_SWEEP_H_
