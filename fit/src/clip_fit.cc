#include "aerofit/fit/clip_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "aerofit/camera/camera_parameters.h"
#include "aerofit/core/error.h"
#include "aerofit/fit/fit_report.h"
#include "aerofit/fit/launch_parameters.h"

namespace aerofit {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr char kCameraName[] = "phone";
// The prior on the tracker's constant size bias [px]: its edge radius on
// rendered mp4 clips at 852x480 is off by +0.06 px (a 22 px ball) to +0.09 px
// (a 6.5 px ball), against a per-frame sigma of 0.1 px, which over 50 frames
// would read as a 1-2% error in the scale that gravity does not share.
constexpr double kSizeBiasSigmaPx = 0.1;
// The launch point of the guessed world frame: the first used frame's ball
// is at (0, 0, kLaunchHeight). The flight has no ground event, so the
// height only names the origin.
constexpr double kLaunchHeight = 1.5;
// The nominal spin that gives the Magnus force its direction (backspin for
// a flight along +x: w x v points up).
constexpr double kNominalSpin = 1.0;  // rad/s

std::string Format(const char* fmt, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
  return buf;
}

struct Detection {
  int frame;
  double t;
  Eigen::Vector2d uv;
  double sigma_px;
  double radius_px, sigma_radius_px;
  double radius_axis_deg;
};

// The detections the fit uses and a sentence saying how they were chosen:
// the frames of --frames, else the longest free arc the tracker labelled
// (camera/track.h), else every detection; never one that straddles a
// contact.
std::vector<Detection> ChooseFrames(const Track& track, const ClipFitOptions& o, std::string* how) {
  int first = 0, last = std::numeric_limits<int>::max();
  if (o.frames) {
    first = o.frames->first;
    last = o.frames->second;
    if (track.frames.empty() || first > track.frames.back().frame || last < 0) {
      throw InputError("--frames " + std::to_string(first) + "-" + std::to_string(last) +
                       ": outside the track's frames 0-" +
                       std::to_string(track.frames.empty() ? 0 : track.frames.back().frame));
    }
  }
  const TrackArc* arc = o.frames ? nullptr : LongestFreeArc(track);
  std::vector<Detection> out;
  for (const TrackFrame& f : track.frames) {
    if (f.frame < first || f.frame > last || f.status != TrackStatus::kDetected) continue;
    if (f.contact || (arc != nullptr && f.arc != arc->index)) continue;
    out.push_back(
        {f.frame, f.t, f.uv, f.sigma_px, f.radius_px, f.sigma_radius_px, f.radius_axis_deg});
  }
  if (o.frames) {
    *how = "the detected frames of --frames";
  } else if (arc != nullptr) {
    *how = "the longest free arc, #" + std::to_string(arc->index) + " of " +
           std::to_string(track.arcs.size()) + " (frames " + std::to_string(arc->first_frame) +
           "-" + std::to_string(arc->last_frame) + ", ending in " + arc->ends + ")";
  } else {
    *how = "every detected frame (the track has no arcs)";
  }
  return out;
}

// Weighted least squares of y(tau) = c0 + c1 tau + c2 tau^2; the covariance
// is scaled by the residuals' scatter when it exceeds the sigmas (video
// noise is rarely what a tracker says).
struct Quadratic {
  Eigen::Vector3d c;
  Eigen::Matrix3d cov;
};
Quadratic FitQuadratic(const std::vector<double>& tau, const std::vector<double>& y,
                       const std::vector<double>& sigma) {
  const int n = static_cast<int>(tau.size());
  Eigen::MatrixXd A(n, 3);
  Eigen::VectorXd b(n);
  for (int k = 0; k < n; ++k) {
    A.row(k) << 1.0 / sigma[k], tau[k] / sigma[k], tau[k] * tau[k] / sigma[k];
    b[k] = y[k] / sigma[k];
  }
  Quadratic q;
  const Eigen::Matrix3d N = A.transpose() * A;
  q.c = N.ldlt().solve(A.transpose() * b);
  const double chi2 = (A * q.c - b).squaredNorm();
  const double scale = n > 3 ? std::max(1.0, chi2 / (n - 3)) : 1.0;
  q.cov = scale * N.inverse();
  return q;
}

// The ball's sphere scenario in the guessed world frame.
Scenario ClipScenario(const ClipFitOptions& o, double mass, double speed, double pitch,
                      double heading, const Eigen::Vector3d& p0, double duration) {
  nlohmann::json j = {
      {"format", "aerofit.scenario/1"},
      {"name", "clip"},
      {"body",
       {{"kind", "sphere"},
        {"radius", 0.5 * o.diameter},
        {"n_lat", 16},
        {"n_lon", 24},
        {"mass", mass}}},
      {"coefficients", {{"cd", 0.12}, {"cm", 0.0}, {"magnus_law", "paper"}}},
      {"launch",
       {{"speed", speed},
        {"pitch_deg", pitch * 180.0 / kPi},
        {"heading_deg", heading * 180.0 / kPi},
        {"height", p0[2]},
        {"x0", p0[0]},
        {"y0", p0[1]},
        {"spin", {-kNominalSpin * std::sin(heading), -kNominalSpin * std::cos(heading), 0.0}},
        {"spin_frame", "world"}}},
      {"air", {{"rho", o.rho}}},
      {"event", {{"kind", "none"}, {"max_time", std::max(1.0, 2.0 * duration + 1.0)}}}};
  return ParseScenario(j, "(clip scenario)", "", ".");
}

}  // namespace

const std::vector<BallPreset>& BallPresets() {
  // Midpoints of the regulation ranges.
  static const std::vector<BallPreset> presets = {
      {"basketball", 0.2434, 0.6085,
       "FIBA Official Basketball Rules (size 7): circumference 749-780 mm, 567-650 g"},
      {"soccer", 0.2196, 0.430, "IFAB Laws of the Game, Law 2: circumference 68-70 cm, 410-450 g"},
      {"volleyball", 0.2101, 0.270, "FIVB Official Volleyball Rules 3.1: 65-67 cm, 260-280 g"},
      {"tennis", 0.0670, 0.0577, "ITF Rules of Tennis, Appendix I: 6.54-6.86 cm, 56.0-59.4 g"},
      {"table-tennis", 0.0400, 0.0027, "ITTF Handbook 2.3: 40 mm, 2.7 g"},
      {"baseball", 0.0738, 0.1453,
       "MLB Official Baseball Rules 3.01: circumference 9-9.25 in, 5-5.25 oz"},
  };
  return presets;
}

const BallPreset* FindBallPreset(const std::string& name) {
  for (const BallPreset& p : BallPresets()) {
    if (name == p.name) return &p;
  }
  return nullptr;
}

namespace {

void CheckOptions(const Track& track, const std::string& source, const ClipFitOptions& o) {
  if (!(o.diameter > 0.0) || !std::isfinite(o.diameter)) {
    throw InputError("--diameter: the ball's diameter must be a positive number of metres");
  }
  if (o.mass && (!(*o.mass > 0.0) || !std::isfinite(*o.mass))) {
    throw InputError("--mass: the ball's mass must be a positive number of kilograms");
  }
  if (o.frames && (o.frames->first < 0 || o.frames->second < o.frames->first)) {
    throw InputError("--frames: expected A-B with 0 <= A <= B");
  }
  if (!(track.width > 0 && track.height > 0)) {
    throw InputError(source + ": the track has no image size");
  }
}

// The image path as quadratics in time from the first used frame, and the
// measured radii.
struct ImagePath {
  Quadratic u, v;
  std::vector<double> radii;
};
ImagePath FitImagePath(const std::vector<Detection>& det) {
  std::vector<double> tau, us, vs, sig;
  ImagePath path;
  for (const Detection& d : det) {
    tau.push_back(d.t - det.front().t);
    us.push_back(d.uv[0]);
    vs.push_back(d.uv[1]);
    sig.push_back(d.sigma_px > 0 ? d.sigma_px : 1.0);
    if (d.radius_px > 0) path.radii.push_back(d.radius_px);
  }
  path.u = FitQuadratic(tau, us, sig);
  path.v = FitQuadratic(tau, vs, sig);
  return path;
}

// The camera's intrinsics: the given camera's, a known focal length, or a
// typical phone's with its prior.
CameraModel StartCamera(const Track& track, const ClipFitOptions& o, ClipFitResult* res) {
  CameraModel cam;
  if (o.camera) {
    cam = *o.camera;
    res->camera_known = true;
  } else {
    cam.width = track.width;
    cam.height = track.height;
    const double f =
        o.focal_px ? *o.focal_px : 0.5 * track.width / std::tan(0.5 * o.hfov_deg * kPi / 180.0);
    cam.K << f, 0, 0.5 * track.width, 0, f, 0.5 * track.height, 0, 0, 1;
    cam.dist.setZero();
    res->focal_prior = f;
    res->focal_prior_sigma = o.focal_px ? 0.0 : o.focal_prior_fraction * f;
  }
  if (cam.name.empty()) cam.name = kCameraName;
  return cam;
}

// The two scales [px/m], size (R_px / R) and gravity (v'' / g), and the one
// the guess uses (size when measured). Gravity's ignores drag, whose
// vertical part changes sign at the apex (a few percent on a lob).
double MeasureScales(const ImagePath& path, double R, const std::string& source,
                     ClipFitResult* res) {
  const double g = 9.80665;
  const std::vector<double>& radii = path.radii;
  if (!radii.empty()) {
    double mean = 0, ss = 0;
    for (double r : radii) mean += r;
    mean /= radii.size();
    for (double r : radii) ss += (r - mean) * (r - mean);
    const double scatter = radii.size() > 1 ? std::sqrt(ss / (radii.size() - 1)) : 0.0;
    res->scale_from_size = {mean / R, scatter / std::sqrt(double(radii.size())) / R,
                            static_cast<int>(radii.size())};
  } else {
    res->scale_from_size = {std::nan(""), std::nan(""), 0};
  }
  res->scale_from_gravity = {2.0 * path.v.c[2] / g, 2.0 * std::sqrt(path.v.cov(2, 2)) / g,
                             res->detections};
  const ImageScale& size = res->scale_from_size;
  const ImageScale& grav = res->scale_from_gravity;
  if (size.n > 0) {
    // Gravity's scale ignores drag: 2% of it as a systematic sigma.
    const double drag = 0.02 * std::abs(grav.value);
    res->scales_agree =
        std::abs(size.value - grav.value) <=
        3.0 * std::sqrt(size.sigma * size.sigma + grav.sigma * grav.sigma + drag * drag);
    if (!res->scales_agree) {
      res->warnings.push_back(
          Format("the ball's apparent size and gravity disagree on the image scale: %.1f +- %.1f "
                 "against %.1f +- %.1f px/m, more than drag explains (the size is biased, the "
                 "diameter wrong, or the ball moves towards or away from the camera)",
                 size.value, size.sigma, grav.value, grav.sigma));
    }
  }
  if (!(grav.value > 0)) {
    res->warnings.push_back("the detections do not fall under gravity in the image (v'' <= 0)");
  }
  const double scale = size.n > 0 && size.value > 0 ? size.value : std::abs(grav.value);
  if (!(scale > 0)) throw InputError(source + ": no image scale from size or gravity");
  return scale;
}

struct LaunchGuess {
  double speed = 0, pitch = 0, heading = 0;
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
};

// The camera's pose and the launch. Without a camera: square on, looking
// along +y at the plane y = 0 with +x along the motion (yaw 0 if the ball
// moves right in the image, 180 degrees, from the other side, if left),
// the ball of the first used frame at (0, 0, kLaunchHeight). With one:
// the first detection back-projected at the size's depth.
LaunchGuess GuessPoseAndLaunch(const ImagePath& path, double scale, CameraModel* cam,
                               bool camera_known) {
  const Quadratic &qu = path.u, &qv = path.v;
  const double f = cam->K(0, 0), Z = f / scale;
  LaunchGuess l;
  if (!camera_known) {
    const double sgn = qu.c[1] >= 0 ? 1.0 : -1.0;
    const double vx = sgn * qu.c[1] / scale, vz = -qv.c[1] / scale;
    l.speed = std::hypot(vx, vz);
    l.pitch = std::atan2(vz, vx);
    l.p0 = Eigen::Vector3d(0, 0, kLaunchHeight);
    const double cx = cam->K(0, 2), cy = cam->K(1, 2);
    std::array<double, kCameraBlockSize> b{};
    b[kFocal] = f;
    b[kPrincipalU] = cx;
    b[kPrincipalV] = cy;
    b[kDistance] = sgn * Z;
    b[kYaw] = sgn > 0 ? 0.0 : kPi;
    b[kCameraX] = -sgn * (qu.c[0] - cx) / scale;
    b[kCameraHeight] = kLaunchHeight + (qv.c[0] - cy) / scale;
    *cam = CameraWithBlock(*cam, b.data());
    return l;
  }
  // A known camera: its world's plane y = 0 is the flight plane (as
  // `calibrate --plane` makes it); the first detection's ray meets it at the
  // launch, and the ray a moment later gives the velocity.
  const Eigen::Matrix3d Kinv = cam->K.inverse();
  const Eigen::Vector3d C = -cam->R.transpose() * cam->t;
  auto on_plane = [&](double u, double v) {
    const Eigen::Vector3d d = cam->R.transpose() * (Kinv * Eigen::Vector3d(u, v, 1.0));
    const double s = std::abs(d[1]) > 1e-9 ? -C[1] / d[1] : Z;
    return Eigen::Vector3d(C + s * d);
  };
  const double dt = 0.05;
  l.p0 = on_plane(qu.c[0], qv.c[0]);
  const Eigen::Vector3d v = (on_plane(qu.c[0] + qu.c[1] * dt, qv.c[0] + qv.c[1] * dt) - l.p0) / dt;
  l.speed = v.norm();
  l.heading = std::atan2(v[1], v[0]);
  l.pitch = std::atan2(v[2], std::hypot(v[0], v[1]));
  return l;
}

// The observations of the fit: one camera, one flight of the detections.
Observations ClipObservations(const Track& track, const std::vector<Detection>& det,
                              const std::string& source, const ClipFitOptions& o,
                              const CameraModel& cam, const LaunchGuess& l, double mass,
                              const ClipFitResult& res) {
  Observations obs;
  obs.file = source;
  FlightObservations fl;
  fl.name = "clip";
  fl.object = "ball";
  fl.mass_known = o.mass.has_value();
  fl.source = source;
  const double t_first = det.front().t;
  fl.scenario = ClipScenario(o, mass, l.speed, l.pitch, l.heading, l.p0, det.back().t - t_first);
  // The launch at the first used frame; t0 (not freed here) would be held
  // to the gap back to the frame before.
  fl.t0 = t_first;
  const TrackFrame* before = nullptr;
  for (const TrackFrame& fr : track.frames) {
    if (fr.frame < res.first_frame) before = &fr;
  }
  fl.t0_bounds = std::make_pair(
      before ? before->t : t_first - (track.fps > 0 ? 1.0 / track.fps : 0.0), t_first);
  for (const Detection& d : det) {
    PixelObservation p;
    p.t = d.t;
    p.uv = d.uv;
    p.sigma_px = d.sigma_px > 0 ? d.sigma_px : 1.0;
    p.camera = 0;
    if (d.sigma_radius_px > 0) {
      p.radius_px = d.radius_px;
      p.sigma_radius_px = d.sigma_radius_px;
      const double a = d.radius_axis_deg * kPi / 180.0;
      p.radius_axis = Eigen::Vector2d(std::cos(a), std::sin(a));
    }
    fl.pixels.push_back(p);
  }
  obs.cameras.push_back(cam);
  obs.camera_index[cam.name] = 0;
  if (res.focal_prior_sigma > 0) {
    obs.camera_priors[0][kFocal] = GaussianPrior{res.focal_prior, res.focal_prior_sigma};
  }
  if (!res.camera_known) {
    obs.camera_priors[0][kSizeBias] = GaussianPrior{0.0, kSizeBiasSigmaPx};
  }
  obs.scene_facts = o.scene_facts;
  for (SceneFactObservation& f : obs.scene_facts) f.camera = 0;
  obs.flights.push_back(fl);
  return obs;
}

// The nuisances: the launch speed and elevation, and the camera's pose and
// focal length; with a known camera the launch point and heading instead.
std::vector<std::string> Nuisances(const ClipFitOptions& o, const ClipFitResult& res,
                                   const std::string& camera) {
  std::vector<std::string> free = {"speed", "pitch_deg"};
  if (o.free_gravity) free.push_back("g");
  if (res.camera_known) {
    free.push_back("height");
    free.push_back("x0");
    if (o.free_plane) {
      free.push_back("heading_deg");
      free.push_back("y0");
    }
    return free;
  }
  const std::string c = "camera." + camera + ".";
  for (const char* n : {"distance", "yaw_deg", "pitch_deg", "roll_deg", "x", "height"}) {
    free.push_back(c + n);
  }
  if (!o.focal_px) free.push_back(c + "focal");
  // The tracker's sizes may all be off by a constant (camera_parameters.h):
  // fitted within its prior, so that size says how the distance changes
  // more firmly than how large it is.
  bool sizes = false;
  for (const FlightObservations& f : res.observations.flights) {
    for (const PixelObservation& p : f.pixels) sizes = sizes || p.has_radius();
  }
  if (sizes) free.push_back(c + "size_bias_px");
  return free;
}

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Fits cd, and cd with cm; keeps cm when the clip asks for it (the BIC falls
// by more than 2) and determines it (scaled sigma below |cm|).
void FitWithAndWithoutCm(const ClipFitOptions& o, const std::vector<std::string>& nuisances,
                         const std::function<void(const std::string&)>& say, ClipFitResult* res) {
  auto fit_with = [&](bool with_cm) {
    FitSettings s;
    s.max_iterations = o.max_iterations;
    s.free = nuisances;
    s.free.push_back("cd");
    if (with_cm) s.free.push_back("cm");
    return FitObservations({res->observations}, s);
  };
  say("fit: cd with the launch and the camera as nuisances (" + std::to_string(res->detections) +
      " frames)");
  FitResult chosen = fit_with(false);
  res->bic_without_cm = chosen.bic;
  bool use_cm = false;
  if (!o.free_cm || *o.free_cm) {
    say("fit: cd and cm");
    FitResult with = fit_with(true);
    res->bic_with_cm = with.bic;
    for (const FitParameter& p : with.parameters) {
      if (p.coefficient && EndsWith(p.name, "cm")) {
        res->cm_with = p.value;
        res->cm_sigma_with = p.sigma_scaled;
      }
    }
    if (o.free_cm) {
      use_cm = with.converged;
      res->cm_decision = "cm free (--free-cm)";
    } else {
      const bool better = with.converged && chosen.bic - with.bic > 2.0;
      const bool determined = res->cm_sigma_with < std::abs(res->cm_with);
      use_cm = better && determined;
      res->cm_decision =
          std::string(use_cm ? "cm free" : "cm fixed at 0") +
          Format(
              ": freeing it changes the BIC by %+.1f (free when it falls by more than 2) "
              "and gives cm = %.3f +- %.3f",
              with.bic - chosen.bic, res->cm_with, res->cm_sigma_with) +
          (use_cm
               ? ""
               : (!better ? "; the clip does not ask for it" : "; the clip does not determine it"));
    }
    if (use_cm) chosen = std::move(with);
  } else {
    res->cm_decision = "cm fixed at 0 (--no-cm)";
  }
  res->cm_free = use_cm;
  res->fit = std::move(chosen);
  for (const std::string& w : res->fit.warnings) res->warnings.push_back(w);
  for (const FitParameter& p : res->fit.parameters) {
    // A size bias far outside its prior: the sizes and gravity disagree by
    // more than a tracker's constant explains.
    if (p.camera && p.index == kSizeBias && std::abs(p.value) > 3.0 * kSizeBiasSigmaPx) {
      res->warnings.push_back(Format(
          "the tracker's size bias comes out %.2f +- %.2f px, %.1f times its prior's sigma "
          "(%.2f px): the ball's apparent size and gravity disagree on the scale more than a "
          "tracker's constant explains (a wrong diameter, a ball leaving the plane, or a poor "
          "size measurement)",
          p.value, p.sigma_scaled, std::abs(p.value) / kSizeBiasSigmaPx, kSizeBiasSigmaPx));
    }
    if (p.coefficient && EndsWith(p.name, "cd")) res->cd_sigma = p.sigma_scaled;
    if (p.coefficient && EndsWith(p.name, "cd") && !(p.sigma_scaled < p.value)) {
      res->cd_determined = false;
      res->warnings.push_back(Format(
          "this clip does not determine cd: %.3f +- %.3f. A known camera (--camera), a known "
          "focal length (--focal) or a longer arc would tighten it",
          p.value, p.sigma_scaled));
    }
  }
}

// The scene facts a user could add and cd's sigma with each (SceneFact).
// Each fact is a Gaussian constraint on a function of the free camera
// entries, linearised: information += g g^T / sigma^2, in report units (px,
// m, degrees).
std::vector<SceneFact> PredictSceneFacts(const FitResult& fit) {
  const int n = static_cast<int>(fit.parameters.size());
  if (n == 0 || fit.correlation.rows() != n) return {};
  Eigen::MatrixXd C(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      C(i, j) = fit.correlation(i, j) * fit.parameters[i].sigma * fit.parameters[j].sigma;
    }
  }
  if (!C.allFinite()) return {};
  int cd = -1, focal = -1, distance = -1, pitch = -1, roll = -1;
  std::vector<int> camera;
  for (int i = 0; i < n; ++i) {
    const FitParameter& p = fit.parameters[i];
    if (p.coefficient && EndsWith(p.name, "cd")) cd = i;
    if (!p.camera) continue;
    camera.push_back(i);
    if (p.index == kFocal) focal = i;
    if (p.index == kDistance) distance = i;
    if (p.index == kCameraPitch) pitch = i;
    if (p.index == kRoll) roll = i;
  }
  if (cd < 0 || camera.empty()) return {};
  const Eigen::MatrixXd info = C.inverse();
  const double scale = fit.sigma_scale;
  auto with = [&](const std::vector<std::pair<Eigen::VectorXd, double>>& constraints) {
    Eigen::MatrixXd I = info;
    for (const auto& [g, sigma] : constraints) I += g * g.transpose() / (sigma * sigma);
    return std::sqrt(I.inverse()(cd, cd)) * scale;
  };
  auto unit = [&](int i) {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    g[i] = 1.0;
    return g;
  };
  std::vector<SceneFact> facts;
  if (focal >= 0) {
    const double f = fit.parameters[focal].value;
    facts.push_back({"a known focal length (--focal, to 1%)", with({{unit(focal), 0.01 * f}})});
  }
  if (pitch >= 0 && roll >= 0) {
    // One vertical line near the image's middle fixes the roll; its pitch
    // only through the lines' convergence, which one short line barely shows.
    facts.push_back(
        {"a vertical line clicked in the image, a post or a wall edge (--vertical; roll to 0.5 "
         "degrees)",
         with({{unit(roll), 0.5}})});
    facts.push_back({"the horizon clicked in the image (--horizon; roll and pitch to 0.2 degrees)",
                     with({{unit(roll), 0.2}, {unit(pitch), 0.2}})});
  }
  if (focal >= 0 && distance >= 0) {
    // Two points of the flight plane 1 m apart, each clicked to 1 px: their
    // image distance f D / Z to sqrt(2) px.
    const double f = fit.parameters[focal].value, Z = std::abs(fit.parameters[distance].value);
    const double sign = fit.parameters[distance].value < 0 ? -1.0 : 1.0;
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    g[focal] = 1.0 / Z;
    g[distance] = -sign * f / (Z * Z);
    facts.push_back({"two points of the flight plane 1 m apart, clicked to 1 px (--plane-points)",
                     with({{g, std::sqrt(2.0)}})});
  }
  // A calibrated camera (its intrinsics and its pose to the flight plane):
  // the information of the rest alone. Where along the plane the launch was
  // (the camera's x and height in this world) stays free.
  std::vector<int> rest;
  for (int i = 0; i < n; ++i) {
    const FitParameter& p = fit.parameters[i];
    if (!p.camera || p.index == kCameraX || p.index == kCameraHeight) rest.push_back(i);
  }
  Eigen::MatrixXd Ir(rest.size(), rest.size());
  int cd_rest = 0;
  for (std::size_t a = 0; a < rest.size(); ++a) {
    if (rest[a] == cd) cd_rest = static_cast<int>(a);
    for (std::size_t b = 0; b < rest.size(); ++b) Ir(a, b) = info(rest[a], rest[b]);
  }
  facts.push_back({"a calibrated camera (aerofit calibrate, then --camera)",
                   std::sqrt(Ir.inverse()(cd_rest, cd_rest)) * scale});
  return facts;
}

// The report's "clip" block: what was used and assumed.
nlohmann::json ClipReport(const ClipFitResult& res, const ClipFitOptions& o,
                          const std::string& source, double mass) {
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  nlohmann::json clip = {
      {"track", source},
      {"frames_used", {res.first_frame, res.last_frame}},
      {"detections", res.detections},
      {"chosen", res.arc},
      {"diameter", o.diameter},
      {"mass", mass},
      {"mass_known", o.mass.has_value()},
      {"camera_known", res.camera_known},
      {"cm", {{"free", res.cm_free}, {"decision", res.cm_decision}}},
      {"bic", {{"without_cm", number(res.bic_without_cm)}, {"with_cm", number(res.bic_with_cm)}}},
      {"nominal_spin",
       {{"rad_s", kNominalSpin},
        {"why", "the spin is not seen; it gives the Magnus force its direction (backspin)"}}},
      {"scale_px_per_m",
       {{"from_size",
         {{"value", number(res.scale_from_size.value)},
          {"sigma", number(res.scale_from_size.sigma)}}},
        {"from_gravity",
         {{"value", number(res.scale_from_gravity.value)},
          {"sigma", number(res.scale_from_gravity.sigma)}}},
        {"agree", res.scales_agree}}},
      {"warnings", res.warnings}};
  nlohmann::json facts = nlohmann::json::array();
  for (const SceneFact& f : res.scene_facts) {
    facts.push_back({{"fact", f.fact}, {"cd_sigma", f.cd_sigma}});
  }
  clip["cd_sigma"] = res.cd_sigma;
  clip["scene_facts"] = facts;
  if (!res.camera_known) {
    clip["size_bias_prior"] = {
        {"value", 0.0},
        {"sigma", kSizeBiasSigmaPx},
        {"why",
         "the tracker's apparent sizes may all be off by a constant (on rendered mp4 "
         "clips +0.06 to +0.09 px); camera.phone.size_bias_px is fitted within it"}};
    clip["focal_prior"] = {{"value", res.focal_prior},
                           {"sigma", res.focal_prior_sigma},
                           {"hfov_deg", o.focal_px ? nlohmann::json() : nlohmann::json(o.hfov_deg)},
                           {"source", o.focal_px ? "--focal" : "a typical phone's main camera"}};
  }
  return clip;
}

}  // namespace

ClipFitResult FitClip(const Track& track, const std::string& track_source,
                      const ClipFitOptions& o) {
  CheckOptions(track, track_source, o);
  auto say = [&](const std::string& s) {
    if (o.progress) o.progress(s);
  };
  ClipFitResult res;
  for (const std::string& w : track.warnings) res.warnings.push_back("track: " + w);
  const std::vector<Detection> det = ChooseFrames(track, o, &res.arc);
  if (det.size() < 6) {
    throw InputError(track_source + ": " + std::to_string(det.size()) + " detections in " +
                     res.arc + "; a fit needs at least 6 (is there a flying object?)");
  }
  res.first_frame = det.front().frame;
  res.last_frame = det.back().frame;
  res.detections = static_cast<int>(det.size());
  const ImagePath path = FitImagePath(det);
  CameraModel cam = StartCamera(track, o, &res);
  const double scale = MeasureScales(path, 0.5 * o.diameter, track_source, &res);
  const LaunchGuess launch = GuessPoseAndLaunch(path, scale, &cam, res.camera_known);
  res.camera_guess = cam;
  const double mass = o.mass ? *o.mass : 0.5;  // assumed when unknown
  res.observations = ClipObservations(track, det, track_source, o, cam, launch, mass, res);
  FitWithAndWithoutCm(o, Nuisances(o, res, cam.name), say, &res);
  if (!res.camera_known) res.scene_facts = PredictSceneFacts(res.fit);
  res.report = res.fit.report;
  res.report["clip"] = ClipReport(res, o, track_source, mass);
  return res;
}

std::string ClipSummary(const ClipFitResult& r) {
  std::ostringstream out;
  out << "clip: frames " << r.first_frame << "-" << r.last_frame << " (" << r.detections
      << " detections, " << r.arc << ")\n";
  if (r.camera_known) {
    out << "clip: camera given (held fixed)\n";
  } else {
    out << Format(
        "clip: camera guessed square on; focal prior %.0f +- %.0f px; the tracker's size bias "
        "fitted within 0 +- %.2f px\n",
        r.focal_prior, r.focal_prior_sigma, kSizeBiasSigmaPx);
  }
  out << Format("clip: image scale from size %.1f +- %.1f px/m, from gravity %.1f +- %.1f px/m",
                r.scale_from_size.value, r.scale_from_size.sigma, r.scale_from_gravity.value,
                r.scale_from_gravity.sigma)
      << (r.scales_agree ? "" : "  DISAGREE") << "\n";
  out << "clip: " << r.cm_decision << "\n";
  if (!r.scene_facts.empty()) {
    out << Format("clip: cd sigma %.4f now; predicted with\n", r.cd_sigma);
    for (const SceneFact& f : r.scene_facts) {
      out << Format("clip:   %.4f  ", f.cd_sigma) << f.fact << "\n";
    }
  }
  out << FitSummary(r.fit);
  for (const std::string& w : r.warnings) {
    bool in_fit = false;
    for (const std::string& fw : r.fit.warnings) in_fit = in_fit || fw == w;
    if (!in_fit) out << "warning: " << w << "\n";
  }
  return out.str();
}

}  // namespace aerofit
