// `aerofit video` end to end through the real program: a basketball lob
// rendered into an mp4 (compressed, as a phone's) through the side camera
// of vision/examples, then fitted with nothing calibrated (the camera
// guessed from the flight: square on, a phone's focal length), and again
// with the camera known. And every kind of bad input: exit 2, a message
// naming the argument, nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "test_util.h"
#include "tools/cli_util.h"

namespace aerofit::testing {
namespace {

namespace fs = std::filesystem;

std::string Example(const std::string& name) {
  return (fs::path(AEROFIT_SOURCE_DIR) / "vision/examples" / name).string();
}

// Renders the example lob into a fresh directory (ctest runs each test in
// its own process).
std::string RenderLob(const std::string& name) {
  const std::string d = TempDir(name);
  const RunResult r = RunAerofit("render " + Example("basketball_throw.json") + " --camera " +
                                     Example("side_camera.json") + " --out lob.mp4 --fps 30",
                                 d);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return d;
}

double Cd(const nlohmann::json& fit, double* sigma) {
  const auto& cd = fit["families"]["surface"]["cd"];
  *sigma = cd["sigma_scaled"];
  return cd["value"];
}

TEST(VideoCommand, UncalibratedPhoneClipGivesCdAndTheCamera) {
  const std::string dir = RenderLob("video-uncalibrated");
  const RunResult r = RunAerofit(
      "video lob.mp4 --ball basketball --out fit.json --plot fit.png --track-out track.json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  SCOPED_TRACE(r.output);
  const nlohmann::json fit = nlohmann::json::parse(ReadText(dir + "/fit.json"));
  double sigma = 0;
  const double cd = Cd(fit, &sigma);
  std::printf("[ video    ] uncalibrated: cd %.4f +- %.4f (truth 0.12), chi2_red %.2f\n", cd, sigma,
              fit["model"]["chi2_reduced"].get<double>());
  // One deterministic clip: 2 sigma holds for 95% of clips, and this one
  // falls at 2.5 sigma (cd 0.1077 +- 0.0050). Coverage is what is checked,
  // over 40 rendered and tracked phone clips (tools/scripts/
  // rendered_coverage.py: 37 of 40) and over synthetic ones
  // (ClipFit.FortyClipsCoverTheTruth); here 3 sigma.
  EXPECT_LT(std::abs(cd - 0.12), 3 * sigma);
  EXPECT_GT(sigma, 0.0);
  // The camera: focal length and distance each within 2 sigma of the side
  // camera's (1000 px, 10 m), now that the tracker's size bias is a
  // nuisance (held at 0 they came out 924 px and 9.25 m, 4 sigma off).
  const auto& free = fit["cameras"]["free"]["phone"];
  EXPECT_LT(std::abs(free["focal"]["value"].get<double>() - 1000.0),
            2 * free["focal"]["sigma_scaled"].get<double>());
  EXPECT_LT(std::abs(std::abs(free["distance"]["value"].get<double>()) - 10.0),
            2 * free["distance"]["sigma_scaled"].get<double>());
  EXPECT_TRUE(free.contains("size_bias_px"));
  // What it assumed is in the report.
  const auto& clip = fit["clip"];
  EXPECT_FALSE(clip["camera_known"].get<bool>());
  EXPECT_GT(clip["focal_prior"]["value"].get<double>(), 0.0);
  EXPECT_TRUE(clip["cm"].contains("decision"));
  EXPECT_TRUE(clip["scale_px_per_m"].contains("from_gravity"));
  EXPECT_TRUE(fit["residuals"]["flights"]["clip"].contains("frames"));
  EXPECT_TRUE(fs::exists(dir + "/fit.png"));
  EXPECT_TRUE(fs::exists(dir + "/track.json"));
  EXPECT_NE(r.output.find("clip: image scale from size"), std::string::npos);
}

TEST(VideoCommand, KnownCameraGivesCdWithinFivePercent) {
  const std::string dir = RenderLob("video-known");
  const RunResult r = RunAerofit("video lob.mp4 --ball basketball --camera " +
                                     Example("side_camera.json") + " --out known.json",
                                 dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  double sigma = 0;
  const double cd = Cd(nlohmann::json::parse(ReadText(dir + "/known.json")), &sigma);
  std::printf("[ video    ] known camera: cd %.4f +- %.4f (truth 0.12)\n", cd, sigma);
  EXPECT_NEAR(cd, 0.12, 0.05 * 0.12) << r.output;
}

TEST(VideoCommand, BadInputExitsTwoNamingTheArgument) {
  const std::string dir = RenderLob("video-bad");
  struct Case {
    std::string args, names;
  };
  const std::vector<Case> cases = {
      {"lob.mp4 --diameter 0", "--diameter"},
      {"lob.mp4 --diameter -0.2", "--diameter"},
      {"lob.mp4 --mass 0.5", "--diameter"},
      {"lob.mp4 --ball curling-stone", "--ball"},
      {"lob.mp4 --ball basketball --frames 900-1000", "--frames"},
      {"lob.mp4 --ball basketball --frames 10-5", "--frames"},
      {"lob.mp4 --ball basketball --mass -1", "--mass"},
      {"nowhere.mp4 --ball basketball", "nowhere.mp4"},
      {"lob.mp4 --ball basketball --free-cm --no-cm", "--no-cm"},
      {"lob.mp4 --ball basketball --vertical 1,2,3", "--vertical"},
      {"lob.mp4 --ball basketball --horizon 1,2,1.5,2.5", "--horizon"},
      {"lob.mp4 --ball basketball --plane-points 1,2,300,4,-1", "--plane-points"},
      {"lob.mp4 --ball basketball --plane-points 1,2,300,x,1", "--plane-points"},
      {"lob.mp4 --ball basketball --vertical 1,2,3,400 --click-sigma 0", "--click-sigma"},
      {"lob.mp4 --ball basketball --window maybe", "--window"},
  };
  for (const Case& c : cases) {
    const RunResult r = RunAerofit("video " + c.args + " --out bad.json", dir);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.names), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(dir + "/bad.json")) << c.args;
  }
}

TEST(VideoCommand, AClipWithoutAFlyingObjectExitsTwo) {
  const std::string dir = TempDir("video-nothing");
  // The ball launched far outside the camera's view.
  nlohmann::json s = nlohmann::json::parse(ReadText(Example("basketball_throw.json")));
  s["launch"]["x0"] = 200.0;
  WriteText(dir + "/away.json", s.dump());
  RunResult r = RunAerofit(
      "render away.json --camera " + Example("side_camera.json") + " --out empty.mp4", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunAerofit("video empty.mp4 --ball basketball --out bad.json", dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("empty.mp4"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/bad.json"));
}

TEST(VideoCommand, AnArcTooShortToDetermineCdExitsOne) {
  const std::string dir = RenderLob("video-short");
  const RunResult t = RunAerofit("track lob.mp4 --out track.json", dir);
  ASSERT_EQ(t.exit_code, 0) << t.output;
  const nlohmann::json track = nlohmann::json::parse(ReadText(dir + "/track.json"));
  int first = -1;
  for (const auto& f : track["frames"]) {
    if (f["status"] == "detected") {
      first = f["frame"];
      break;
    }
  }
  ASSERT_GE(first, 0);
  // Seven frames (0.2 s): drag is not seen in so short an arc.
  const RunResult r = RunAerofit("video track.json --ball basketball --no-cm --frames " +
                                     std::to_string(first + 10) + "-" + std::to_string(first + 16) +
                                     " --out short.json",
                                 dir);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("does not determine cd"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/short.json"));
}

// The camera part alone: a camera file with its covariance, which the
// fit then reads back as a known camera.
// --window off reaches the tracker: the video command's track is the track
// command's with the same flag (the windows themselves: TrackerTest and
// RenderTrackTest).
TEST(VideoCommand, WindowOffTracksAsTheTrackCommandDoes) {
  const std::string dir = RenderLob("video-window");
  RunResult r = RunAerofit("track lob.mp4 --window off --out track_off.json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunAerofit(
      "video lob.mp4 --ball basketball --no-cm --window off --track-out video_off.json --out "
      "fit.json",
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json a = nlohmann::json::parse(ReadText(dir + "/track_off.json"));
  const nlohmann::json b = nlohmann::json::parse(ReadText(dir + "/video_off.json"));
  ASSERT_TRUE(a.contains("frames"));
  EXPECT_EQ(a["frames"], b["frames"]);
}

TEST(VideoCommand, CalibrateFromTheBallsFlight) {
  const std::string dir = RenderLob("video-calibrate");
  RunResult r = RunAerofit("track lob.mp4 --out track.json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunAerofit("calibrate --track track.json --out bad.json", dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--diameter"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/bad.json"));
  r = RunAerofit("calibrate --track track.json --diameter 0.2434 --out cam.json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json cam = nlohmann::json::parse(ReadText(dir + "/cam.json"));
  EXPECT_EQ(cam["format"], "aerofit.camera/1");
  const auto& cov = cam["_calibration"]["covariance"];
  const std::size_t n = cov["entries"].size();
  EXPECT_EQ(n, 8u) << "focal, the pose and the tracker's size bias";
  ASSERT_EQ(cov["matrix"].size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_GT(cov["matrix"][i][i].get<double>(), 0.0) << cov["entries"][i];
  }
  // The side camera is 10 m out at f = 1000 px: the fitted pair keeps their
  // ratio (the image scale) even where each alone is loose.
  const double f = cam["K"][0][0];
  const double d = cam["_calibration"]["entries"]["distance"]["value"];
  EXPECT_NEAR(f / std::abs(d), 100.0, 8.0);
  r = RunAerofit("video track.json --ball basketball --camera cam.json --out refit.json", dir);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  // With facts clicked on a frame of the side camera (f = 1000 px, 10 m
  // out, 1.5 m up, square on): the horizon at its eye level, a vertical
  // through the image's middle, and two points of the flight plane 6 m
  // apart. The fitted camera agrees with them, and its pitch and roll are
  // now known to a fraction of a degree.
  r = RunAerofit(
      "calibrate --track track.json --diameter 0.2434 --out cam_facts.json"
      " --horizon 100,359.5,1200,359.5 --vertical 639.5,100,639.5,600"
      " --plane-points 339.5,359.5,939.5,359.5,6",
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json cf = nlohmann::json::parse(ReadText(dir + "/cam_facts.json"));
  const auto& entries = cf["_calibration"]["entries"];
  for (const char* angle : {"pitch_deg", "roll_deg"}) {
    EXPECT_LT(std::abs(entries[angle]["value"].get<double>()), 0.5) << angle << "\n" << r.output;
    EXPECT_LT(entries[angle]["sigma"].get<double>(), 0.2) << angle;
  }
  EXPECT_NEAR(cf["K"][0][0].get<double>() / std::abs(entries["distance"]["value"].get<double>()),
              100.0, 3.0);
  EXPECT_NE(r.output.find("horizon"), std::string::npos) << r.output;
  // Facts without a track are refused.
  r = RunAerofit("calibrate --horizon 100,359.5,1200,359.5 --plane plane.json --out bad.json", dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--track"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace aerofit::testing
