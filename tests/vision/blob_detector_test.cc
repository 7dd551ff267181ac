#include "aerofit/vision/blob_detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <random>

#include "aerofit/vision/backdrop.h"

namespace aerofit {
namespace {

// Composites an object over a background with its exact coverage (16x16
// samples per pixel): `inside(x, y)` says whether a point is covered,
// `colour(x, y)` the object's colour there.
cv::Mat Composite(const cv::Mat& background, const std::function<bool(double, double)>& inside,
                  const std::function<cv::Vec3d(double, double)>& colour, cv::Rect box,
                  double noise_sigma, unsigned seed) {
  cv::Mat f;
  background.convertTo(f, CV_64FC3);
  constexpr int S = 16;
  for (int y = box.y; y < box.y + box.height; ++y) {
    for (int x = box.x; x < box.x + box.width; ++x) {
      cv::Vec3d acc(0, 0, 0);
      int hits = 0;
      for (int a = 0; a < S; ++a) {
        for (int b = 0; b < S; ++b) {
          const double px = x - 0.5 + (b + 0.5) / S, py = y - 0.5 + (a + 0.5) / S;
          if (!inside(px, py)) continue;
          ++hits;
          acc += colour(px, py);
        }
      }
      const double alpha = static_cast<double>(hits) / (S * S);
      cv::Vec3d& p = f.at<cv::Vec3d>(y, x);
      p = p * (1 - alpha) + acc / (S * S);
    }
  }
  if (noise_sigma > 0) {
    cv::Mat noise(f.size(), CV_64FC3);
    cv::RNG rng(seed);
    rng.fill(noise, cv::RNG::NORMAL, 0, noise_sigma);
    f += noise;
  }
  cv::Mat out;
  f.convertTo(out, CV_8UC3);
  return out;
}

const BlobCandidate* Nearest(const std::vector<BlobCandidate>& c, const Eigen::Vector2d& p) {
  const BlobCandidate* best = nullptr;
  for (const BlobCandidate& b : c) {
    if (!best || (b.uv - p).norm() < (best->uv - p).norm()) best = &b;
  }
  return best;
}

class BlobDetectorTest : public ::testing::TestWithParam<double> {
 protected:
  cv::Mat background_ = MakeBackdrop(cv::Size(640, 360), 200, 4);
};

TEST_P(BlobDetectorTest, DiscCentroidOnATexturedBackground) {
  const double noise = GetParam();
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 10; ++trial) {
    // Half the discs over the sky, half over the tree line and grass.
    const Eigen::Vector2d c(60 + 500 * u(rng), 60 + 240 * u(rng));
    const double r = 5 + 10 * u(rng);
    // Orange, shaded from bright (top) to dark (bottom) like a lit ball.
    auto inside = [&](double x, double y) { return std::hypot(x - c.x(), y - c.y()) <= r; };
    auto colour = [&](double, double y) {
      const double shade = 0.75 - 0.25 * (y - c.y()) / r;
      return cv::Vec3d(40, 115, 235) * shade;
    };
    const cv::Rect box(static_cast<int>(c.x() - r - 3), static_cast<int>(c.y() - r - 3),
                       static_cast<int>(2 * r + 7), static_cast<int>(2 * r + 7));
    const cv::Mat frame = Composite(background_, inside, colour, box, noise, 100 + trial);
    cv::Mat bg = background_;
    if (noise > 0) bg = Composite(background_, inside, colour, cv::Rect(), noise, 900 + trial);
    BlobDetector detector(BlobDetectorOptions{}, background_);
    const std::vector<BlobCandidate> cands = detector.Detect(frame);
    const BlobCandidate* b = Nearest(cands, c);
    ASSERT_NE(b, nullptr) << "trial " << trial;
    const double tol = noise > 0 ? 0.1 : 0.05;
    EXPECT_NEAR(b->uv.x(), c.x(), tol) << "trial " << trial << " r " << r;
    EXPECT_NEAR(b->uv.y(), c.y(), tol) << "trial " << trial << " r " << r;
    EXPECT_NEAR(b->radius_px, r, 0.05 * r + 0.1) << "trial " << trial;
    EXPECT_GT(b->fill, 0.9);
    EXPECT_GT(b->Quality(), 0.9);
    EXPECT_FALSE(b->touches_border);
    EXPECT_GT(b->sigma_px, 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Noise, BlobDetectorTest, ::testing::Values(0.0, 2.0));

// defer_edge_fit: the candidates carry the binned profile instead of the fit,
// and FitDeferredEdge gives the fit of Detect without it, to the last bit.
TEST(BlobDetectorDeferredEdgeTest, TheDeferredFitIsTheImmediateOne) {
  const cv::Mat background = MakeBackdrop(cv::Size(640, 360), 200, 4);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  int fitted = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const Eigen::Vector2d c(60 + 500 * u(rng), 60 + 240 * u(rng));
    const double r = 4 + 12 * u(rng);
    auto inside = [&](double x, double y) { return std::hypot(x - c.x(), y - c.y()) <= r; };
    auto colour = [&](double, double y) {
      return cv::Vec3d(40, 115, 235) * (0.8 - 0.2 * (y - c.y()) / r);
    };
    const cv::Rect box(static_cast<int>(c.x() - r - 3), static_cast<int>(c.y() - r - 3),
                       static_cast<int>(2 * r + 7), static_cast<int>(2 * r + 7));
    const cv::Mat frame = Composite(background, inside, colour, box, 2.0, 300 + trial);
    BlobDetectorOptions deferred_options;
    deferred_options.defer_edge_fit = true;
    BlobDetector now(BlobDetectorOptions{}, background), later(deferred_options, background);
    const std::vector<BlobCandidate> a = now.Detect(frame);
    std::vector<BlobCandidate> b = later.Detect(frame);
    ASSERT_EQ(a.size(), b.size()) << "trial " << trial;
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].deferred_edge, nullptr);
      EXPECT_EQ(b[i].edge_radius_px, 0.0);
      EXPECT_EQ(a[i].uv, b[i].uv);
      FitDeferredEdge(&b[i]);
      EXPECT_EQ(b[i].deferred_edge, nullptr);
      EXPECT_EQ(a[i].edge_radius_px, b[i].edge_radius_px) << "trial " << trial;
      EXPECT_EQ(a[i].sigma_edge_radius_px, b[i].sigma_edge_radius_px) << "trial " << trial;
      EXPECT_EQ(a[i].edge_axis, b[i].edge_axis) << "trial " << trial;
      fitted += a[i].edge_radius_px > 0;
    }
  }
  EXPECT_GE(fitted, 6);
}

TEST(BlobDetectorStreakTest, MotionBlurCentroidIsTheMidExposurePosition) {
  const cv::Mat background = MakeBackdrop(cv::Size(640, 360), 250, 9);
  // A disc of radius 8 swept over 20 px during the exposure, decelerating
  // slightly: the coverage is averaged over 64 sub-positions.
  const Eigen::Vector2d p0(200.3, 120.6), v(18.0, 8.0);
  std::vector<Eigen::Vector2d> pos;
  for (int i = 0; i < 64; ++i) {
    const double s = (i + 0.5) / 64 - 0.5;
    pos.push_back(p0 + v * s);
  }
  cv::Mat acc = cv::Mat::zeros(background.size(), CV_64FC3);
  for (const Eigen::Vector2d& p : pos) {
    auto inside = [&](double x, double y) { return std::hypot(x - p.x(), y - p.y()) <= 8.0; };
    auto colour = [](double, double) { return cv::Vec3d(30, 200, 250); };
    cv::Mat f = Composite(background, inside, colour, cv::Rect(175, 100, 50, 42), 0, 0);
    cv::Mat fd;
    f.convertTo(fd, CV_64FC3);
    acc += fd / 64.0;
  }
  cv::Mat frame;
  acc.convertTo(frame, CV_8UC3);
  BlobDetector detector(BlobDetectorOptions{}, background);
  const std::vector<BlobCandidate> cands = detector.Detect(frame);
  const BlobCandidate* b = Nearest(cands, p0);
  ASSERT_NE(b, nullptr);
  EXPECT_NEAR(b->uv.x(), p0.x(), 0.05);
  EXPECT_NEAR(b->uv.y(), p0.y(), 0.05);
  // The streak is elongated along the motion, still a fairly solid shape.
  EXPECT_GT(b->major_px / b->minor_px, 1.4);
  EXPECT_NEAR(std::abs(std::cos(b->angle - std::atan2(v.y(), v.x()))), 1.0, 0.02);
  EXPECT_GT(b->fill, 0.7);
}

TEST(BlobDetectorShapeTest, NonConvexShapesScoreLower) {
  const cv::Mat background(360, 640, CV_8UC3, cv::Scalar(200, 180, 160));
  cv::Mat frame = background.clone();
  // An L (like a person's limbs) and a ball.
  cv::rectangle(frame, cv::Rect(100, 100, 12, 70), cv::Scalar(40, 40, 60), cv::FILLED);
  cv::rectangle(frame, cv::Rect(100, 158, 60, 12), cv::Scalar(40, 40, 60), cv::FILLED);
  cv::circle(frame, cv::Point(400, 200), 15, cv::Scalar(40, 110, 230), cv::FILLED, cv::LINE_AA);
  BlobDetector detector(BlobDetectorOptions{}, background);
  const std::vector<BlobCandidate> c = detector.Detect(frame);
  const BlobCandidate* ell = Nearest(c, Eigen::Vector2d(120, 150));
  const BlobCandidate* ball = Nearest(c, Eigen::Vector2d(400, 200));
  ASSERT_TRUE(ell && ball);
  ASSERT_NE(ell, ball);
  EXPECT_LT(ell->fill, 0.75);
  EXPECT_GT(ball->fill, 0.9);
  EXPECT_LT(ell->Quality(), 0.5 * ball->Quality());
}

TEST(BlobDetectorShapeTest, ColourModelScoresTheRightColour) {
  const cv::Mat background(360, 640, CV_8UC3, cv::Scalar(200, 180, 160));
  cv::Mat frame = background.clone();
  cv::circle(frame, cv::Point(200, 200), 12, cv::Scalar(40, 200, 40), cv::FILLED,
             cv::LINE_AA);  // green
  cv::circle(frame, cv::Point(400, 200), 12, cv::Scalar(40, 40, 200), cv::FILLED,
             cv::LINE_AA);  // red
  BlobDetectorOptions o;
  o.colour = ColourModel::Parse("hsv:35-85,80-255,60-255");
  BlobDetector detector(o, background);
  const std::vector<BlobCandidate> c = detector.Detect(frame);
  const BlobCandidate* green = Nearest(c, Eigen::Vector2d(200, 200));
  const BlobCandidate* red = Nearest(c, Eigen::Vector2d(400, 200));
  ASSERT_TRUE(green && red);
  EXPECT_GT(green->colour_score, 0.9);
  EXPECT_LT(red->colour_score, 0.01);
}

TEST(BlobDetectorShapeTest, ObjectAtTheImageEdgeIsMarked) {
  const cv::Mat background(360, 640, CV_8UC3, cv::Scalar(200, 180, 160));
  cv::Mat frame = background.clone();
  cv::circle(frame, cv::Point(3, 200), 12, cv::Scalar(40, 40, 200), cv::FILLED);
  BlobDetector detector(BlobDetectorOptions{}, background);
  const std::vector<BlobCandidate> c = detector.Detect(frame);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_TRUE(c[0].touches_border);
}

TEST(BlobDetectorShapeTest, SplitsTheObjectFromWhatItPasses) {
  // A ball in front of a dark post: one blob; DetectNear, given the ball's
  // colour and size, finds the ball alone.
  const cv::Mat background = MakeBackdrop(cv::Size(640, 360), 250, 2);
  cv::Mat scene = background.clone();
  cv::rectangle(scene, cv::Rect(300, 110, 16, 80), cv::Scalar(50, 45, 40), cv::FILLED);
  const Eigen::Vector2d c(318.4, 150.7);
  const double r = 11.0;
  auto inside = [&](double x, double y) { return std::hypot(x - c.x(), y - c.y()) <= r; };
  auto colour = [](double, double) { return cv::Vec3d(40, 115, 235); };
  const cv::Mat frame = Composite(scene, inside, colour, cv::Rect(300, 130, 40, 40), 0, 0);
  BlobDetector detector(BlobDetectorOptions{}, background);  // the post is not background
  const std::vector<BlobCandidate> cands = detector.Detect(frame);
  const BlobCandidate* merged = Nearest(cands, c);
  ASSERT_NE(merged, nullptr);
  EXPECT_GT(merged->area_px, 2 * std::numbers::pi * r * r) << "ball and post in one blob";
  BlobCandidate ball;
  ASSERT_TRUE(
      detector.DetectNear(frame, c + Eigen::Vector2d(2, -1), r, cv::Vec3f(40, 115, 235), &ball));
  EXPECT_NEAR(ball.uv.x(), c.x(), 0.5);
  EXPECT_NEAR(ball.uv.y(), c.y(), 0.5);
  EXPECT_NEAR(ball.radius_px, r, 1.0);
  EXPECT_GE(ball.sigma_px, 0.5);
  // Nothing of a blue colour is there.
  EXPECT_FALSE(detector.DetectNear(frame, c, r, cv::Vec3f(230, 60, 30), &ball));
}

}  // namespace
}  // namespace aerofit
