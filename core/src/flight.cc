// The one compiled copy of the double flight (flight.h's extern template).
#include "aerofit/core/flight.h"

namespace aerofit {

template FlightResult<double> SimulateFlight<double>(const FlightModel<double>&,
                                                     const LaunchConditions<double>&,
                                                     const FlightOptions&,
                                                     const std::vector<double>&);

}  // namespace aerofit
