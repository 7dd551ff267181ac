// aerofit track VIDEO [--fps 27] [--camera camera.json] [--out track.json]
//     [--overlay montage.png|overlay.avi] [--seed x,y,w,h] [--colour SPEC]
//     [--radius MIN,MAX] [--max-missed N] [--frames A-B] [--window on|off]
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "aerofit/core/atomic_file.h"
#include "aerofit/core/error.h"
#include "aerofit/vision/camera_file.h"
#include "aerofit/vision/colour_model.h"
#include "aerofit/vision/overlay.h"
#include "aerofit/vision/progress_bar.h"
#include "aerofit/vision/tracker.h"
#include "aerofit/vision/video_sink.h"
#include "aerofit/vision/video_source.h"
#include "command.h"
#include "support/output_paths.h"

namespace aerofit::cli {
namespace {

struct TrackCommandOptions {
  std::string video;
  double fps = 0.0;
  bool fps_given = false;
  std::string camera;
  std::string out = "-";
  std::string overlay;
  std::string seed;
  std::string colour;
  std::string radius;
  int max_missed = 6;
  std::string frames;
  std::string window = "on";
  bool verbose = false;
};

void ParseRadius(const std::string& text, double* lo, double* hi) {
  std::stringstream in(text);
  char comma = 0;
  std::string rest;
  if (!(in >> *lo) || !(in >> comma) || comma != ',' || !(in >> *hi) || (in >> rest) ||
      !(*lo > 0) || !(*hi > *lo)) {
    throw InputError("--radius '" + text + "': expected MIN,MAX in pixels, 0 < MIN < MAX");
  }
}

bool IsImageFile(const std::string& path) {
  const std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
  return ext == ".png" || ext == ".jpg" || ext == "jpeg" || ext == ".PNG" || ext == ".JPG";
}

int RunTrack(const TrackCommandOptions& o) {
  CheckWritableDirectory(o.out, "--out");
  CheckWritableDirectory(o.overlay, "--overlay");

  if (o.fps_given && !(o.fps > 0)) {
    throw InputError("--fps " + std::to_string(o.fps) + ": the frame rate must be positive");
  }
  if (!o.overlay.empty() && !IsImageFile(o.overlay) && !VideoSink::IsVideoExtension(o.overlay)) {
    throw InputError("--overlay " + o.overlay +
                     ": expected a montage image (.png, .jpg) or a video (.avi, .mp4, .mkv)");
  }
  TrackerOptions to;
  if (!o.seed.empty()) to.seed = ParseSeedRegion(o.seed);
  if (!o.colour.empty()) to.detector.colour = ColourModel::Parse(o.colour);
  if (!o.radius.empty()) {
    double lo = 0, hi = 0;
    ParseRadius(o.radius, &lo, &hi);
    to.detector.min_radius_px = std::min(to.detector.min_radius_px, 0.5 * lo);
    to.detector.max_radius_px = 1.5 * hi;
    to.expected_radius_px = std::make_pair(lo, hi);
  }
  if (o.max_missed < 0) throw InputError("--max-missed must be >= 0");
  to.max_missed = o.max_missed;
  if (!o.frames.empty()) to.frames = ParseFrameRange(o.frames, "--frames");
  if (o.window != "on" && o.window != "off") {
    throw InputError("--window '" + o.window + "': expected on or off");
  }
  to.window = o.window == "on";
  VideoSourceOptions vo;
  vo.fps = o.fps_given ? o.fps : 0.0;
  auto source = VideoSource::Open(o.video, vo);
  if (!o.camera.empty()) {
    const CameraModel cam = LoadCamera(o.camera);
    if (cam.width > 0 && (cam.width != source->width() || cam.height != source->height())) {
      throw InputError(o.camera + ": the camera is " + std::to_string(cam.width) + "x" +
                       std::to_string(cam.height) + " but " + o.video + " is " +
                       std::to_string(source->width()) + "x" + std::to_string(source->height()));
    }
  }
  Track track;
  std::vector<TrackSummary> summaries;
  TrackNoise noise;
  {
    ProgressBar bar("track");
    track = TrackVideo(
        source.get(), to, [&](int d, int n) { bar.Update(d, n); }, &summaries, &noise);
  }
  if (o.verbose) {
    std::fprintf(stderr, "tracks (best first; * = the object's):\n");
    for (const TrackSummary& s : summaries) {
      std::fprintf(stderr,
                   " %c #%-4d frames %4d-%-4d %4d detections  score %7.2f  quality %.2f  "
                   "radius %5.1f px  path %6.1f px%s\n",
                   s.chosen ? '*' : ' ', s.id, s.first_frame, s.last_frame, s.detections, s.score,
                   s.mean_quality, s.mean_radius_px, s.extent_px, s.seeded ? "  (seeded)" : "");
    }
  }
  track.video = o.video;
  track.camera = o.camera;
  // Every output is computed before any is written.
  const std::string json = TrackJson(track).dump(1) + "\n";
  for (const std::string& w : track.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (!o.overlay.empty()) {
    if (IsImageFile(o.overlay)) {
      const Montage montage = Montage::Build(source.get(), track);
      montage.Save(o.overlay);
    } else {
      WriteWithTemporary(o.overlay, [&](const std::string& tmp) {
        WriteOverlayVideo(source.get(), track, tmp, o.overlay);
      });
    }
  }
  WriteFileAtomically(o.out, json);
  const int detected = track.CountStatus(TrackStatus::kDetected);
  const int predicted = track.CountStatus(TrackStatus::kPredicted);
  const int lost = track.CountStatus(TrackStatus::kLost);
  int first = -1, last = -1;
  std::vector<double> sigmas;
  for (const TrackFrame& f : track.frames) {
    if (f.status != TrackStatus::kDetected) continue;
    if (first < 0) first = f.frame;
    last = f.frame;
    sigmas.push_back(f.sigma_px);
  }
  std::nth_element(sigmas.begin(), sigmas.begin() + sigmas.size() / 2, sigmas.end());
  std::fprintf(stderr,
               "%s: %zu frames, %dx%d at %.4g fps (%s times); object detected in %d, "
               "predicted in %d, lost in %d; detected from frame %d to %d, median sigma "
               "%.3f px\n",
               o.video.c_str(), track.frames.size(), track.width, track.height, track.fps,
               track.time_source.c_str(), detected, predicted, lost, first, last,
               sigmas[sigmas.size() / 2]);
  if (noise.predictions > 0) {
    std::fprintf(stderr,
                 "  sigmas: the detector's median %.3f px; the track's scatter about its smooth "
                 "path %.3f px per axis (%d detections): %.3f px added; radius %.3f px, "
                 "scatter %.3f px: %.3f px added (docs/TRACKING.md)\n",
                 noise.median_sigma_px, noise.scatter_px, noise.predictions, noise.extra_px,
                 noise.radius_median_sigma_px, noise.radius_scatter_px, noise.radius_extra_px);
  }
  const TrackArc* longest = LongestFreeArc(track);
  for (const TrackArc& a : track.arcs) {
    int n = 0, contacts = 0;
    for (const TrackFrame& f : track.frames) {
      if (f.arc != a.index) continue;
      n += f.status == TrackStatus::kDetected;
      contacts += f.contact;
    }
    std::fprintf(stderr, "  arc %d: frames %d-%d, %d detected, ends: %s%s%s\n", a.index,
                 a.first_frame, a.last_frame, n, a.ends.c_str(),
                 contacts > 0 ? (" (" + std::to_string(contacts) + " straddling it)").c_str() : "",
                 &a == longest ? "  <- the longest free arc" : "");
  }
  return 0;
}

const bool track_registered = RegisterCommand(
    {"track", [](CLI::App* sub) -> std::function<int()> {
       auto o = std::make_shared<TrackCommandOptions>();
       sub->footer(
           "Example (render a clip, then track it):\n"
           "  aerofit render datasets/paper/F1.json --camera vision/examples/side_camera.json "
           "--out F1.avi\n"
           "  aerofit track F1.avi --camera vision/examples/side_camera.json --out F1_track.json "
           "--overlay F1_montage.png\n"
           "--colour takes hsv:H1-H2,S1-S2,V1-V2 (OpenCV HSV: H 0-179), rgb:R,G,B[,TOL] or "
           "#RRGGBB[,TOL].\n"
           "Frame times are the container's timestamps unless --fps is given.\n"
           "--frames A-B tracks only video frames A to B (inclusive, from 0); the track is split "
           "into free-flight arcs at impacts and contacts (docs/TRACKING.md).");
       sub->add_option("video", o->video,
                       "Video file, image-sequence pattern (img_%04d.png) or image directory")
           ->required();
       sub->add_option("--fps", o->fps, "Frame rate: times become frame / fps")
           ->each([o](const std::string&) { o->fps_given = true; });
       sub->add_option("--camera", o->camera, "Camera file, checked against the video size");
       sub->add_option("--out", o->out, "Track JSON (aerofit.track/1; - for stdout)");
       sub->add_option("--overlay", o->overlay,
                       "Montage PNG/JPG of the detections, or an overlay video");
       sub->add_option("--seed", o->seed, "x,y,w,h: the region of the first detection");
       sub->add_option("--colour,--color", o->colour, "The object's colour (see below)");
       sub->add_option("--radius", o->radius, "MIN,MAX: the object's image radius in px");
       sub->add_option("--max-missed", o->max_missed,
                       "Frames predicted before the track is given up (default 6)");
       sub->add_option("--frames", o->frames,
                       "A-B: track only these video frames (inclusive, from 0)");
       sub->add_option("--window", o->window,
                       "on|off: once the object is found, search only windows around the "
                       "tracks' predictions, the whole frame every 16 frames (default on)");
       sub->add_flag("--verbose", o->verbose, "List every track followed, the object's marked");
       return [o] { return RunTrack(*o); };
     }});

}  // namespace
}  // namespace aerofit::cli
