// aerofit video CLIP --diameter D [--mass M] [--ball NAME] [--frames A-B]
//     [--fps F] [--camera FILE | --focal PX] [--out fit.json] [--plot fit.png]
//
// One phone clip of a ball to its coefficients, nothing surveyed: track,
// take the free-flight arc, guess the camera from the flight, fit
// (fit/clip_fit.h). CLIP is a video, or a track file (aerofit.track/1)
// already made by `aerofit track`.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "aerofit/core/atomic_file.h"
#include "aerofit/core/error.h"
#include "aerofit/fit/clip_fit.h"
#include "aerofit/vision/camera_file.h"
#include "aerofit/vision/colour_model.h"
#include "aerofit/vision/progress_bar.h"
#include "aerofit/vision/tracker.h"
#include "aerofit/vision/video_source.h"
#include "command.h"
#include "support/fit_plot.h"
#include "support/output_paths.h"
#include "support/scene_fact_options.h"

namespace aerofit::cli {
namespace {

struct VideoCommandOptions {
  std::string clip;
  double diameter = 0.0, mass = 0.0, fps = 0.0, focal = 0.0, hfov = 65.0, rho = 1.2;
  bool diameter_given = false, mass_given = false, fps_given = false, focal_given = false;
  std::string ball, frames, camera, colour, seed;
  std::string window = "on";
  std::string out = "-", plot, track_out;
  bool free_g = false, free_cm = false, no_cm = false, free_plane = false;
  SceneFactOptions facts;
};

bool IsTrackFile(const std::string& path) {
  return path.size() >= 5 && path.substr(path.size() - 5) == ".json";
}

// The plot: a frame from the middle of the arc with the detections (green)
// and the fitted path (red) drawn on it, above the residual panels.
void WriteVideoPlot(const std::string& path, const ClipFitResult& r, VideoSource* source) {
  WriteWithTemporary(path, [&](const std::string& tmp) {
    const std::string panels = tmp + ".panels.png";
    WriteFitPlot(panels, r.fit, "aerofit video: residuals per frame");
    cv::Mat below = cv::imread(panels);
    std::filesystem::remove(panels);
    cv::Mat picture = below;
    if (source != nullptr && !r.fit.flight_residuals.empty()) {
      const int middle = (r.first_frame + r.last_frame) / 2;
      source->Rewind();
      VideoFrame frame;
      cv::Mat image;
      while (source->Read(&frame)) {
        if (frame.index >= middle) {
          image = frame.image.clone();
          break;
        }
      }
      if (!image.empty()) {
        std::vector<cv::Point> model;
        for (const PixelResidualOfFrame& px : r.fit.flight_residuals.front().frames) {
          cv::circle(image, cv::Point2d(px.uv[0], px.uv[1]), 3, cv::Scalar(0, 200, 0), 1,
                     cv::LINE_AA);
          model.emplace_back(cvRound(px.uv[0] + px.du), cvRound(px.uv[1] + px.dv));
        }
        cv::polylines(image, model, false, cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
        cv::putText(image, "green: detections, red: fitted path", cv::Point(10, 20),
                    cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
        if (image.cols != below.cols) {
          const double s = double(below.cols) / image.cols;
          cv::resize(image, image, cv::Size(below.cols, cvRound(image.rows * s)));
        }
        cv::vconcat(image, below, picture);
      }
    }
    if (!cv::imwrite(tmp, picture)) throw InputError("--plot " + path + ": cannot write");
  });
}

int RunVideo(const VideoCommandOptions& o) {
  CheckWritableDirectory(o.out, "--out");
  CheckWritableDirectory(o.plot, "--plot");
  CheckWritableDirectory(o.track_out, "--track-out");
  ClipFitOptions co;
  if (!o.ball.empty()) {
    const BallPreset* p = FindBallPreset(o.ball);
    if (p == nullptr) {
      std::string known;
      for (const BallPreset& b : BallPresets())
        known += std::string(known.empty() ? "" : ", ") + b.name;
      throw InputError("--ball " + o.ball + ": no such preset (known: " + known + ")");
    }
    co.diameter = p->diameter;
    co.mass = p->mass;
  }
  if (o.diameter_given) co.diameter = o.diameter;
  if (o.mass_given) co.mass = o.mass;
  if (!o.diameter_given && o.ball.empty()) {
    throw InputError("--diameter (or --ball) is required: the ball's diameter in metres");
  }
  if (o.diameter_given && !(o.diameter > 0)) {
    throw InputError("--diameter " + std::to_string(o.diameter) + ": must be positive (metres)");
  }
  if (o.mass_given && !(o.mass > 0)) {
    throw InputError("--mass " + std::to_string(o.mass) + ": must be positive (kilograms)");
  }
  if (o.fps_given && !(o.fps > 0)) throw InputError("--fps: the frame rate must be positive");
  if (o.focal_given && !(o.focal > 0)) throw InputError("--focal: must be positive (pixels)");
  if (!(o.hfov > 1 && o.hfov < 179)) throw InputError("--hfov: degrees, between 1 and 179");
  if (!(o.rho > 0)) throw InputError("--rho: the air density must be positive");
  if (o.free_cm && o.no_cm) throw InputError("--free-cm and --no-cm exclude each other");
  if (o.window != "on" && o.window != "off") {
    throw InputError("--window '" + o.window + "': expected on or off");
  }
  if (!o.frames.empty()) co.frames = ParseFrameRange(o.frames, "--frames");
  if (o.focal_given) co.focal_px = o.focal;
  if (!o.camera.empty()) co.camera = LoadCamera(o.camera);
  if (o.free_cm) co.free_cm = true;
  if (o.no_cm) co.free_cm = false;
  co.hfov_deg = o.hfov;
  co.rho = o.rho;
  co.free_gravity = o.free_g;
  co.free_plane = o.free_plane;
  co.scene_facts = ParseSceneFacts(o.facts);
  if (o.free_plane && o.camera.empty()) throw InputError("--free-plane needs --camera");
  co.progress = [](const std::string& s) { std::fprintf(stderr, "video: %s\n", s.c_str()); };

  Track track;
  std::unique_ptr<VideoSource> source;
  if (IsTrackFile(o.clip)) {
    track = LoadTrack(o.clip);
  } else {
    VideoSourceOptions vo;
    vo.fps = o.fps_given ? o.fps : 0.0;
    source = VideoSource::Open(o.clip, vo);
    TrackerOptions to;
    if (!o.seed.empty()) to.seed = ParseSeedRegion(o.seed);
    if (!o.colour.empty()) to.detector.colour = ColourModel::Parse(o.colour);
    to.frames = co.frames;  // track only those (exit 2 outside the clip)
    to.window = o.window == "on";
    ProgressBar bar("track");
    try {
      track = TrackVideo(source.get(), to, [&](int d, int n) { bar.Update(d, n); });
    } catch (const WorkError& e) {
      throw InputError(o.clip + ": no flying object found in the clip (" + e.what() + ")");
    }
    track.video = o.clip;
  }
  if (co.camera && co.camera->width > 0 &&
      (co.camera->width != track.width || co.camera->height != track.height)) {
    throw InputError(o.camera + ": the camera is " + std::to_string(co.camera->width) + "x" +
                     std::to_string(co.camera->height) + " but the clip is " +
                     std::to_string(track.width) + "x" + std::to_string(track.height));
  }
  const ClipFitResult r = FitClip(track, o.clip, co);
  std::cerr << ClipSummary(r);
  if (!r.fit.converged) {
    std::cerr << "aerofit video: the fit did not converge; no result written\n";
    return 1;
  }
  if (!r.cd_determined) {
    std::cerr << "aerofit video: this clip does not determine cd (see the warning above); no "
                 "result written\n";
    return 1;
  }
  // Every output is computed before any is written.
  if (!o.track_out.empty()) WriteFileAtomically(o.track_out, TrackJson(track).dump(1) + "\n");
  if (!o.plot.empty()) WriteVideoPlot(o.plot, r, source.get());
  WriteFileAtomically(o.out, r.report.dump(2) + "\n");
  return 0;
}

const bool video_registered = RegisterCommand(
    {"video", [](CLI::App* sub) -> std::function<int()> {
       auto o = std::make_shared<VideoCommandOptions>();
       sub->footer(
           "Example (render a basketball lob as a phone would film it, then fit it with\n"
           "nothing calibrated):\n"
           "  aerofit render vision/examples/basketball_throw.json --camera "
           "vision/examples/side_camera.json --out lob.mp4 --fps 30\n"
           "  aerofit video lob.mp4 --ball basketball --out lob_fit.json --plot lob_fit.png\n"
           "The camera starts square on to the flight with a typical phone's focal length\n"
           "(horizontal field of view --hfov, 20% prior) and is fitted with the launch;\n"
           "cm is freed only when the clip determines it. Presets: basketball, soccer,\n"
           "volleyball, tennis, table-tennis, baseball (docs/FORMATS.md gives the sources).");
       sub->add_option("clip", o->clip, "Video file, or a track file (aerofit.track/1, .json)")
           ->required();
       sub->add_option("--diameter", o->diameter, "The ball's diameter [m]")
           ->each([o](const std::string&) { o->diameter_given = true; });
       sub->add_option("--mass", o->mass, "The ball's mass [kg] (absent: unknown)")
           ->each([o](const std::string&) { o->mass_given = true; });
       sub->add_option("--ball", o->ball, "A preset's diameter and mass");
       sub->add_option("--frames", o->frames, "A-B: the video frames to use (inclusive)");
       sub->add_option("--fps", o->fps, "Frame rate: times become frame / fps")
           ->each([o](const std::string&) { o->fps_given = true; });
       sub->add_option("--camera", o->camera,
                       "A calibrated camera, held fixed; its plane y = 0 is the flight's");
       sub->add_flag("--free-plane", o->free_plane,
                     "With --camera: the flight plane is unknown (fit y0 and heading)");
       sub->add_option("--focal", o->focal, "A known focal length [px] instead of the prior")
           ->each([o](const std::string&) { o->focal_given = true; });
       sub->add_option("--hfov", o->hfov, "The focal prior's horizontal field of view (65 deg)");
       sub->add_option("--rho", o->rho, "Air density [kg/m^3] (1.2)");
       sub->add_flag("--free-g", o->free_g, "Fit gravity too (a consistency check)");
       sub->add_flag("--free-cm", o->free_cm, "Always fit cm");
       sub->add_flag("--no-cm", o->no_cm, "Never fit cm");
       AddSceneFactOptions(sub, &o->facts);
       sub->add_option("--colour,--color", o->colour, "The ball's colour (see aerofit track)");
       sub->add_option("--seed", o->seed, "x,y,w,h: the region of the first detection");
       sub->add_option("--window", o->window, "on|off: the tracker's search windows (see track)");
       sub->add_option("--out", o->out, "Fit result JSON (aerofit.fit/1 with \"clip\"; - stdout)");
       sub->add_option("--plot", o->plot, "PNG: a frame with the path, and the residuals");
       sub->add_option("--track-out", o->track_out, "Also write the track (aerofit.track/1)");
       return [o] { return RunVideo(*o); };
     }});

}  // namespace
}  // namespace aerofit::cli
