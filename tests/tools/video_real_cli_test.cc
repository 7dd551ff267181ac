// `aerofit video` on the real phone clips of ../shared/datasets/real (read in
// place; skipped when absent): the backyard free throw goes through with
// nothing given but the ball, using only its free arc (split at the rim
// contact, the two false detections after it unused), and reports cd,
// the classical CD and their sigmas; the green ball, whose mass is unknown,
// reports the ballistic coefficient. Nothing here is compared with a
// published value: the figures are printed for docs/REAL_DATA.md.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "real_data_dir.h"
#include "test_util.h"
#include "tools/cli_util.h"

namespace aerofit::testing {
namespace {

class RealVideo : public ::testing::Test {
 protected:
  void SetUp() override {
    real_ = RealDataDir();
    if (real_.empty()) GTEST_SKIP() << kRealDataAbsent << ": real-footage tests skipped";
  }
  std::string real_;
};

TEST_F(RealVideo, FreeThrowUsesItsFreeArcAndGivesCdWithASigma) {
  const std::string dir = TempDir("video-real-freethrow");
  const RunResult r = RunAerofit(
      "video " + real_ + "/basketball_freethrow_side_FreeThrow.mp4 --ball basketball --out ft.json",
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json fit = nlohmann::json::parse(ReadText(dir + "/ft.json"));
  const auto& used = fit["clip"]["frames_used"];
  // The rim contact is at 125 and the false detections at 128 and 130.
  EXPECT_LE(used[1].get<int>(), 124) << used;
  EXPECT_GE(used[0].get<int>(), 90) << used;
  const auto& cd = fit["families"]["surface"]["cd"];
  const auto& classical = fit["classical"]["ball"];
  std::printf(
      "[ real     ] free throw frames %d-%d: cd %.3f +- %.3f, CD %.2f +- %.2f, "
      "chi2_red %.2f, cm free %d\n",
      used[0].get<int>(), used[1].get<int>(), cd["value"].get<double>(),
      cd["sigma_scaled"].get<double>(), classical["cd"].get<double>(),
      classical["cd_sigma_scaled"].get<double>(), fit["model"]["chi2_reduced"].get<double>(),
      fit["clip"]["cm"]["free"].get<bool>());
  EXPECT_GT(cd["sigma_scaled"].get<double>(), 0.0);
  EXPECT_TRUE(std::isfinite(classical["cd_sigma_scaled"].get<double>()));
  // A reduced chi-square above 2 is warned about, and the sigmas are scaled.
  if (fit["model"]["chi2_reduced"].get<double>() > 2.0) {
    EXPECT_GT(cd["sigma_scaled"].get<double>(), cd["sigma"].get<double>());
    EXPECT_NE(r.output.find("reduced chi"), std::string::npos) << r.output;
  }
}

TEST_F(RealVideo, GreenBallWithoutAMassGivesTheBallisticCoefficient) {
  const std::string dir = TempDir("video-real-green");
  const RunResult r =
      RunAerofit("video " + real_ +
                     "/green_ball_throw_bounces_PV_3.mp4 --diameter 0.065 "
                     "--colour hsv:35-85,80-255,60-255 --frames 40-54 --out gb.json",
                 dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json fit = nlohmann::json::parse(ReadText(dir + "/gb.json"));
  const auto& c = fit["classical"]["ball"];
  EXPECT_FALSE(c["mass_known"].get<bool>());
  ASSERT_TRUE(c["ballistic_coefficient"].is_number()) << c;
  std::printf(
      "[ real     ] green ball: ballistic coefficient %.2f +- %.2f kg/m^2 (lower 95%% %.2f)\n",
      c["ballistic_coefficient"].get<double>(), c["ballistic_coefficient_sigma"].get<double>(),
      c["ballistic_coefficient_lower_95"].get<double>());
  EXPECT_GT(c["ballistic_coefficient"].get<double>(), 0.0);
  EXPECT_NE(r.output.find("ballistic coefficient"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace aerofit::testing
