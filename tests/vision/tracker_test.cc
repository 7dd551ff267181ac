// The tracker's association and choice on synthetic candidates (no images):
// exact trajectories, missed frames, a distractor, a seed region, a bounce.
#include "aerofit/vision/tracker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <random>

namespace aerofit {
namespace {

constexpr double kFps = 30.0;

BlobCandidate Ball(const Eigen::Vector2d& uv, double r = 10.0) {
  BlobCandidate c;
  c.uv = uv;
  c.radius_px = r;
  c.area_px = M_PI * r * r;
  c.major_px = c.minor_px = r;
  c.fill = 0.97;
  c.sigma_px = 0.1;
  c.colour = cv::Vec3f(40, 110, 230);
  return c;
}

// A ball thrown across a 1280x720 image: a parabola with gravity down.
Eigen::Vector2d Throw(double t) { return {100 + 600 * t, 600 - 900 * t + 0.5 * 1000 * t * t}; }
// A bird flying straight, right to left.
Eigen::Vector2d Bird(double t) { return {1200 - 350 * t, 150 + 5 * std::sin(6 * t)}; }

TEST(TrackerTest, FollowsTheThrowThroughMissedFramesAndIgnoresTheBird) {
  Tracker tracker(TrackerOptions{}, cv::Size(1280, 720));
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0, 0.1);
  const int n = 55;
  for (int k = 0; k < n; ++k) {
    const double t = k / kFps;
    std::vector<BlobCandidate> c;
    const bool missed = k == 20 || k == 21 || k == 22;  // e.g. behind something
    if (!missed) c.push_back(Ball(Throw(t) + Eigen::Vector2d(noise(rng), noise(rng))));
    if (k >= 10 && k < 40) {
      BlobCandidate b = Ball(Bird(t), 6);
      b.fill = 0.8;
      c.push_back(b);
    }
    tracker.Step(k, t, c);
  }
  EXPECT_EQ(tracker.confirmed_tracks(), 2);
  const Track track = tracker.Result("synthetic", kFps);
  ASSERT_EQ(track.frames.size(), static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const TrackFrame& f = track.frames[k];
    const Eigen::Vector2d truth = Throw(k / kFps);
    if (k >= 20 && k <= 22) {
      EXPECT_EQ(f.status, TrackStatus::kPredicted) << k;
      EXPECT_LT((f.uv - truth).norm(), 3.0) << k;
      EXPECT_GT(f.sigma_px, 0.2) << k;
    } else {
      ASSERT_EQ(f.status, TrackStatus::kDetected) << k;
      EXPECT_LT((f.uv - truth).norm(), 0.5) << k;
    }
  }
  // The uncertainty grows through the gap.
  EXPECT_GT(track.frames[22].sigma_px, track.frames[20].sigma_px);
}

TEST(TrackerTest, ASeedRegionPicksTheOtherObject) {
  TrackerOptions o;
  o.seed = cv::Rect2d(1100, 100, 100, 100);  // where the bird first appears
  Tracker tracker(o, cv::Size(1280, 720));
  for (int k = 0; k < 40; ++k) {
    const double t = k / kFps;
    std::vector<BlobCandidate> c{Ball(Throw(t))};
    if (k >= 5) c.push_back(Ball(Bird(t), 6));
    tracker.Step(k, t, c);
  }
  const Track track = tracker.Result("synthetic", kFps);
  int detected = 0;
  for (const TrackFrame& f : track.frames) {
    if (f.status != TrackStatus::kDetected) continue;
    ++detected;
    EXPECT_LT((f.uv - Bird(f.t)).norm(), 0.5) << f.frame;
  }
  EXPECT_EQ(detected, 35);
}

TEST(TrackerTest, NothingInTheSeedRegionFindsNothing) {
  TrackerOptions o;
  o.seed = cv::Rect2d(0, 0, 50, 50);
  Tracker tracker(o, cv::Size(1280, 720));
  for (int k = 0; k < 30; ++k) tracker.Step(k, k / kFps, {Ball(Throw(k / kFps))});
  EXPECT_EQ(tracker.Result("synthetic", kFps).CountStatus(TrackStatus::kDetected), 0);
}

TEST(TrackerTest, LongGapsAreLostAndABounceIsChained) {
  Tracker tracker(TrackerOptions{}, cv::Size(1280, 720));
  // Falls, bounces at frame 20 (vertical velocity reversed), flies on; then
  // vanishes for 15 frames, longer than max_missed.
  auto pos = [](int k) -> Eigen::Vector2d {
    const double t = k / kFps;
    if (k <= 20) return {200 + 300 * t, 300 + 600 * t * t};
    const double tb = 20 / kFps, s = t - tb;
    const double vy = -0.7 * 1200 * tb;
    return {200 + 300 * t, 300 + 600 * tb * tb + vy * s + 600 * s * s};
  };
  for (int k = 0; k < 40; ++k) {
    std::vector<BlobCandidate> c;
    if (k != 21) c.push_back(Ball(pos(k)));  // the bounce frame itself is blurred away
    tracker.Step(k, k / kFps, c);
  }
  for (int k = 40; k < 55; ++k) tracker.Step(k, k / kFps, {});
  const Track track = tracker.Result("synthetic", kFps);
  for (int k = 0; k < 40; ++k) {
    if (k == 21) continue;
    EXPECT_EQ(track.frames[k].status, TrackStatus::kDetected) << k;
  }
  for (int k = 40; k < 55; ++k) EXPECT_EQ(track.frames[k].status, TrackStatus::kLost) << k;
}

TEST(TrackerTest, AStaticBlobIsNotTheObject) {
  Tracker tracker(TrackerOptions{}, cv::Size(1280, 720));
  for (int k = 0; k < 40; ++k) {
    std::vector<BlobCandidate> c{
        Ball(Eigen::Vector2d(640, 360) + Eigen::Vector2d(0.3 * std::sin(k), 0), 12)};
    if (k >= 15 && k < 30) c.push_back(Ball(Throw(k / kFps)));
    tracker.Step(k, k / kFps, c);
  }
  const Track track = tracker.Result("synthetic", kFps);
  EXPECT_EQ(track.CountStatus(TrackStatus::kDetected), 15);
  EXPECT_EQ(track.frames[14].status, TrackStatus::kLost);
  EXPECT_LT((track.frames[20].uv - Throw(20 / kFps)).norm(), 0.5);
  const std::vector<TrackSummary> s = tracker.Summaries();
  ASSERT_EQ(s.size(), 2u);
  EXPECT_TRUE(s[0].chosen);
  EXPECT_FALSE(s[1].chosen);
  EXPECT_GT(s[0].score, 5 * s[1].score);
}

// Steps `tracker` over frames [0, n) of the candidates scene(k), as
// DetectAndTrack does: where the tracker searches windows, only the
// candidates wholly inside one are seen. Returns the frames searched in
// windows.
int StepSearching(Tracker* tracker, int n,
                  const std::function<std::vector<BlobCandidate>(int)>& scene) {
  for (int k = 0; k < n; ++k) {
    const double t = k / kFps;
    std::vector<cv::Rect> windows;
    const bool windowed = tracker->SearchWindows(t, &windows);
    std::vector<BlobCandidate> seen;
    for (const BlobCandidate& c : scene(k)) {
      const cv::Rect box(static_cast<int>(c.uv.x() - c.radius_px) - 1,
                         static_cast<int>(c.uv.y() - c.radius_px) - 1,
                         static_cast<int>(2 * c.radius_px) + 3,
                         static_cast<int>(2 * c.radius_px) + 3);
      const bool inside = std::any_of(windows.begin(), windows.end(),
                                      [&](const cv::Rect& w) { return (box & w) == box; });
      if (!windowed || inside) seen.push_back(c);
    }
    tracker->Step(k, t, seen);
  }
  return tracker->windowed_frames();
}

// A second ball thrown from the right, from frame 20.
constexpr int kSecondFrom = 20;
Eigen::Vector2d SecondThrow(double t) {
  const double s = t - kSecondFrom / kFps;
  return {1150 - 500 * s, 620 - 850 * s + 500 * s * s};
}

TEST(TrackerTest, AnObjectThatAppearsAfterTheTrackIsEstablishedIsFoundByAFullScan) {
  auto scene = [](int k) {
    std::vector<BlobCandidate> c{Ball(Throw(k / kFps))};
    if (k >= kSecondFrom) c.push_back(Ball(SecondThrow(k / kFps), 8));
    return c;
  };
  const int n = 55;
  auto second = [](const Tracker& tracker) -> std::optional<TrackSummary> {
    for (const TrackSummary& s : tracker.Summaries()) {
      if (s.mean_radius_px < 9) return s;
    }
    return std::nullopt;
  };
  TrackerOptions whole;
  whole.window = false;
  Tracker every_frame(whole, cv::Size(1280, 720));
  EXPECT_EQ(StepSearching(&every_frame, n, scene), 0);
  ASSERT_TRUE(second(every_frame));
  EXPECT_EQ(second(every_frame)->first_frame, kSecondFrom);

  TrackerOptions options;
  Tracker windowed(options, cv::Size(1280, 720));
  // The first ball is in flight (established) from its seventh detection;
  // from then on most frames are searched in its window only.
  EXPECT_GT(StepSearching(&windowed, n, scene), n / 2);
  const std::optional<TrackSummary> s = second(windowed);
  ASSERT_TRUE(s) << "the second ball was never found";
  // Found at the first whole-frame search after it appeared, then followed
  // in its own window to the end.
  EXPECT_GT(s->first_frame, kSecondFrom);
  EXPECT_LT(s->first_frame, kSecondFrom + options.full_scan_interval);
  EXPECT_EQ(s->last_frame, n - 1);
  EXPECT_EQ(s->detections, n - s->first_frame);
}

TEST(TrackerTest, AnObjectLostForLongerThanMaxMissedIsFoundAgainAtOnce) {
  // The ball is hidden in frames 25-34, longer than max_missed: its track
  // ends, and while no track is established every frame is searched whole.
  auto scene = [](int k) {
    std::vector<BlobCandidate> c;
    if (k < 25 || k >= 35) c.push_back(Ball(Throw(k / kFps)));
    return c;
  };
  Tracker tracker(TrackerOptions{}, cv::Size(1280, 720));
  EXPECT_GT(StepSearching(&tracker, 55, scene), 10);
  bool again = false;
  for (const TrackSummary& s : tracker.Summaries()) {
    if (s.first_frame == 35 && s.last_frame == 54 && s.detections == 20) again = true;
  }
  EXPECT_TRUE(again) << "not found again from the frame it reappeared";
}

TEST(TrackerTest, WithoutAnEstablishedTrackEveryFrameIsSearchedWhole) {
  // A ball at rest (not in flight) never makes the tracker search windows.
  Tracker tracker(TrackerOptions{}, cv::Size(1280, 720));
  auto scene = [](int k) {
    return std::vector<BlobCandidate>{
        Ball(Eigen::Vector2d(640, 360) + Eigen::Vector2d(0.3 * std::sin(k), 0), 12)};
  };
  EXPECT_EQ(StepSearching(&tracker, 40, scene), 0);
}

}  // namespace
}  // namespace aerofit
