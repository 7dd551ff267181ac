// aerofit render SCENARIO.json --camera camera.json --out clip.avi
//     [--truth truth.json] [--noise 2] [--exposure S] [--distractor]
//     [--size 1280x720] [--fps 27] [--seed N] [--tail S]
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "aerofit/core/atomic_file.h"
#include "aerofit/core/error.h"
#include "aerofit/core/scenario.h"
#include "aerofit/vision/camera_file.h"
#include "aerofit/vision/ground_truth.h"
#include "aerofit/vision/progress_bar.h"
#include "aerofit/vision/renderer.h"
#include "aerofit/vision/video_sink.h"
#include "command.h"
#include "support/output_paths.h"
#include "support/size_option.h"

namespace aerofit::cli {
namespace {

struct RenderCommandOptions {
  std::string scenario;
  std::string camera;
  std::string out;
  std::string truth;
  std::string size;
  double noise = 2.0;
  double exposure = -1.0;
  double fps = 0.0;
  bool distractor = false;
  int seed = 1;
  double tail = 0.0;
};

int RunRender(const RenderCommandOptions& o) {
  if (!VideoSink::IsVideoExtension(o.out)) {
    throw InputError("--out " + o.out + ": expected a video file (.avi, .mp4, .mov, .mkv)");
  }
  CheckWritableDirectory(o.out, "--out");
  if (!o.truth.empty()) CheckWritableDirectory(o.truth, "--truth");
  const Scenario scenario = LoadScenario(o.scenario);
  CameraModel camera = LoadCamera(o.camera);
  if (!o.size.empty()) {
    int w = 0, h = 0;
    ParseImageSize(o.size, &w, &h);
    if (camera.width > 0 && (camera.width != w || camera.height != h)) {
      throw InputError("--size " + o.size + ": the camera " + o.camera + " is " +
                       std::to_string(camera.width) + "x" + std::to_string(camera.height));
    }
    camera.width = w;
    camera.height = h;
  } else if (camera.width <= 0) {
    camera.width = 1280;
    camera.height = 720;
  }
  RenderOptions ro;
  ro.fps = o.fps > 0 ? o.fps : (scenario.sample_rate_hz > 0 ? scenario.sample_rate_hz : 27.0);
  if (o.fps < 0) throw InputError("--fps must be positive");
  ro.exposure = o.exposure;
  ro.noise_sigma = o.noise;
  ro.distractor = o.distractor;
  ro.seed = static_cast<std::uint64_t>(o.seed);
  ro.tail_seconds = o.tail;
  const ClipRenderer renderer(scenario, camera, ro);
  GroundTruth truth;
  {
    ProgressBar bar("render");
    WriteWithTemporary(o.out, [&](const std::string& tmp) {
      truth =
          RenderClip(renderer, tmp, o.out, [&](int done, int total) { bar.Update(done, total); });
    });
  }
  if (!o.truth.empty()) WriteFileAtomically(o.truth, GroundTruthJson(truth).dump(1) + "\n");
  int visible = 0;
  double r = 0.0;
  for (const TruthFrame& f : truth.frames) {
    visible += f.visible;
    r = std::max(r, f.radius_px);
  }
  std::fprintf(stderr,
               "%s: %d frames, %dx%d at %g fps; exposure %.1f ms (%d sub-frames), noise "
               "sigma %g; %s visible in %d frames, up to %.1f px radius%s%s\n",
               o.out.c_str(), renderer.frame_count(), camera.width, camera.height, ro.fps,
               1000 * renderer.exposure(), renderer.subframes(), ro.noise_sigma,
               BodyKindName(scenario.body.kind), visible, r,
               o.distractor ? "; with distractors" : "",
               o.truth.empty() ? "" : ("; truth in " + o.truth).c_str());
  if (visible == 0) {
    std::fprintf(stderr, "  note: the object is never fully in view of %s\n", o.camera.c_str());
  }
  return 0;
}

const bool render_registered = RegisterCommand(
    {"render", [](CLI::App* sub) -> std::function<int()> {
       auto o = std::make_shared<RenderCommandOptions>();
       sub->footer(
           "Example:\n  aerofit render datasets/paper/F1.json --camera "
           "vision/examples/side_camera.json --out F1.avi --truth F1_truth.json --distractor\n"
           "Codecs by extension: .avi MJPG (recommended), .mp4/.mov mp4v, .mkv FFV1 "
           "(lossless).\n"
           "The frame rate is the scenario's samples.rate_hz unless --fps is given (27 if "
           "neither).");
       sub->add_option("scenario", o->scenario, "Scenario file (aerofit.scenario/1)")->required();
       sub->add_option("--camera", o->camera, "Camera file (aerofit.camera/1 or OpenCV YAML)")
           ->required();
       sub->add_option("--out", o->out, "Video file to write")->required();
       sub->add_option("--truth", o->truth,
                       "Ground truth JSON: the true pixel position in every frame");
       sub->add_option("--noise", o->noise, "Sensor noise sigma, grey levels (default 2)");
       sub->add_option("--exposure", o->exposure,
                       "Exposure time in s for motion blur (default half the frame "
                       "interval; 0 for none)");
       sub->add_flag("--distractor", o->distractor,
                     "Add a person walking and a bird crossing the sky");
       sub->add_option("--size", o->size, "Image size WxH when the camera has none (1280x720)");
       sub->add_option("--fps", o->fps, "Frame rate");
       sub->add_option("--seed", o->seed, "Random seed of backdrop, noise and distractors");
       sub->add_option("--tail", o->tail, "Seconds of video after the flight ends");
       return [o] { return RunRender(*o); };
     }});

}  // namespace
}  // namespace aerofit::cli
