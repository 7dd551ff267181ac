// A shoot before it happens (FORMATS.md `aerofit.design/1`): the object, the
// launches to be made, the cameras that will film them and the tracker that
// will measure the frames; and the observations file such a shoot would
// give, at the nominal values (what `aerofit plan` analyses, plan.h).
//
// An observations file (aerofit.observations/1) is a design too: its
// flights, times, cameras and sigmas; the observed values play no part in
// the Fisher information (the Jacobian of model - observed does not depend
// on what was observed).
#ifndef AEROFIT_FIT_DESIGN_H_
#define AEROFIT_FIT_DESIGN_H_

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "aerofit/camera/camera_model.h"
#include "aerofit/core/scenario.h"
#include "aerofit/fit/observations.h"
#include "aerofit/fit/tracker_sigma.h"

namespace aerofit {

struct DesignCamera {
  CameraModel camera;  // name, intrinsics, pose, image size
  double fps = 30.0;
  double exposure = 0.0;  // s; motion blur for the tracker's sigma model
  double t_first = 0.0;   // time of the first frame after the launch [s]
};

struct Design {
  std::string file;
  Scenario scenario;  // the object and its nominal coefficients
  // One flight per launch and throw (`throws` identical copies of each).
  std::vector<LaunchConditions<double>> launches;
  int throws = 1;
  std::optional<double> duration;  // s filmed; absent: until the flight's event
  std::vector<DesignCamera> cameras;
  TrackerModel tracker;
  std::vector<std::string> free;  // as `fit --free`; empty: the fit's defaults
  // Gaussian priors on launch quantities (every flight) and camera
  // quantities, in block units; means are the nominal values.
  std::map<std::string, GaussianPrior> priors;
  std::map<std::string, std::map<int, GaussianPrior>> camera_priors;  // by camera name
  // Set when the design was read from an observations file: that file's
  // flights as they are (the fields above are unused).
  std::optional<Observations> observations;
};

// Reads a design: aerofit.design/1, or aerofit.observations/1 (then
// `observations` is set). Throws InputError naming the file and key.
Design LoadDesign(const std::string& path, const OpenCvCameraReader& read_opencv_camera = nullptr);
Design ParseDesign(const nlohmann::json& json, const std::string& file,
                   const std::string& base_dir);

// The observations the design would give, at its nominal values: for each
// launch and throw a flight `throwK`, seen by each camera at its frames
// while the ball is in the air and inside the image, with the tracker's
// sigma of each frame; pixel values are the projected centre (exact values:
// NoiseFreeObservations, plan.h). Throws InputError naming the key for a
// design no camera sees, or a launch no camera sees.
Observations DesignObservations(const Design& design);

}  // namespace aerofit

#endif  // AEROFIT_FIT_DESIGN_H_
