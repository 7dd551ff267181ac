// aerofit calibrate IMAGES_OR_VIDEO --board 9x6 --square 0.025 [--out camera.json]
// aerofit calibrate --points points.json --intrinsics camera.json [--out camera.json]
// aerofit calibrate --plane points.json (--size WxH | --intrinsics camera.json)
//     [--focal F | --distance D] [--plane-y Y] [--out camera.json]
// aerofit calibrate --intrinsics camera.yml [--out camera.json]
// aerofit calibrate --track track.json --diameter D [--frames A-B] [--out camera.json]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "aerofit/core/atomic_file.h"
#include "aerofit/core/error.h"
#include "aerofit/fit/clip_fit.h"
#include "aerofit/vision/calibration.h"
#include "aerofit/vision/camera_file.h"
#include "aerofit/vision/progress_bar.h"
#include "aerofit/vision/video_source.h"
#include "command.h"
#include "support/output_paths.h"
#include "support/scene_fact_options.h"
#include "support/size_option.h"

namespace aerofit::cli {
namespace {

struct CalibrateOptions {
  std::string input;
  std::string board = "9x6";
  double square = 0.0;
  std::string out = "-";
  std::string points;
  std::string plane;
  std::string intrinsics;
  std::string size;
  std::string name;
  double focal = 0.0, distance = 0.0, plane_y = 0.0;
  double fps = 0.0;
  int max_views = 40;
  double max_rms = 2.0;
  std::string track, frames;
  double diameter = 0.0, hfov = 65.0;
  SceneFactOptions facts;  // --track
};

// The camera of a ball's flight (clip_fit.h): the camera part of `aerofit
// video` alone, written with the covariance of its fitted entries.
int CalibrateFromTrack(const CalibrateOptions& o) {
  if (!(o.diameter > 0)) {
    throw InputError("--track needs --diameter D: the ball's diameter in metres, > 0");
  }
  ClipFitOptions co;
  co.diameter = o.diameter;
  co.hfov_deg = o.hfov;
  if (o.focal > 0) co.focal_px = o.focal;
  if (!o.frames.empty()) co.frames = ParseFrameRange(o.frames, "--frames");
  co.scene_facts = ParseSceneFacts(o.facts);
  co.progress = [](const std::string& s) { std::fprintf(stderr, "calibrate: %s\n", s.c_str()); };
  const Track track = LoadTrack(o.track);
  const ClipFitResult r = FitClip(track, o.track, co);
  std::cerr << ClipSummary(r);
  if (!r.fit.converged || r.fit.fitted_cameras.empty()) {
    std::cerr << "aerofit calibrate: the fit did not converge; no camera written\n";
    return 1;
  }
  CameraModel cam = r.fit.fitted_cameras.front();
  if (!o.name.empty()) cam.name = o.name;
  nlohmann::json j = CameraJson(cam);
  // The camera's entries with sigmas and their covariance (report units:
  // px, m, degrees), beside the coefficient the flight gave.
  std::vector<int> idx;
  nlohmann::json names = nlohmann::json::array(), values = nlohmann::json::object();
  for (std::size_t k = 0; k < r.fit.parameters.size(); ++k) {
    const FitParameter& p = r.fit.parameters[k];
    if (!p.camera) continue;
    idx.push_back(static_cast<int>(k));
    const std::string entry = p.name.substr(p.name.rfind('.') + 1);
    names.push_back(entry);
    values[entry] = {{"value", p.value}, {"sigma", p.sigma_scaled}};
  }
  nlohmann::json cov = nlohmann::json::array();
  for (int a : idx) {
    nlohmann::json row = nlohmann::json::array();
    for (int b : idx) {
      const bool have = r.fit.correlation.rows() > std::max(a, b);
      row.push_back(have ? r.fit.correlation(a, b) * r.fit.parameters[a].sigma_scaled *
                               r.fit.parameters[b].sigma_scaled
                         : 0.0);
    }
    cov.push_back(row);
  }
  j["_calibration"] = {
      {"method", "flight of a ball of known diameter (aerofit calibrate --track)"},
      {"track", o.track},
      {"diameter", o.diameter},
      {"frames_used", {r.first_frame, r.last_frame}},
      {"rms_px", r.fit.flight_residuals.empty() ? 0.0 : r.fit.flight_residuals.front().rms_pixels},
      {"chi2_reduced", r.fit.chi2_reduced},
      {"entries", values},
      {"covariance",
       {{"entries", names},
        {"matrix", cov},
        {"units", "px, m and degrees; scaled by sqrt(chi2_reduced) when > 1"}}},
      {"warnings", r.warnings}};
  WriteFileAtomically(o.out, j.dump(2) + "\n");
  return 0;
}

nlohmann::json Output(const CameraModel& cam, const std::string& method,
                      const CalibrationResult& r) {
  nlohmann::json j = CameraJson(cam);
  j["_calibration"] = {{"method", method},
                       {"rms_px", r.rms_px},
                       {"views_used", r.views_used},
                       {"views_tried", r.views_tried}};
  return j;
}

int RunCalibrate(const CalibrateOptions& o) {
  CheckWritableDirectory(o.out, "--out");

  if (!o.track.empty()) {
    if (!o.input.empty() || !o.points.empty() || !o.plane.empty()) {
      throw InputError(
          "--track is a calibration of its own: give it without images, --points or --plane");
    }
    return CalibrateFromTrack(o);
  }
  if (!o.facts.vertical.empty() || !o.facts.horizon.empty() || !o.facts.plane_points.empty()) {
    throw InputError("--vertical, --horizon and --plane-points are facts for --track");
  }
  const int modes = !o.input.empty() + !o.points.empty() + !o.plane.empty();
  if (modes == 0 && !o.intrinsics.empty()) {
    // A camera file (OpenCV's YAML/XML) rewritten as aerofit.camera/1, which
    // a build without the vision component reads too.
    CameraModel cam = LoadCamera(o.intrinsics);
    if (!o.name.empty()) cam.name = o.name;
    std::fprintf(stderr, "%s: camera %s, %dx%d, fx %.2f fy %.2f; written as aerofit.camera/1\n",
                 o.intrinsics.c_str(), cam.name.c_str(), cam.width, cam.height, cam.K(0, 0),
                 cam.K(1, 1));
    WriteFileAtomically(o.out, CameraJson(cam).dump(2) + "\n");
    return 0;
  }
  if (modes != 1) {
    throw InputError(
        "give one of: IMAGES_OR_VIDEO (chessboard), --points FILE (pose), "
        "--plane FILE (flight plane), or --intrinsics FILE alone (convert)");
  }
  CalibrationResult r;
  std::string method;
  if (!o.input.empty()) {
    if (!(o.square > 0)) throw InputError("--square: give the chessboard square size in metres");
    ChessboardOptions co;
    co.inner_corners = ParseBoardSize(o.board);
    co.square_m = o.square;
    co.max_views = o.max_views;
    co.max_rms_px = o.max_rms;
    VideoSourceOptions vo;
    // Image sets need no frame rate; any positive one will do.
    vo.fps = o.fps > 0 ? o.fps : 0.0;
    std::unique_ptr<VideoSource> source;
    try {
      source = VideoSource::Open(o.input, vo);
    } catch (const InputError&) {
      if (vo.fps > 0) throw;
      vo.fps = 1.0;  // an image directory or pattern: times do not matter
      source = VideoSource::Open(o.input, vo);
    }
    ProgressBar bar("calibrate");
    r = CalibrateFromChessboard(source.get(), co, [&](int d, int n) { bar.Update(d, n); });
    bar.Finish();
    method = "chessboard " + o.board;
    std::fprintf(stderr,
                 "%s: chessboard %s found in %d of %d views; reprojection RMS %.3f px; "
                 "fx %.2f fy %.2f cx %.2f cy %.2f; k1 %.4f k2 %.4f p1 %.5f p2 %.5f k3 %.4f "
                 "(pose not set: R = I, t = 0; pose it with --points)\n",
                 o.input.c_str(), o.board.c_str(), r.views_used, r.views_tried, r.rms_px,
                 r.camera.K(0, 0), r.camera.K(1, 1), r.camera.K(0, 2), r.camera.K(1, 2),
                 r.camera.dist[0], r.camera.dist[1], r.camera.dist[2], r.camera.dist[3],
                 r.camera.dist[4]);
  } else if (!o.points.empty()) {
    if (o.intrinsics.empty()) throw InputError("--points needs --intrinsics camera.json");
    const CameraModel intr = LoadCamera(o.intrinsics);
    r = EstimatePose(intr, LoadPosePoints(o.points));
    method = "pose from points";
    std::fprintf(stderr, "%s: pose from %zu points; reprojection RMS %.3f px\n", o.points.c_str(),
                 r.view_rms_px.size(), r.rms_px);
  } else {
    FlightPlaneOptions fo;
    fo.plane_y = o.plane_y;
    if (!o.intrinsics.empty()) fo.intrinsics = LoadCamera(o.intrinsics);
    if (!o.size.empty()) ParseImageSize(o.size, &fo.width, &fo.height);
    if (o.focal > 0) fo.focal_px = o.focal;
    if (o.distance > 0) fo.distance_m = o.distance;
    r = FlightPlaneCamera(LoadPosePoints(o.plane), fo);
    method = "flight plane";
    std::fprintf(stderr,
                 "%s: flight-plane camera from %zu points; focal %.1f px; reprojection RMS "
                 "%.3f px\n",
                 o.plane.c_str(), r.view_rms_px.size(), r.camera.K(0, 0), r.rms_px);
  }
  if (!o.name.empty()) r.camera.name = o.name;
  WriteFileAtomically(o.out, Output(r.camera, method, r).dump(2) + "\n");
  return 0;
}

const bool calibrate_registered = RegisterCommand(
    {"calibrate", [](CLI::App* sub) -> std::function<int()> {
       auto o = std::make_shared<CalibrateOptions>();
       sub->footer(
           "Examples (the pose of a camera from surveyed points in its view):\n"
           "  aerofit calibrate --points vision/examples/side_points.json --intrinsics "
           "vision/examples/side_camera.json --out camera.json\n"
           "  aerofit calibrate --plane vision/examples/side_points.json --size 1280x720 "
           "--distance 10 --out camera.json\n"
           "With your own chessboard images (9x6 inner corners, 25 mm squares):\n"
           "  aerofit calibrate board_images/ --board 9x6 --square 0.025 --out intrinsics.json\n"
           "An OpenCV camera file (calibrateCamera's YAML/XML) rewritten as aerofit.camera/1, "
           "which a build without the vision component reads too:\n"
           "  aerofit calibrate --intrinsics my_camera.yml --out camera.json\n"
           "IMAGES_OR_VIDEO: a directory of images, a pattern (img_%02d.png) or a video.\n"
           "Points files (aerofit.pose_points/1): {\"format\": \"aerofit.pose_points/1\", "
           "\"points\": [{\"world\": [x, y, z], \"pixel\": [u, v]}, ...]}; for --plane every "
           "point has y = --plane-y.");
       sub->add_option("images", o->input, "Chessboard images (directory or pattern) or video");
       sub->add_option("--board", o->board, "Inner corners per row x per column (default 9x6)");
       sub->add_option("--square", o->square, "Chessboard square size [m]");
       sub->add_option("--out", o->out, "Camera JSON (aerofit.camera/1; - for stdout)");
       sub->add_option("--points", o->points, "World points with pixels: the pose");
       sub->add_option("--plane", o->plane, "Points of the flight plane with pixels");
       sub->add_option("--intrinsics", o->intrinsics,
                       "Camera file giving K and dist (alone: the camera file to convert)");
       sub->add_option("--size", o->size, "Image size WxH (flight plane without intrinsics)");
       sub->add_option("--focal", o->focal, "Focal length [px] (flight plane)");
       sub->add_option("--distance", o->distance,
                       "Camera distance to the flight plane [m] (square-on views)");
       sub->add_option("--plane-y", o->plane_y, "The flight plane y = Y [m] (default 0)");
       sub->add_option("--name", o->name, "Camera name in the output");
       sub->add_option("--track", o->track,
                       "A ball's track (aerofit.track/1): the camera from its flight");
       sub->add_option("--diameter", o->diameter, "The ball's diameter [m] (--track)");
       sub->add_option("--frames", o->frames, "A-B: the track's frames to use (--track)");
       sub->add_option("--hfov", o->hfov,
                       "Focal prior's horizontal field of view, degrees (--track; 65)");
       AddSceneFactOptions(sub, &o->facts);
       sub->add_option("--fps", o->fps, "Frame rate of an image sequence (not needed)");
       sub->add_option("--max-views", o->max_views, "Views used at most (default 40)");
       sub->add_option("--max-rms", o->max_rms,
                       "Reprojection RMS [px] above which calibration failed (default 2)");
       return [o] { return RunCalibrate(*o); };
     }});

}  // namespace
}  // namespace aerofit::cli
