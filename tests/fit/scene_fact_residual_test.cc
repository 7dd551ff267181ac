// SceneFactResidual (scene_fact_residual.h): facts clicked in a frame are
// zero at the camera that took it, move as the camera is turned off it by
// the amount geometry says, carry the clicks' sigma, and have Jets equal to
// central differences; with the camera's distortion too.
#include "aerofit/fit/scene_fact_residual.h"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "aerofit/core/error.h"

namespace aerofit {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Scene {
  CameraModel base;
  std::array<double, kCameraBlockSize> block{};
};

// An 852x480 phone 7 m from the flight plane, turned 6 degrees, pitched 3,
// rolled 2; with `distort`, a phone lens's barrel distortion.
Scene PhoneScene(bool distort) {
  Scene s;
  s.base.width = 852;
  s.base.height = 480;
  const double f = 740.0;
  s.base.K << f, 0, 426, 0, f, 240, 0, 0, 1;
  if (distort) s.base.dist << -0.12, 0.03, 0.001, -0.0005, 0.0;
  s.block = {f, 426.0, 240.0, 7.0, 6 * kDeg, 3 * kDeg, 2 * kDeg, 2.4, 2.6};
  return s;
}

Eigen::Vector2d Pixel(const Scene& s, const Vec3<double>& p_W) {
  Eigen::Vector2d uv;
  EXPECT_TRUE(ProjectWithBlock<double>(s.base, s.block.data(), p_W, &uv));
  return uv;
}

SceneFactObservation Fact(SceneFactKind kind, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                          double distance = 0.0) {
  SceneFactObservation f;
  f.kind = kind;
  f.uv[0] = a;
  f.uv[1] = b;
  f.sigma_px = 1.0;
  f.distance = distance;
  f.key = "scene_facts[0]";
  f.source = "(test): key 'scene_facts[0]'";
  return f;
}

// A post 11 m from the camera; the horizon 1 km away in two directions in
// view; two points of the flight plane 3 m apart.
std::array<SceneFactObservation, 3> FactsOf(const Scene& s) {
  const Vec3<double> c(2.4, -7.0, 2.6);
  auto far = [&](double az_deg) {
    const double a = (6.0 + az_deg) * kDeg;
    return Pixel(s, c + 1e5 * Vec3<double>(std::sin(a), std::cos(a), 0.0));
  };
  return {
      Fact(SceneFactKind::kVerticalLine, Pixel(s, {3.5, 4.0, 0.3}), Pixel(s, {3.5, 4.0, 3.2})),
      Fact(SceneFactKind::kHorizon, far(-15.0), far(12.0)),
      Fact(SceneFactKind::kPlanePoints, Pixel(s, {1.0, 0.0, 1.0}), Pixel(s, {4.0, 0.0, 1.0}), 3.0)};
}

double Residual0(const SceneFactObservation& f, const Scene& s, const double* block, int i = 0) {
  SceneFactResidual r(&s.base, f, s.block.data());
  double res[2] = {0, 0};
  EXPECT_TRUE(r(block, res));
  return res[i];
}

TEST(SceneFactResidual, ZeroAtTheCameraThatSawIt) {
  for (bool distort : {false, true}) {
    const Scene s = PhoneScene(distort);
    for (const SceneFactObservation& f : FactsOf(s)) {
      SceneFactResidual r(&s.base, f, s.block.data());
      double res[2] = {1, 1};
      ASSERT_TRUE(r(s.block.data(), res));
      for (int i = 0; i < f.residual_count(); ++i) {
        EXPECT_NEAR(res[i], 0.0, 1e-6) << SceneFactKindName(f.kind) << " distort " << distort;
      }
    }
  }
}

TEST(SceneFactResidual, MovesAsTheCameraTurnsOffTheFact) {
  const Scene s = PhoneScene(false);
  const auto facts = FactsOf(s);
  // A roll of 0.5 degree tilts the post's image by 0.5 degree: its residual,
  // in g = sin(angle) over its sigma, is the angle over the sigma.
  std::array<double, kCameraBlockSize> b = s.block;
  b[kRoll] += 0.5 * kDeg;
  SceneFactResidual line(&s.base, facts[0], s.block.data());
  const double z_line = Residual0(facts[0], s, b.data());
  EXPECT_NEAR(std::abs(z_line) * line.sigma()[0], std::sin(0.5 * kDeg), 0.1 * std::sin(0.5 * kDeg));
  // Its sigma: one pixel at either end of a 260 px segment, sqrt(2)/260
  // radians, within the segment's foreshortening.
  const double length = (facts[0].uv[1] - facts[0].uv[0]).norm();
  EXPECT_NEAR(line.sigma()[0], std::sqrt(2.0) / length, 0.15 * std::sqrt(2.0) / length);
  // Pitch by 0.3 degree: each horizon ray is 0.3 degree off the level.
  b = s.block;
  b[kCameraPitch] += 0.3 * kDeg;
  SceneFactResidual horizon(&s.base, facts[1], s.block.data());
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(std::abs(Residual0(facts[1], s, b.data(), i)) * horizon.sigma()[i],
                std::sin(0.3 * kDeg), 0.05 * std::sin(0.3 * kDeg));
    // One pixel at f = 740: 1/740 radians.
    EXPECT_NEAR(horizon.sigma()[i], 1.0 / 740.0, 0.1 / 740.0);
  }
  // The plane 10% further: the points 10% further apart.
  b = s.block;
  b[kDistance] *= 1.1;
  SceneFactResidual plane(&s.base, facts[2], s.block.data());
  EXPECT_NEAR(Residual0(facts[2], s, b.data()) * plane.sigma()[0], 0.3, 0.03);
}

TEST(SceneFactResidual, JetsEqualCentralDifferences) {
  for (bool distort : {false, true}) {
    const Scene s = PhoneScene(distort);
    std::array<double, kCameraBlockSize> b = s.block;
    b[kRoll] += 0.7 * kDeg;
    b[kFocal] *= 1.05;
    for (const SceneFactObservation& f : FactsOf(s)) {
      std::unique_ptr<ceres::CostFunction> cost(
          SceneFactResidual::Create(&s.base, f, s.block.data()));
      const double* blocks[] = {b.data()};
      ceres::NumericDiffOptions nd;
      nd.ridders_relative_initial_step_size = 1e-4;
      const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
      const ceres::GradientChecker checker(cost.get(), no_manifolds, nd);
      ceres::GradientChecker::ProbeResults results;
      EXPECT_TRUE(checker.Probe(blocks, 1e-6, &results))
          << SceneFactKindName(f.kind) << " distort " << distort << "\n"
          << results.error_log;
    }
  }
}

TEST(SceneFactResidual, APlanePointAboveTheHorizonIsRefusedNamingTheFact) {
  const Scene s = PhoneScene(false);
  // Straight along the plane's own direction, away from the camera: with the
  // camera looking along +y, a ray pointing back (-y) never meets y = 0.
  const SceneFactObservation f =
      Fact(SceneFactKind::kPlanePoints, Eigen::Vector2d(100, 100), Eigen::Vector2d(200, 100), 1.0);
  std::array<double, kCameraBlockSize> behind = s.block;
  behind[kYaw] = 180 * kDeg;  // the camera turned its back on the plane
  try {
    SceneFactResidual r(&s.base, f, behind.data());
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scene_facts[0]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace aerofit
