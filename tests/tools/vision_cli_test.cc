// The vision commands as a user runs them: aerofit render, track and
// calibrate, their --help examples run as written, and bad input refused with
// exit code 2 (bad input) or 1 (the work failed), a clear message, and no
// output file left behind.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string out, err;
};

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class VisionCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("aerofit_vision_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs `aerofit ARGS` in the test directory.
  Result Run(const std::string& args) {
    const std::string cmd = "cd '" + dir_.string() + "' && '" + AEROFIT_EXE + "' " + args + " > '" +
                            (dir_ / ".out").string() + "' 2> '" + (dir_ / ".err").string() + "'";
    const int status = std::system(cmd.c_str());
    Result r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = Slurp(dir_ / ".out");
    r.err = Slurp(dir_ / ".err");
    return r;
  }
  // The example lines of a command's --help.
  std::vector<std::string> Examples(const std::string& command) {
    const Result r = Run(command + " --help");
    EXPECT_EQ(r.code, 0);
    std::vector<std::string> lines;
    std::stringstream s(r.out);
    std::string line;
    while (std::getline(s, line)) {
      const std::size_t at = line.find("aerofit " + command + " ");
      if (at != std::string::npos && line.find_first_not_of(' ') == at) {
        lines.push_back(line.substr(at + 8));  // drop "aerofit "
      }
    }
    return lines;
  }
  void Copy(const std::string& from_source, const std::string& to) {
    fs::create_directories((dir_ / to).parent_path());
    fs::copy_file(fs::path(AEROFIT_SOURCE_DIR) / from_source, dir_ / to,
                  fs::copy_options::overwrite_existing);
  }
  bool Exists(const std::string& name) { return fs::exists(dir_ / name); }
  nlohmann::json Json(const std::string& name) { return nlohmann::json::parse(Slurp(dir_ / name)); }
  // No file in the directory but the given ones (and the captured output).
  std::vector<std::string> Files() {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string n = e.path().filename().string();
      if (n != ".out" && n != ".err") names.push_back(n);
    }
    std::sort(names.begin(), names.end());
    return names;
  }
  fs::path dir_;
};

// A chessboard of 10 x 7 squares (9 x 6 inner corners, 25 mm) seen by a
// distortion-free 640x480 camera of focal length 700 px, as an 8-bit PGM.
void WriteBoardView(const fs::path& path, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  const int w = 640, h = 480;
  const double f = 700, cx = 319.5, cy = 239.5, sq = 0.025;
  std::string data(static_cast<std::size_t>(w * h), '\0');
  const Eigen::Vector3d n = R.col(2);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      double sum = 0;
      for (int a = -1; a <= 1; ++a) {
        for (int b = -1; b <= 1; ++b) {
          const Eigen::Vector3d d((u + b / 3.0 - cx) / f, (v + a / 3.0 - cy) / f, 1.0);
          const double s = n.dot(t) / n.dot(d);
          const Eigen::Vector3d p = R.transpose() * (s * d - t);
          const double X = p.x() / sq + 1, Y = p.y() / sq + 1;
          double g = 90;
          if (X >= -0.6 && Y >= -0.6 && X < 10.6 && Y < 7.6) {
            g = (X < 0 || Y < 0 || X >= 10 || Y >= 7)
                    ? 235
                    : (((static_cast<int>(X) + static_cast<int>(Y)) % 2) ? 235 : 25);
          }
          sum += g;
        }
      }
      data[static_cast<std::size_t>(v * w + u)] = static_cast<char>(std::lround(sum / 9));
    }
  }
  std::ofstream out(path, std::ios::binary);
  out << "P5\n" << w << " " << h << "\n255\n" << data;
}

// aerofit runs its fitting and video commands by executing aerofit-fit and
// aerofit-video beside it (tools/main.cc; the install's layout is checked
// by PackageConsumer): a copy of aerofit alone still runs its own commands
// and lists all in its help, and a command of the others fails in one line,
// exit 1, naming what is missing.
TEST_F(VisionCliTest, AerofitWithoutAerofitVideoRunsItsOwnCommandsAndSaysWhatIsMissing) {
  const fs::path alone = dir_ / "aerofit";
  fs::copy_file(AEROFIT_EXE, alone);
  auto run = [&](const std::string& args) {
    std::ostringstream cmd;
    cmd << "'" << alone.string() << "' " << args << " > '" << (dir_ / ".out").string() << "' 2> '"
        << (dir_ / ".err").string() << "'";
    const int status = std::system(cmd.str().c_str());
    Result r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = Slurp(dir_ / ".out");
    r.err = Slurp(dir_ / ".err");
    return r;
  };
  const Result version = run("--version");
  EXPECT_EQ(version.code, 0);
  EXPECT_NE(version.out.find("aerofit 0.1.0"), std::string::npos) << version.out;
  const Result help = run("--help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("\n  track "), std::string::npos) << help.out;
  const Result fit = run("fit --help");
  EXPECT_EQ(fit.code, 1);
  EXPECT_EQ(fit.err.rfind("aerofit: failed: the fitting commands are in aerofit-fit", 0), 0u)
      << fit.err;
  const Result track = run("track --help");
  EXPECT_EQ(track.code, 1);
  EXPECT_EQ(track.err.rfind("aerofit: failed: the video commands are in aerofit-video", 0), 0u)
      << track.err;
  EXPECT_EQ(std::count(track.err.begin(), track.err.end(), '\n'), 1) << track.err;
}

TEST_F(VisionCliTest, RenderAndTrackExamplesWork) {
  // The render example, as written, with its inputs where it expects them.
  Copy("datasets/paper/F1.json", "datasets/paper/F1.json");
  Copy("vision/examples/side_camera.json", "vision/examples/side_camera.json");
  const std::vector<std::string> render = Examples("render");
  ASSERT_EQ(render.size(), 1u);
  Result r = Run(render[0]);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("F1.avi"), std::string::npos) << r.err;
  ASSERT_TRUE(Exists("F1.avi"));
  ASSERT_TRUE(Exists("F1_truth.json"));
  const nlohmann::json truth = Json("F1_truth.json");
  EXPECT_EQ(truth["format"], "aerofit.truth/1");

  const std::vector<std::string> track = Examples("track");
  ASSERT_EQ(track.size(), 1u);
  r = Run(track[0]);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("detected in"), std::string::npos) << r.err;
  ASSERT_TRUE(Exists("F1_track.json"));
  ASSERT_TRUE(Exists("F1_montage.png"));
  const nlohmann::json t = Json("F1_track.json");
  EXPECT_EQ(t["format"], "aerofit.track/1");
  ASSERT_EQ(t["frames"].size(), truth["frames"].size());
  int visible = 0, found = 0;
  double sum2 = 0;
  for (std::size_t i = 0; i < t["frames"].size(); ++i) {
    const auto& f = t["frames"][i];
    const auto& g = truth["frames"][i];
    visible += g["visible"].get<bool>();
    if (f["status"] != "detected" || !g["visible"].get<bool>()) continue;
    ++found;
    const double du = f["uv"][0].get<double>() - g["uv"][0].get<double>();
    const double dv = f["uv"][1].get<double>() - g["uv"][1].get<double>();
    sum2 += du * du + dv * dv;
  }
  ASSERT_GT(visible, 20);
  EXPECT_GE(found, 0.98 * visible);
  EXPECT_LT(std::sqrt(sum2 / found), 0.3);
  // The same with the track on stdout.
  r = Run("track F1.avi --out -");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["format"], "aerofit.track/1");
  // --window off (every frame searched whole) follows the same flight to
  // within a few hundredths of a pixel; another value is refused, naming
  // the flag, and writes nothing.
  r = Run("track F1.avi --window off --out off.json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json off = Json("off.json");
  ASSERT_EQ(off["frames"].size(), t["frames"].size());
  double diff2 = 0;
  int both = 0;
  for (std::size_t i = 0; i < t["frames"].size(); ++i) {
    const auto& a = t["frames"][i];
    const auto& b = off["frames"][i];
    EXPECT_EQ(a["status"], b["status"]) << i;
    if (a["status"] != "detected" || b["status"] != "detected") continue;
    ++both;
    const double du = a["uv"][0].get<double>() - b["uv"][0].get<double>();
    const double dv = a["uv"][1].get<double>() - b["uv"][1].get<double>();
    diff2 += du * du + dv * dv;
  }
  ASSERT_GE(both, found);
  EXPECT_LT(std::sqrt(diff2 / both), 0.05);
  for (const char* bad : {"maybe", "OFF", "0"}) {
    r = Run(std::string("track F1.avi --window ") + bad + " --out bad.json");
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--window"), std::string::npos) << r.err;
    EXPECT_FALSE(Exists("bad.json"));
  }
}

TEST_F(VisionCliTest, CalibrateExamplesWork) {
  // Twelve views of the board for the chessboard example.
  fs::create_directories(dir_ / "board_images");
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 12; ++i) {
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.45 * u(rng), Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(0.45 * u(rng), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(0.3 * u(rng), Eigen::Vector3d::UnitZ()))
                                  .toRotationMatrix();
    const Eigen::Vector3d c(0.04 * u(rng), 0.03 * u(rng), 0.6 + 0.08 * u(rng));
    WriteBoardView(dir_ / "board_images" / ("view_" + std::to_string(i) + ".pgm"), R,
                   c - R * Eigen::Vector3d(0.1125, 0.0625, 0));
  }
  // The three modes on synthetic inputs made here (the --help examples
  // themselves run from the repository root in help_examples_test.cc).
  const std::vector<std::string> ex = {
      "calibrate board_images/ --board 9x6 --square 0.025 --out intrinsics.json",
      "calibrate --points pose_points.json --intrinsics intrinsics.json --out camera.json",
      "calibrate --plane plane_points.json --size 1280x720 --out camera.json"};
  Result r = Run(ex[0]);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("reprojection RMS"), std::string::npos) << r.err;
  const nlohmann::json intr = Json("intrinsics.json");
  EXPECT_EQ(intr["format"], "aerofit.camera/1");
  EXPECT_NEAR(intr["K"][0][0].get<double>(), 700, 7);
  EXPECT_NEAR(intr["K"][1][1].get<double>(), 700, 7);
  EXPECT_LT(intr["_calibration"]["rms_px"].get<double>(), 0.3);

  // Pose from points: a camera 10 m from a pitch, its corners and a pole.
  const double f = 700, cx = 319.5, cy = 239.5;
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  const Eigen::Vector3d eye(6, -10, 1.5), t = -R * eye;
  nlohmann::json pts = nlohmann::json::array();
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(10, 0, 0), Eigen::Vector3d(10, 0, 3),
        Eigen::Vector3d(2, 0, 3), Eigen::Vector3d(6, 4, 0), Eigen::Vector3d(6, -3, 2)}) {
    const Eigen::Vector3d c = R * p + t;
    pts.push_back({{"world", {p.x(), p.y(), p.z()}},
                   {"pixel", {f * c.x() / c.z() + cx, f * c.y() / c.z() + cy}}});
  }
  std::ofstream(dir_ / "pose_points.json")
      << nlohmann::json{{"format", "aerofit.pose_points/1"}, {"points", pts}}.dump();
  r = Run(ex[1]);
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json cam = Json("camera.json");
  Eigen::Matrix3d Rc;
  Eigen::Vector3d tc;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) Rc(i, j) = cam["R"][i][j].get<double>();
    tc[i] = cam["t"][i].get<double>();
  }
  EXPECT_LT((-Rc.transpose() * tc - eye).norm(), 0.15) << "the camera centre";

  // The flight plane: points of y = 0 seen from an oblique 1280x720 camera.
  const double f2 = 1100;
  const Eigen::Matrix3d R2 =
      Eigen::AngleAxisd(-25 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix() * R;
  const Eigen::Vector3d t2 = -R2 * Eigen::Vector3d(0, -10, 1.5);
  nlohmann::json plane = nlohmann::json::array();
  for (double x : {0.0, 4.0, 8.0, 12.0}) {
    for (double z : {0.0, 1.5, 3.0}) {
      const Eigen::Vector3d c = R2 * Eigen::Vector3d(x, 0, z) + t2;
      plane.push_back({{"world", {x, 0.0, z}},
                       {"pixel", {f2 * c.x() / c.z() + 639.5, f2 * c.y() / c.z() + 359.5}}});
    }
  }
  std::ofstream(dir_ / "plane_points.json")
      << nlohmann::json{{"format", "aerofit.pose_points/1"}, {"points", plane}}.dump();
  fs::remove(dir_ / "camera.json");
  r = Run(ex[2]);
  ASSERT_EQ(r.code, 0) << r.err;
  cam = Json("camera.json");
  EXPECT_NEAR(cam["K"][0][0].get<double>(), f2, 0.01 * f2);
  EXPECT_EQ(cam["image_size"][0], 1280);

  // A calibration that does not reach its RMS limit has failed: exit 1, no file.
  r = Run("calibrate board_images --board 9x6 --square 0.025 --max-rms 0.0001 --out strict.json");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("did not converge"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists("strict.json"));
  // Three points do not make a pose: bad input.
  pts.erase(pts.begin() + 3, pts.end());
  std::ofstream(dir_ / "three.json")
      << nlohmann::json{{"format", "aerofit.pose_points/1"}, {"points", pts}}.dump();
  r = Run("calibrate --points three.json --intrinsics intrinsics.json --out three_cam.json");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("at least 4"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists("three_cam.json"));
}

// --intrinsics alone rewrites a camera file (here OpenCV's YAML of the
// example side camera) as aerofit.camera/1, for builds without vision.
TEST_F(VisionCliTest, CalibrateConvertsAnOpenCvCameraFile) {
  Copy("tests/data/cameras/side_camera.yml", "side.yml");
  const Result r = Run("calibrate --intrinsics side.yml --out side.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("written as aerofit.camera/1"), std::string::npos) << r.err;
  nlohmann::json got = Json("side.json");
  nlohmann::json want = nlohmann::json::parse(
      Slurp(fs::path(AEROFIT_SOURCE_DIR) / "vision/examples/side_camera.json"));
  want.erase("_about");
  EXPECT_EQ(got, want);
  // Not a camera file: bad input, nothing written.
  std::ofstream(dir_ / "notes.txt") << "hello";
  const Result bad = Run("calibrate --intrinsics notes.txt --out notes.json");
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_NE(bad.err.find("notes.txt"), std::string::npos) << bad.err;
  EXPECT_FALSE(Exists("notes.json"));
}

TEST_F(VisionCliTest, BadVideosAreInputErrorsAndLeaveNoFile) {
  std::ofstream(dir_ / "empty.mp4");
  std::ofstream(dir_ / "corrupt.mp4") << std::string(20000, 'x');
  for (const std::string video : {"missing.mp4", "empty.mp4", "corrupt.mp4"}) {
    const Result r = Run("track " + video + " --out t.json --overlay m.png");
    EXPECT_EQ(r.code, 2) << video << ": " << r.err;
    EXPECT_NE(r.err.find(video), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
    EXPECT_FALSE(Exists("t.json"));
    EXPECT_FALSE(Exists("m.png"));
  }
  EXPECT_EQ(Files(), (std::vector<std::string>{"corrupt.mp4", "empty.mp4"}));
}

TEST_F(VisionCliTest, BadOptionsAreInputErrors) {
  std::ofstream(dir_ / "ball.json") << R"({"format": "aerofit.scenario/1", "name": "ball",
    "body": {"kind": "sphere", "radius": 0.11, "mass": 0.43, "n_lat": 8, "n_lon": 8},
    "coefficients": {"cd": 0.1, "cm": 0.0},
    "launch": {"speed": 6, "pitch_deg": 50, "height": 1.0}, "samples": {"rate_hz": 27}})";
  std::ofstream(dir_ / "cam.json") << R"({"format": "aerofit.camera/1", "image_size": [320, 180],
    "K": [[262, 0, 159.5], [0, 262, 89.5], [0, 0, 1]], "dist": [0, 0, 0, 0, 0],
    "R": [[1, 0, 0], [0, 0, -1], [0, 1, 0]], "t": [-1.5, 2.0, 10]})";
  const std::vector<std::string> before = Files();
  struct Case {
    std::string args, needle;
  };
  for (const Case& c : std::vector<Case>{
           {"render missing.json --camera cam.json --out c.avi", "missing.json"},
           {"render ball.json --camera nocam.json --out c.avi", "nocam.json"},
           {"render ball.json --camera cam.json --out c.txt", ".txt"},
           {"render ball.json --camera cam.json --out c.avi --exposure 1", "exposure"},
           {"render ball.json --camera cam.json --out c.avi --size 640x360", "320x180"},
           {"render ball.json --camera cam.json --out nodir/c.avi", "nodir"},
           {"render ball.json --out c.avi", "--camera"},
           {"calibrate missing_dir --board 9x6 --square 0.025 --out cam2.json", "missing_dir"},
           {"calibrate --points p.json --intrinsics cam.json --out cam2.json", "p.json"},
           {"calibrate cam.json --board 9by6 --square 0.025", "9by6"},
       }) {
    const Result r = Run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << ": " << r.err;
    EXPECT_EQ(Files(), before) << c.args << " left a file";
  }
  // A clip to try the tracker's options on.
  ASSERT_EQ(Run("render ball.json --camera cam.json --out clip.avi").code, 0);
  for (const Case& c : std::vector<Case>{
           {"track clip.avi --fps 0 --out t.json", "frame rate"},
           {"track clip.avi --fps -5 --out t.json", "frame rate"},
           {"track clip.avi --seed 1,2,3 --out t.json", "--seed"},
           {"track clip.avi --colour purple --out t.json", "--colour"},
           {"track clip.avi --radius 5 --out t.json", "--radius"},
           {"track clip.avi --overlay m.gif --out t.json", "m.gif"},
           {"track clip.avi --camera ../nowhere.json --out t.json", "nowhere.json"},
           {"track clip.avi --camera ball.json --out t.json", "ball.json"},
           {"track clip.avi --out nodir/t.json --overlay m.png", "nodir"},
           {"track clip.avi --out t.json --overlay nodir/m.png", "nodir"},
       }) {
    const Result r = Run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(Exists("t.json")) << c.args;
    EXPECT_FALSE(Exists("m.png")) << c.args;
  }
  // The camera must match the video.
  std::ofstream(dir_ / "big.json") << R"({"format": "aerofit.camera/1", "image_size": [640, 360],
    "K": [[262, 0, 159.5], [0, 262, 89.5], [0, 0, 1]], "dist": [0, 0, 0, 0, 0],
    "R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "t": [0, 0, 0]})";
  const Result r = Run("track clip.avi --camera big.json --out t.json");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("640x360"), std::string::npos) << r.err;
  // With a good camera and an fps override, it works.
  const Result ok = Run("track clip.avi --camera cam.json --fps 25 --out t.json");
  EXPECT_EQ(ok.code, 0) << ok.err;
  const nlohmann::json t = Json("t.json");
  EXPECT_EQ(t["time_source"], "fps");
  EXPECT_NEAR(t["frames"][5]["t"].get<double>(), 5.0 / 25, 1e-9);
  EXPECT_EQ(t["camera"], "cam.json");
}

TEST_F(VisionCliTest, NothingToFindAndNoChessboardAreFailedWork) {
  std::ofstream(dir_ / "ball.json") << R"({"format": "aerofit.scenario/1", "name": "ball",
    "body": {"kind": "sphere", "radius": 0.11, "mass": 0.43, "n_lat": 8, "n_lon": 8},
    "coefficients": {"cd": 0.1, "cm": 0.0},
    "launch": {"speed": 6, "pitch_deg": 50, "height": 1.0}, "samples": {"rate_hz": 27}})";
  // A camera looking away from the flight: a clip of the scene alone.
  std::ofstream(dir_ / "away.json") << R"({"format": "aerofit.camera/1", "image_size": [320, 180],
    "K": [[262, 0, 159.5], [0, 262, 89.5], [0, 0, 1]], "dist": [0, 0, 0, 0, 0],
    "R": [[-1, 0, 0], [0, 0, -1], [0, -1, 0]], "t": [1.5, 2.0, -10]})";
  Result r = Run("render ball.json --camera away.json --out empty_scene.avi");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("never fully in view"), std::string::npos) << r.err;
  r = Run("track empty_scene.avi --out t.json --overlay m.png");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("no moving object"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists("t.json"));
  EXPECT_FALSE(Exists("m.png"));
  // No chessboard in those frames: the calibration fails.
  r = Run("calibrate empty_scene.avi --board 9x6 --square 0.025 --out cam.json");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("chessboard"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists("cam.json"));
  EXPECT_EQ(Files(), (std::vector<std::string>{"away.json", "ball.json", "empty_scene.avi"}));
}

TEST_F(VisionCliTest, EveryHelpHasAnExample) {
  for (const std::string c : {"render", "track", "calibrate"}) {
    const Result r = Run(c + " --help");
    EXPECT_EQ(r.code, 0) << c;
    EXPECT_NE(r.out.find("Example"), std::string::npos) << c;
    EXPECT_FALSE(Examples(c).empty()) << c;
  }
}

}  // namespace
