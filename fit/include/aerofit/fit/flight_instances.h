// The flights the residuals simulate over ceres::Jet, compiled once in the
// library (flight_instances.cc) instead of in every file that makes a cost
// function: each is a whole simulation (integrator, events, the element
// wrench) over a Jet, tens of seconds of compile. A Jet has one derivative
// per parameter of the residual's blocks (launch_parameters.h): coefficients
// (3, or 10 for a lumped disc or laws) and launch (13), and a camera (10) for
// the pixel residuals. A residual with other blocks still compiles (the
// template instantiates where it is used); only this list is shared.
#ifndef AEROFIT_FIT_FLIGHT_INSTANCES_H_
#define AEROFIT_FIT_FLIGHT_INSTANCES_H_

#include <ceres/jet.h>

#include <vector>

#include "aerofit/camera/camera_parameters.h"
#include "aerofit/core/flight.h"
#include "aerofit/fit/launch_parameters.h"

namespace aerofit {

using EndpointJet = ceres::Jet<double, kCoefficientBlockSize + kLaunchBlockSize>;
using LumpedEndpointJet = ceres::Jet<double, kLumpedBlockSize + kLaunchBlockSize>;
using PixelJet = ceres::Jet<double, kCoefficientBlockSize + kLaunchBlockSize + kCameraBlockSize>;
using LumpedPixelJet = ceres::Jet<double, kLumpedBlockSize + kLaunchBlockSize + kCameraBlockSize>;

#define AEROFIT_FLIGHT_INSTANCE(J)                                                              \
  template FlightResult<J> SimulateFlight<J>(const FlightModel<J>&, const LaunchConditions<J>&, \
                                             const FlightOptions&, const std::vector<J>&)

extern AEROFIT_FLIGHT_INSTANCE(EndpointJet);
extern AEROFIT_FLIGHT_INSTANCE(LumpedEndpointJet);
extern AEROFIT_FLIGHT_INSTANCE(PixelJet);
extern AEROFIT_FLIGHT_INSTANCE(LumpedPixelJet);

}  // namespace aerofit

#endif  // AEROFIT_FIT_FLIGHT_INSTANCES_H_
