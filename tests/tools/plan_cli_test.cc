// aerofit plan, run as a user runs it: the example design with a target, a
// sweep, a ranking and a plot; an observations file as a design; and every
// bad input refused with exit 2, a message naming the key, no output file.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "test_util.h"
#include "tools/cli_util.h"

namespace aerofit::testing {
namespace {

std::string PlanDir() { return SourceDir() + "/datasets/plan"; }

TEST(PlanCli, PlansTheExampleDesignWithTargetSweepRankAndPlot) {
  const std::string dir = TempDir("plan-example");
  const RunResult r =
      RunAerofit("plan '" + PlanDir() +
                     "/ball_side.json' --target cd=0.01% --sweep fps=15:120:4 --sweep cameras=1 "
                     "--rank d-optimal --plot plan.png --out plan.json",
                 dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json p = nlohmann::json::parse(ReadText(dir + "/plan.json"));
  EXPECT_EQ(p["format"], "aerofit.plan/1");
  EXPECT_TRUE(p["covariance"]["identifiable"].get<bool>());
  const double sigma = p["parameters"]["surface.cd"]["sigma"].get<double>();
  EXPECT_GT(sigma, 0.0);
  // Throws for cd to 0.01%: ceil((sigma / 1e-5)^2) of the one-throw design.
  ASSERT_EQ(p["targets"].size(), 1u);
  const long copies = p["targets"][0]["copies"].get<long>();
  EXPECT_EQ(copies, static_cast<long>(std::ceil((sigma / 1e-5) * (sigma / 1e-5) - 1e-9)));
  EXPECT_EQ(p["targets"][0]["scaling"], "1/sqrt(n)");
  ASSERT_EQ(p["sweeps"].size(), 2u);
  const nlohmann::json& fps = p["sweeps"][0]["points"];
  ASSERT_EQ(fps.size(), 4u);
  // More frames, smaller sigma.
  EXPECT_GT(fps[0]["sigma"]["surface.cd"].get<double>(),
            fps[3]["sigma"]["surface.cd"].get<double>());
  EXPECT_EQ(p["ranking"]["order"].size(), 6u);  // the design and five sweep points
  EXPECT_EQ(p["ranking"]["order"][0]["design"], "fps=120");
  EXPECT_TRUE(std::filesystem::exists(dir + "/plan.png"));
  // The fit report's words.
  EXPECT_NE(r.output.find("parameter                 value        sigma"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("sigma scales as 1/sqrt(n)"), std::string::npos) << r.output;
}

TEST(PlanCli, AnObservationsFileIsADesign) {
  const std::string dir = TempDir("plan-observations");
  const RunResult r = RunAerofit(
      "plan '" + PaperDir() + "/observations/balls.json' --free cd,cm --out plan.json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json p = nlohmann::json::parse(ReadText(dir + "/plan.json"));
  EXPECT_EQ(p["free_parameters"], 2);
  EXPECT_GT(p["parameters"]["surface.cm"]["sigma"].get<double>(), 0.0);
}

TEST(PlanCli, ACmThatNoObservationDependsOnIsReported) {
  const std::string dir = TempDir("plan-unidentifiable");
  nlohmann::json d = nlohmann::json::parse(ReadText(PlanDir() + "/ball_side.json"));
  nlohmann::json s = nlohmann::json::parse(ReadText(PlanDir() + "/ball.json"));
  s["launch"]["spin"] = {0, 0, 0};
  d["scenario"] = s;
  WriteText(dir + "/d.json", d.dump());
  const RunResult r = RunAerofit("plan d.json --out plan.json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json p = nlohmann::json::parse(ReadText(dir + "/plan.json"));
  EXPECT_FALSE(p["covariance"]["identifiable"].get<bool>());
  EXPECT_NE(p["unidentifiable"].dump().find("surface.cm has no effect"), std::string::npos);
  EXPECT_NE(r.output.find("NOT IDENTIFIABLE"), std::string::npos);
}

// A bad input: exit 2, `words` in the message, nothing written.
void ExpectRefused(const std::string& design_change, const std::string& args,
                   const std::string& words) {
  const std::string dir = TempDir("plan-bad");
  nlohmann::json d = nlohmann::json::parse(ReadText(PlanDir() + "/ball_side.json"));
  d["scenario"] = PlanDir() + "/ball.json";
  if (!design_change.empty()) d.merge_patch(nlohmann::json::parse(design_change));
  WriteText(dir + "/d.json", d.dump());
  const RunResult r = RunAerofit("plan d.json " + args + " --out plan.json --plot plan.png", dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(words), std::string::npos) << r.output;
  EXPECT_EQ(CountFiles(dir), 1) << "something was written: " << r.output;
}

TEST(PlanCli, BadDesignsExit2NamingTheKey) {
  ExpectRefused(R"({"cameras": {"side": {"fps": 0}}})", "", "cameras.side.fps");
  ExpectRefused(R"({"cameras": {"side": {"yaw_deg": 180}}})", "", "no camera sees the flight");
  ExpectRefused(R"({"cameras": {"side": {"zoom": 2}}})", "", "cameras.side.zoom");
  ExpectRefused(R"({"cameras": {"side": {"exposure": 0.5}}})", "", "cameras.side.exposure");
  ExpectRefused(R"({"throws": 0})", "", "throws");
  ExpectRefused(R"({"launches": {"speed": [25, 18], "count": 3}})", "", "launches.speed");
  ExpectRefused("", "--sweep fps=30:10", "--sweep fps=30:10: a sweep with no points");
  ExpectRefused("", "--sweep fps=", "a sweep with no points");
  ExpectRefused("", "--sweep fps=15:120:0", "a sweep with no points");
  ExpectRefused("", "--sweep zoom=1:2", "--sweep zoom");
  ExpectRefused("", "--sweep fps=0,30", "--sweep fps");
  ExpectRefused("", "--sweep cameras=2", "--sweep cameras");
  ExpectRefused("", "--free cd,cdd", "cdd");
  ExpectRefused("", "--target cd=two", "--target cd=two");
  ExpectRefused("", "--target cl=2%", "--target cl");
  ExpectRefused("", "--rank best", "--rank best");
}

TEST(PlanCli, AnOutputInAMissingDirectoryIsRefusedFirst) {
  const std::string dir = TempDir("plan-outdir");
  const RunResult r =
      RunAerofit("plan '" + PlanDir() + "/ball_side.json' --out missing/plan.json", dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--out"), std::string::npos) << r.output;
  EXPECT_EQ(CountFiles(dir), 0);
}

}  // namespace
}  // namespace aerofit::testing
