// One phone clip of a ball to coefficients (`aerofit video`, `calibrate
// --track`): the common case, with nothing surveyed.
//
// From a track (camera/track.h) and the ball's diameter (and mass, if known)
// FitClip
//   1. takes the free-flight arc: the frames of the user's range, the
//      longest free arc the tracker labelled, no detection that straddles a
//      contact;
//   2. guesses the camera from the flight: square on to the flight plane,
//      the focal length of a typical phone (horizontal field of view 65
//      degrees, a Gaussian prior of 20%) unless the camera is given, the
//      distance from the ball's apparent size, the position from the first
//      detection; and the launch from a quadratic in time through the
//      detections;
//   3. compares the two scales the clip holds: the apparent size (R_px / R)
//      and gravity (the image's vertical acceleration / g), with sigmas;
//   4. fits cd with the launch (speed, elevation) and the camera (focal
//      length, distance, yaw, pitch, roll, position) as nuisances, the
//      launch point and the flight's heading held as the gauge (a world
//      frame is only defined up to a translation and a turn about the
//      vertical); and again with cm free, keeping cm only when the clip
//      determines it (the Bayesian information criterion falls by more than
//      2 and cm's scaled sigma is below its value), and says which;
//   5. reports both the fit (aerofit.fit/1) and what it assumed ("clip").
// The spin is not seen: a nominal backspin axis of 1 rad/s gives the
// Magnus force of the paper's law its direction (rho cm A V^2 along w x v,
// independent of the spin's size), so cm is the ball's lift coefficient.
#ifndef AEROFIT_FIT_CLIP_FIT_H_
#define AEROFIT_FIT_CLIP_FIT_H_

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "aerofit/camera/camera_model.h"
#include "aerofit/camera/track.h"
#include "aerofit/fit/fit.h"

namespace aerofit {

// A ball's regulation size and mass (midpoints of the governing body's
// ranges; docs/FORMATS.md lists the sources).
struct BallPreset {
  const char* name;
  double diameter;  // m
  double mass;      // kg
  const char* source;
};
const std::vector<BallPreset>& BallPresets();
// The preset of that name, or nullptr.
const BallPreset* FindBallPreset(const std::string& name);

struct ClipFitOptions {
  double diameter = 0.0;       // m, > 0
  std::optional<double> mass;  // kg; absent: unknown (ballistic coefficient)
  // Inclusive video frames to use (absent: the whole track).
  std::optional<std::pair<int, int>> frames;
  // A calibrated camera (intrinsics and pose) held fixed, whose world's
  // plane y = 0 is the flight plane (`calibrate --plane`); absent: the camera
  // is guessed and fitted.
  std::optional<CameraModel> camera;
  // With a camera: the flight plane is not its y = 0 (fit the launch's y0
  // and heading too; only the ball's size says how far it is).
  bool free_plane = false;
  double hfov_deg = 65.0;              // the focal-length prior's field of view
  double focal_prior_fraction = 0.20;  // its relative sigma; 0: no prior
  std::optional<double> focal_px;      // a known focal length instead
  bool free_gravity = false;           // fit g too (a consistency check)
  std::optional<bool> free_cm;         // absent: decided by the information
  // Facts clicked in the clip's frames (a vertical line, the horizon, two
  // points of the flight plane): residuals on the camera (camera 0).
  std::vector<SceneFactObservation> scene_facts;
  double rho = 1.2;  // kg/m^3
  int max_iterations = 200;
  std::function<void(const std::string&)> progress;  // one line per step
};

// A scale of the image [px/m] with its sigma (NaN when not measured).
struct ImageScale {
  double value = 0.0, sigma = 0.0;
  int n = 0;
};

// What a cheap fact about the scene would do to cd's sigma: the Fisher
// information of the fit plus that fact as a Gaussian prior, inverted
// (predicted, before anyone clicks anything).
struct SceneFact {
  std::string fact;       // "a known focal length (1%)"
  double cd_sigma = 0.0;  // scaled like the fit's sigma_scaled
};

struct ClipFitResult {
  FitResult fit;  // the fit reported (with or without cm)
  int first_frame = 0, last_frame = 0, detections = 0;
  std::string arc;           // how the frames were chosen
  CameraModel camera_guess;  // the start of the camera's fit
  bool camera_known = false;
  double focal_prior = 0.0, focal_prior_sigma = 0.0;  // px; sigma 0: none
  ImageScale scale_from_size, scale_from_gravity;
  bool scales_agree = true;
  bool cm_free = false;
  std::string cm_decision;  // a sentence
  double bic_without_cm = 0.0, bic_with_cm = 0.0;
  double cm_with, cm_sigma_with = 0.0;
  // False when cd's scaled sigma is not below its value: the clip says
  // nothing useful about the drag (`aerofit video` exits 1).
  bool cd_determined = true;
  double cd_sigma = 0.0;               // the fit's, scaled
  std::vector<SceneFact> scene_facts;  // empty with a known camera
  std::vector<std::string> warnings;
  Observations observations;  // what was fitted (for plots)
  nlohmann::json report;      // aerofit.fit/1 with a "clip" block
};

// Throws InputError for a bad diameter, mass or frame range (naming the
// option), or a track with too few detections in the range; a fit that
// cannot determine cd is a result with a warning (ClipSummary says so).
ClipFitResult FitClip(const Track& track, const std::string& track_source,
                      const ClipFitOptions& options);

// The lines `aerofit video` prints: what was assumed, the scales, the cm
// decision, then the fit's summary.
std::string ClipSummary(const ClipFitResult& result);

}  // namespace aerofit

#endif  // AEROFIT_FIT_CLIP_FIT_H_
