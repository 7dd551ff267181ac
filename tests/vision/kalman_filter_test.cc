#include "aerofit/vision/kalman_filter.h"

#include <gtest/gtest.h>

#include <random>

namespace aerofit {
namespace {

// A parabola in the image (constant acceleration) is the filter's own model:
// with exact measurements at irregular times it converges to the true state.
TEST(ConstantAccelerationFilterTest, LearnsAParabolaFromIrregularSamples) {
  const Eigen::Vector2d p0(100, 600), v0(400, -900), a(-30, 1000);
  auto truth = [&](double t) -> Eigen::Vector2d { return p0 + v0 * t + 0.5 * a * t * t; };
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> dt(0.02, 0.07);
  std::normal_distribution<double> noise(0.0, 0.3);
  ConstantAccelerationFilter f(1e3, 0.0, truth(0.0), Eigen::Vector2d::Zero(),
                               Eigen::Vector2d::Zero(), Eigen::Vector3d(1, 2000, 3000));
  double t = 0.0;
  for (int i = 0; i < 60; ++i) {
    t += dt(rng);
    f.Predict(t);
    f.Update(truth(t) + Eigen::Vector2d(noise(rng), noise(rng)), 0.3);
  }
  EXPECT_LT((f.position() - truth(t)).norm(), 0.5);
  EXPECT_LT((f.velocity() - (v0 + a * t)).norm(), 15.0);
  EXPECT_LT((f.acceleration() - a).norm(), 100.0);
  // Prediction one frame ahead lands on the parabola.
  f.Predict(t + 0.04);
  EXPECT_LT((f.position() - truth(t + 0.04)).norm(), 1.0);
  // Its variance is consistent with the errors it makes (about 0.1-1 px).
  EXPECT_GT(f.PositionVariance().maxCoeff(), 1e-3);
  EXPECT_LT(f.PositionVariance().maxCoeff(), 1.0);
}

TEST(ConstantAccelerationFilterTest, GatingDistanceGrowsWithMissedFrames) {
  ConstantAccelerationFilter f(1e8, 0.0, Eigen::Vector2d(0, 0), Eigen::Vector2d(100, 0),
                               Eigen::Vector2d(0, 500), Eigen::Vector3d(0.3, 5, 50));
  const Eigen::Vector2d off(4, 4);
  f.Predict(1.0 / 30);
  const double d_one = f.Distance2(f.position() + off, 0.3);
  f.Predict(5.0 / 30);
  const double d_five = f.Distance2(f.position() + off, 0.3);
  EXPECT_GT(d_one, 4 * d_five);
}

TEST(ConstantAccelerationFilterTest, PredictingBackAndForthReturnsTheState) {
  ConstantAccelerationFilter f(1e6, 1.0, Eigen::Vector2d(10, 20), Eigen::Vector2d(30, -40),
                               Eigen::Vector2d(5, 9.8), Eigen::Vector3d(0.5, 3, 10));
  const Eigen::Vector2d p = f.position();
  const Eigen::Vector2d var = f.PositionVariance();
  f.Predict(0.8);  // backwards
  EXPECT_NEAR(f.position().x(), 10 - 30 * 0.2 + 0.5 * 5 * 0.04, 1e-12);
  EXPECT_GT(f.PositionVariance().x(), var.x());
  f.Predict(1.0);
  EXPECT_LT((f.position() - p).norm(), 1e-12);
}

}  // namespace
}  // namespace aerofit
