// `aerofit video`'s work on one core: a 2 s basketball lob rendered once to a
// 1280x720 30 fps mp4, then tracked from the file and fitted with nothing
// calibrated (FitClip: cd with and without cm, the launch and the camera as
// nuisances). The reference in the same run is decoding the same file
// alone, so the ratio holds across machines.
//
//   build/tools/aerofit_bench --benchmark_filter=Video
//
// BM_TrackFromFile: `aerofit track`'s work (TrackVideo, OpenCV's default
// threads, as the program runs) on that file against decoding it once,
// both in each iteration, wall-clock: the counter `ratio` is the tracking
// time over the decoding time (docs/PERFORMANCE.md).
//
//   build/tools/aerofit_bench --benchmark_filter=TrackFromFile
//
// BM_TrackFromFileWholeFrames: the same with TrackerOptions::window off
// (every frame searched whole: `aerofit track --window off`); the NoCache
// variants with TrackerOptions::frame_cache_mb = 0 (every frame decoded
// twice).
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <opencv2/core.hpp>
#include <thread>

#include "aerofit/core/scenario.h"
#include "aerofit/fit/clip_fit.h"
#include "aerofit/vision/camera_file.h"
#include "aerofit/vision/renderer.h"
#include "aerofit/vision/tracker.h"
#include "aerofit/vision/video_sink.h"
#include "aerofit/vision/video_source.h"
#include "cpu_clock.h"

namespace aerofit {
namespace {

const std::string& LobClip() {
  static const std::string path = [] {
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / "aerofit_video_bench";
    std::filesystem::create_directories(dir);
    const std::string file = (dir / "lob.mp4").string();
    const std::string examples = std::string(AEROFIT_SOURCE_DIR) + "/vision/examples/";
    const Scenario s = LoadScenario(examples + "basketball_throw.json");
    const CameraModel cam = LoadCamera(examples + "side_camera.json");
    RenderOptions ro;
    ro.fps = 30;
    ro.tail_seconds = 0.1;
    const ClipRenderer renderer(s, cam, ro);
    VideoSink sink(file, ro.fps, cv::Size(cam.width, cam.height));
    for (int k = 0; k < renderer.frame_count(); ++k) sink.Write(renderer.Render(k, nullptr));
    sink.Close();
    return file;
  }();
  return path;
}

void BM_VideoDecodeOnly(benchmark::State& state) {
  cv::setNumThreads(1);
  const std::string& clip = LobClip();
  int frames = 0;
  for (auto _ : state) {
    auto source = VideoSource::Open(clip);
    VideoFrame f;
    frames = 0;
    while (source->Read(&f)) ++frames;
  }
  state.counters["frames"] = frames;
}
BENCHMARK(BM_VideoDecodeOnly)->Unit(benchmark::kMillisecond);

void BM_VideoTrackAndFit(benchmark::State& state) {
  cv::setNumThreads(1);
  const std::string& clip = LobClip();
  ClipFitOptions o;
  o.diameter = 0.2434;
  o.mass = 0.6085;
  double cd = 0;
  for (auto _ : state) {
    auto source = VideoSource::Open(clip);
    const Track track = TrackVideo(source.get(), TrackerOptions{});
    const ClipFitResult r = FitClip(track, clip, o);
    cd = r.fit.coefficients.begin()->second[0];
  }
  state.counters["cd"] = cd;
}
BENCHMARK(BM_VideoTrackAndFit)->Unit(benchmark::kMillisecond)->Iterations(3);

void TrackFromFile(benchmark::State& state, bool window, double frame_cache_mb = 1024) {
  cv::setNumThreads(-1);  // the default, as in the program
  const std::string& clip = LobClip();
  using Clock = std::chrono::steady_clock;
  double decode_s = 0, track_s = 0, decode_cpu_s = 0, track_cpu_s = 0;
  int frames = 0, detected = 0;
  for (auto _ : state) {
    const double c0 = ProcessCpuSeconds();
    const Clock::time_point t0 = Clock::now();
    {
      auto source = VideoSource::Open(clip);
      VideoFrame f;
      frames = 0;
      while (source->Read(&f)) ++frames;
    }
    const Clock::time_point t1 = Clock::now();
    const double c1 = ProcessCpuSeconds();
    {
      auto source = VideoSource::Open(clip);
      TrackerOptions options;
      options.window = window;
      options.frame_cache_mb = frame_cache_mb;
      const Track track = TrackVideo(source.get(), options);
      detected = track.CountStatus(TrackStatus::kDetected);
    }
    const Clock::time_point t2 = Clock::now();
    const double c2 = ProcessCpuSeconds();
    decode_s += std::chrono::duration<double>(t1 - t0).count();
    track_s += std::chrono::duration<double>(t2 - t1).count();
    decode_cpu_s += c1 - c0;
    track_cpu_s += c2 - c1;
  }
  const double runs = static_cast<double>(state.iterations());
  state.counters["decode_fps"] = frames * runs / decode_s;
  state.counters["track_fps"] = frames * runs / track_s;
  state.counters["ratio"] = track_s / decode_s;
  // The cores each used (CPU of all the process's threads over wall), and
  // the least ratio the tracking's CPU allows on this machine's cores:
  // tracking (its own decoding included) cannot take less wall time than
  // its CPU spread over every core.
  state.counters["decode_cores"] = decode_cpu_s / decode_s;
  state.counters["track_cores"] = track_cpu_s / track_s;
  state.counters["ratio_floor"] =
      track_cpu_s / (static_cast<double>(std::thread::hardware_concurrency()) * decode_s);
  state.counters["frames"] = frames;
  state.counters["detected"] = detected;
}
void BM_TrackFromFile(benchmark::State& state) { TrackFromFile(state, true); }
void BM_TrackFromFileWholeFrames(benchmark::State& state) { TrackFromFile(state, false); }
void BM_TrackFromFileNoCache(benchmark::State& state) { TrackFromFile(state, true, 0); }
void BM_TrackFromFileWholeFramesNoCache(benchmark::State& state) { TrackFromFile(state, false, 0); }
BENCHMARK(BM_TrackFromFileWholeFramesNoCache)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(5);
BENCHMARK(BM_TrackFromFileNoCache)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
BENCHMARK(BM_TrackFromFileWholeFrames)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
BENCHMARK(BM_TrackFromFile)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

}  // namespace
}  // namespace aerofit
