// The one compiled copy of each residual Jet's flight (flight_instances.h).
#include "aerofit/fit/flight_instances.h"

namespace aerofit {

AEROFIT_FLIGHT_INSTANCE(EndpointJet);
AEROFIT_FLIGHT_INSTANCE(LumpedEndpointJet);
AEROFIT_FLIGHT_INSTANCE(PixelJet);
AEROFIT_FLIGHT_INSTANCE(LumpedPixelJet);

}  // namespace aerofit
