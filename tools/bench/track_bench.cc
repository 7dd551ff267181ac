// Tracking speed on one core: frames per second of detection + association
// (the tracker's per-frame work; decoding excluded) on rendered clips of a
// ball with distractors, 1280x720 and 1920x1080.
//
//   build/tools/aerofit_bench --benchmark_filter=TrackFrames
//
// BM_TrackFrames as `aerofit track` (search windows once the ball is found,
// tracker.h); BM_TrackFramesWholeFrames with TrackerOptions::window off.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>

#include "aerofit/camera/camera_model.h"
#include "aerofit/core/scenario.h"
#include "aerofit/vision/background_model.h"
#include "aerofit/vision/blob_detector.h"
#include "aerofit/vision/renderer.h"
#include "aerofit/vision/tracker.h"

namespace aerofit {
namespace {

struct Clip {
  std::vector<cv::Mat> frames;
  cv::Mat background;
};

// Renders the clip once per size (noise 2, motion blur, distractors).
const Clip& ClipOf(int width, int height) {
  static std::map<int, Clip> clips;
  auto it = clips.find(width);
  if (it != clips.end()) return it->second;
  const std::string dir = (std::filesystem::temp_directory_path() / "aerofit_track_bench").string();
  std::filesystem::create_directories(dir);
  const std::string scenario_file = dir + "/ball.json";
  std::ofstream(scenario_file) << R"({"format": "aerofit.scenario/1", "name": "ball",
    "body": {"kind": "sphere", "radius": 0.11, "mass": 0.43, "n_lat": 12, "n_lon": 16},
    "coefficients": {"cd": 0.1, "cm": 0.0},
    "launch": {"speed": 11, "pitch_deg": 58, "height": 1.0},
    "event": {"kind": "ground"}, "samples": {"rate_hz": 27}})";
  const Scenario scenario = LoadScenario(scenario_file);
  std::filesystem::remove_all(dir);
  const double f = 1050.0 * width / 1280.0;
  CameraModel cam;
  cam.width = width;
  cam.height = height;
  cam.K << f, 0, (width - 1) / 2.0, 0, f, (height - 1) / 2.0, 0, 0, 1;
  cam.R << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  cam.t = Eigen::Vector3d(-5.5, 2.9, 10);
  RenderOptions ro;
  ro.distractor = true;
  const ClipRenderer renderer(scenario, cam, ro);
  Clip clip;
  for (int k = 0; k < renderer.frame_count(); ++k)
    clip.frames.push_back(renderer.Render(k, nullptr));
  std::vector<cv::Mat> samples;
  for (std::size_t k = 0; k < clip.frames.size(); k += 2) samples.push_back(clip.frames[k]);
  clip.background = MedianImage(samples);
  return clips.emplace(width, std::move(clip)).first->second;
}

void TrackFrames(benchmark::State& state, bool window) {
  cv::setNumThreads(1);
  const int width = static_cast<int>(state.range(0)), height = static_cast<int>(state.range(1));
  const Clip& clip = ClipOf(width, height);
  std::int64_t frames = 0;
  int detected = 0, windowed = 0;
  for (auto _ : state) {
    state.PauseTiming();
    // As TrackVideo: the edge radius fitted for the track's candidates only,
    // in Result (timed).
    BlobDetectorOptions detector_options;
    detector_options.defer_edge_fit = true;
    BlobDetector detector(detector_options, clip.background);
    TrackerOptions options;
    options.window = window;
    Tracker tracker(options, clip.background.size());
    state.ResumeTiming();
    for (std::size_t k = 0; k < clip.frames.size(); ++k) {
      DetectAndTrack(&detector, &tracker, clip.frames[k], static_cast<int>(k), k / 27.0);
    }
    frames += static_cast<std::int64_t>(clip.frames.size());
    detected = tracker.Result("bench", 27).CountStatus(TrackStatus::kDetected);
    windowed = tracker.windowed_frames();
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["detected"] = detected;
  state.counters["windowed"] = windowed;  // frames searched in windows only
  state.counters["frames"] = static_cast<double>(clip.frames.size());
}
void BM_TrackFrames(benchmark::State& state) { TrackFrames(state, true); }
void BM_TrackFramesWholeFrames(benchmark::State& state) { TrackFrames(state, false); }

// CPU time: the figure is per core, whatever else the machine runs.
BENCHMARK(BM_TrackFramesWholeFrames)
    ->Args({1280, 720})
    ->Args({1920, 1080})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrackFrames)->Args({1280, 720})->Args({1920, 1080})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace aerofit
