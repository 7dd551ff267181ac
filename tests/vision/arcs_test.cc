// Arcs (arcs.h): a track split at impacts and contacts, on synthetic tracks,
// a rendered clip with a bounce, and the real free throw (the rim) and green
// ball (the first bounce).
#include "aerofit/vision/arcs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <sstream>

#include "aerofit/core/scenario.h"
#include "aerofit/vision/camera_file.h"
#include "aerofit/vision/colour_model.h"
#include "aerofit/vision/renderer.h"
#include "aerofit/vision/tracker.h"
#include "aerofit/vision/video_sink.h"
#include "aerofit/vision/video_source.h"
#include "real_data_dir.h"
#include "test_util.h"

namespace aerofit {
namespace {

using aerofit::testing::TempDir;

constexpr double kFps = 30.0;

// A detected frame k at pixel uv with that sigma and radius.
TrackFrame Detected(int k, const Eigen::Vector2d& uv, double sigma_px, double radius_px) {
  TrackFrame f;
  f.frame = k;
  f.t = k / kFps;
  f.status = TrackStatus::kDetected;
  f.uv = uv;
  f.sigma_px = sigma_px;
  f.radius_px = radius_px;
  return f;
}

// A ball thrown from (100, 400) px, gravity 900 px/s^2 downwards in the
// image, bouncing (vertical velocity reversed times 0.7) off the floor v =
// 420 when `bounce`; noise sigma px per axis.
Track Synthetic(int frames, bool bounce, double sigma, unsigned seed = 3) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  Track t;
  t.video = "synthetic";
  t.fps = kFps;
  t.width = 852;
  t.height = 480;
  Eigen::Vector2d p(100, 400), v(180, -600);
  const double g = 900, dt_fine = 1e-4;
  double time = 0;
  for (int k = 0; k < frames; ++k) {
    while (time < k / kFps - 1e-12) {
      v.y() += g * dt_fine;
      p += v * dt_fine;
      if (bounce && p.y() > 420 && v.y() > 0) v.y() = -0.7 * v.y();
      time += dt_fine;
    }
    t.frames.push_back(
        Detected(k, p + Eigen::Vector2d(noise(rng), noise(rng)), std::max(sigma, 0.05), 11));
  }
  return t;
}

std::string Describe(const Track& t) {
  std::ostringstream s;
  for (const TrackArc& a : t.arcs) {
    s << " arc " << a.index << ": " << a.first_frame << "-" << a.last_frame << " (" << a.ends
      << ")";
  }
  s << "; contacts:";
  for (const TrackFrame& f : t.frames) {
    if (f.contact) s << " " << f.frame;
  }
  return s.str();
}

TEST(ArcsTest, OneFreeFlightIsOneArc) {
  for (double sigma : {0.05, 0.4}) {
    Track t = Synthetic(40, false, sigma);
    SplitArcs(&t);
    ASSERT_EQ(t.arcs.size(), 1u) << Describe(t);
    EXPECT_EQ(t.arcs[0].first_frame, 0);
    EXPECT_EQ(t.arcs[0].last_frame, 39);
    EXPECT_EQ(t.arcs[0].ends, "clip");
    for (const TrackFrame& f : t.frames) {
      EXPECT_EQ(f.arc, 0);
      EXPECT_FALSE(f.contact);
    }
  }
}

// A throw from the hand: for its first `hand` frames the ball is pushed,
// its acceleration rising from 0 to what gives the release velocity, then it
// flies as Synthetic's ball does. Noise sigma px per axis.
Track FromTheHand(int hand, int frames, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  Track t;
  t.video = "synthetic";
  t.fps = kFps;
  t.width = 852;
  t.height = 480;
  const double t_release = hand / kFps, g = 900, dt_fine = 1e-4;
  const Eigen::Vector2d v_release(180, -600);
  // a(t) = a_max t / t_release: v_release = a_max t_release / 2, plus
  // gravity's share, which the hand carries too.
  const Eigen::Vector2d a_max = 2.0 * (v_release - Eigen::Vector2d(0, g * t_release)) / t_release;
  Eigen::Vector2d p(100, 430), v(0, 0);
  double time = 0;
  for (int k = 0; k < frames; ++k) {
    while (time < k / kFps - 1e-12) {
      Eigen::Vector2d a(0, g);
      if (time < t_release) a += a_max * (time / t_release);
      v += a * dt_fine;
      p += v * dt_fine;
      time += dt_fine;
    }
    t.frames.push_back(
        Detected(k, p + Eigen::Vector2d(noise(rng), noise(rng)), std::max(sigma, 0.05), 11));
  }
  return t;
}

TEST(ArcsTest, TheHandsPushIsSplitOffTheFreeArc) {
  for (unsigned seed = 1; seed <= 10; ++seed) {
    Track t = FromTheHand(8, 40, 0.2, seed);
    SplitArcs(&t);
    const TrackArc* free = LongestFreeArc(t);
    ASSERT_NE(free, nullptr) << Describe(t);
    // Released at frame 8 (on both curves): the free arc starts within two
    // frames of it (the push fades into the flight), and the hand's first
    // seven frames are not in it.
    EXPECT_GE(free->first_frame, 7) << "seed " << seed << Describe(t);
    EXPECT_LE(free->first_frame, 10) << "seed " << seed << Describe(t);
    EXPECT_EQ(free->last_frame, 39) << "seed " << seed << Describe(t);
    for (int k = 0; k < 7; ++k) EXPECT_NE(t.frames[k].arc, free->index) << "frame " << k;
  }
}

// A table-tennis smash at 30 fps: drag 3 g at the start, falling as the
// ball slows (a = g - k |v| v), so the acceleration changes along the arc by
// about its own size. None of it is a hand's push.
TEST(ArcsTest, StrongDragIsNotTakenForAHand) {
  for (unsigned seed = 1; seed <= 10; ++seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, 0.2);
    Track t;
    t.fps = kFps;
    t.width = 852;
    t.height = 480;
    const double g = 900, dt_fine = 1e-4;
    Eigen::Vector2d p(60, 300), v(1300, -350);
    const double k = 3.0 * g / v.squaredNorm();
    double time = 0;
    for (int f = 0; f < 24; ++f) {
      while (time < f / kFps - 1e-12) {
        const Eigen::Vector2d a = Eigen::Vector2d(0, g) - k * v.norm() * v;
        v += a * dt_fine;
        p += v * dt_fine;
        time += dt_fine;
      }
      t.frames.push_back(Detected(f, p + Eigen::Vector2d(noise(rng), noise(rng)), 0.2, 4));
    }
    SplitArcs(&t);
    const TrackArc* free = LongestFreeArc(t);
    ASSERT_NE(free, nullptr);
    EXPECT_EQ(free->first_frame, 0) << "seed " << seed << Describe(t);
  }
}

TEST(ArcsTest, AFreeFlightLosesNoFirstFrameToTheReleaseTest) {
  int trimmed = 0;
  for (unsigned seed = 1; seed <= 50; ++seed) {
    Track t = Synthetic(40, false, 0.2, seed);
    SplitArcs(&t);
    ASSERT_EQ(t.arcs.size(), 1u) << "seed " << seed << Describe(t);
    trimmed += t.arcs[0].first_frame != 0;
  }
  // A 3-sigma test on the first detection: about 1% of free flights lose it.
  EXPECT_LE(trimmed, 2);
}

TEST(ArcsTest, ABounceSplitsTheTrackAtAnImpact) {
  Track t = Synthetic(60, true, 0.2);
  // The bounce: the first frame below the floor's approach.
  int impact_frame = -1;
  for (std::size_t k = 1; k + 1 < t.frames.size(); ++k) {
    if (t.frames[k].uv.y() > t.frames[k - 1].uv.y() &&
        t.frames[k].uv.y() > t.frames[k + 1].uv.y() && t.frames[k].uv.y() > 380) {
      impact_frame = static_cast<int>(k);
      break;
    }
  }
  ASSERT_GT(impact_frame, 10);
  SplitArcs(&t);
  std::cout << "impact near frame " << impact_frame << ":" << Describe(t) << "\n";
  ASSERT_EQ(t.arcs.size(), 2u) << Describe(t);
  EXPECT_EQ(t.arcs[0].ends, "impact");
  EXPECT_EQ(t.arcs[1].ends, "clip");
  EXPECT_NEAR(t.arcs[0].last_frame, impact_frame, 1);
  EXPECT_NEAR(t.arcs[1].first_frame, impact_frame + 1, 1);
  int contacts = 0;
  for (const TrackFrame& f : t.frames) {
    if (!f.contact) continue;
    ++contacts;
    EXPECT_NEAR(f.frame, impact_frame, 1);
  }
  EXPECT_GE(contacts, 1);
  EXPECT_LE(contacts, 2);
  EXPECT_EQ(LongestFreeArc(t)->index, 0);
}

TEST(ArcsTest, FalseDetectionsAfterAContactBelongToNoArcAndAnOutlierSplitsNothing) {
  Track t = Synthetic(40, false, 0.2);
  // Frame 12: one outlier; from 30: two detections 40 px off the path, then
  // nothing.
  t.frames[12].uv += Eigen::Vector2d(0, 15);
  t.frames[30].uv += Eigen::Vector2d(-40, 20);
  t.frames[31].uv += Eigen::Vector2d(-55, 35);
  t.frames.resize(32);
  SplitArcs(&t);
  ASSERT_EQ(t.arcs.size(), 1u) << Describe(t);
  EXPECT_EQ(t.arcs[0].first_frame, 0);
  EXPECT_EQ(t.arcs[0].last_frame, 29);
  EXPECT_EQ(t.arcs[0].ends, "contact");
  EXPECT_EQ(t.frames[12].arc, -1);
  EXPECT_EQ(t.frames[13].arc, 0);
  EXPECT_EQ(t.frames[30].arc, -1);
  EXPECT_EQ(t.frames[31].arc, -1);
}

TEST(ArcsTest, ALongPauseEndsTheArcAtTheClip) {
  Track t = Synthetic(40, false, 0.1);
  for (int k = 15; k < 25; ++k) t.frames[k].status = TrackStatus::kLost;
  SplitArcs(&t);
  ASSERT_EQ(t.arcs.size(), 2u) << Describe(t);
  EXPECT_EQ(t.arcs[0].last_frame, 14);
  EXPECT_EQ(t.arcs[0].ends, "clip");
  EXPECT_EQ(t.frames[20].arc, -1);
}

// A rendered throw played forward to frame K and back again: the image
// velocity reverses at K while the position is continuous, a bounce whose
// truth is known.
TEST(ArcsTest, RenderedClipWithABounce) {
  TempDir dir;
  const Scenario scenario =
      LoadScenario(dir.Write("ball.json", aerofit::testing::BallScenarioJson()));
  const CameraModel camera =
      LoadCamera(dir.Write("cam.json", aerofit::testing::SideCameraJson(5.5, 2.9)));
  RenderOptions ro;
  ro.fps = 27;
  const ClipRenderer renderer(scenario, camera, ro);
  const int K = 30;
  const std::string video = dir / "bounce.mp4";
  {
    VideoSink sink(video, 27, cv::Size(camera.width, camera.height));
    for (int k = 0; k <= K; ++k) sink.Write(renderer.Render(k, nullptr));
    for (int k = K - 1; k >= 0; --k) sink.Write(renderer.Render(k, nullptr));
  }
  auto source = VideoSource::Open(video);
  const Track t = TrackVideo(source.get(), TrackerOptions{});
  std::cout << "rendered bounce at frame " << K << ":" << Describe(t) << "\n";
  ASSERT_GE(t.arcs.size(), 2u) << Describe(t);
  const TrackArc* first = nullptr;
  for (const TrackArc& a : t.arcs) {
    if (a.first_frame <= 10 && a.last_frame >= 20) first = &a;
  }
  ASSERT_NE(first, nullptr) << Describe(t);
  EXPECT_NEAR(first->last_frame, K, 1) << Describe(t);
  EXPECT_EQ(first->ends, "impact") << Describe(t);
  EXPECT_TRUE(t.frames[K].contact || t.frames[K - 1].contact || t.frames[K + 1].contact)
      << Describe(t);
  // The frames after the turn are in another arc.
  EXPECT_NE(t.frames[K + 5].arc, first->index);
  EXPECT_GE(t.frames[K + 5].arc, 0);
}

class RealArcsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::RealDataDir();
    if (dir_.empty()) GTEST_SKIP() << testing::kRealDataAbsent << ": real-footage tests skipped";
  }
  Track TrackClip(const std::string& name, const TrackerOptions& o = {}) {
    auto source = VideoSource::Open(dir_ + "/" + name);
    return TrackVideo(source.get(), o);
  }
  std::string dir_;
};

const TrackFrame* FrameAt(const Track& t, int frame) {
  for (const TrackFrame& f : t.frames) {
    if (f.frame == frame) return &f;
  }
  return nullptr;
}

TEST_F(RealArcsTest, FreeThrowIsSplitAtTheRim) {
  const Track t = TrackClip("basketball_freethrow_side_FreeThrow.mp4");
  std::cout << "free throw:" << Describe(t) << "\n";
  const TrackArc* free = LongestFreeArc(t);
  ASSERT_NE(free, nullptr);
  // The README: release about frame 95, the rim about 128.
  EXPECT_LE(free->first_frame, 100) << Describe(t);
  EXPECT_GE(free->last_frame, 122) << Describe(t);
  EXPECT_LE(free->last_frame, 129) << Describe(t);
  EXPECT_EQ(free->ends, "contact") << Describe(t);
  // Its last detection's exposure holds the rim (the tracker's blur
  // shortfall says the motion changed within it).
  const TrackFrame* last = FrameAt(t, free->last_frame);
  ASSERT_NE(last, nullptr);
  EXPECT_TRUE(last->contact) << Describe(t);
  // Nothing after the rim is in the free arc.
  for (const TrackFrame& f : t.frames) {
    if (f.frame > 129) {
      EXPECT_NE(f.arc, free->index) << "frame " << f.frame;
    }
  }
}

TEST_F(RealArcsTest, GreenBallFreeArcIsSeparateFromTheFirstBounce) {
  const Track t = TrackClip("green_ball_throw_bounces_PV_3.mp4");
  std::cout << "green ball:" << Describe(t) << "\n";
  const TrackFrame* in_flight = FrameAt(t, 47);
  const TrackFrame* bouncing = FrameAt(t, 62);
  ASSERT_TRUE(in_flight && bouncing);
  ASSERT_GE(in_flight->arc, 0) << Describe(t);
  ASSERT_GE(bouncing->arc, 0) << Describe(t);
  EXPECT_NE(in_flight->arc, bouncing->arc) << Describe(t);
  const TrackArc& free = t.arcs[in_flight->arc];
  // The README: the first arc lands at frame 54, the first bounce arc is 55-69.
  EXPECT_NEAR(free.last_frame, 54, 1) << Describe(t);
  EXPECT_EQ(free.ends, "impact") << Describe(t);
  EXPECT_NEAR(t.arcs[bouncing->arc].first_frame, 55, 1) << Describe(t);
}

}  // namespace
}  // namespace aerofit
