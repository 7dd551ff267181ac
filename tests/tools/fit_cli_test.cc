// aerofit fit and aerofit invariance, run as a user runs them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "test_util.h"
#include "tools/cli_util.h"

namespace aerofit::testing {
namespace {

const char* kBall = R"("scenario": {
      "body": {"kind": "sphere", "radius": 0.036, "n_lat": 8, "n_lon": 12, "mass": 0.057},
      "coefficients": {"cd": 0.1, "cm": 0.01},
      "launch": {"speed": 20, "pitch_deg": 10, "height": 1, "spin": [0, 50, 0], "spin_frame": "world"}})";

std::string Observations(const std::string& endpoints) {
  return std::string(
             R"({"format": "aerofit.observations/1", "flights": [{"name": "a", "object": "ball", )") +
         kBall + ", \"endpoints\": {" + endpoints + "}}]}";
}

TEST(FitCli, FitsThePaperBallsAndWritesTheReport) {
  const std::string dir = TempDir("fit-balls");
  const RunResult r = RunAerofit(
      "fit '" + PaperDir() + "/observations/balls.json' --free cd,cm --out fit.json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json f = nlohmann::json::parse(ReadText(dir + "/fit.json"));
  EXPECT_EQ(f["format"], "aerofit.fit/1");
  EXPECT_TRUE(f["converged"].get<bool>());
  EXPECT_GT(f["families"]["surface"]["cd"]["sigma"].get<double>(), 0.0);
  EXPECT_TRUE(f["classical"].contains("tennis"));
  EXPECT_TRUE(f["model"].contains("aic"));
  EXPECT_EQ(f["covariance"]["parameters"].size(), 2u);
  EXPECT_NE(r.output.find("surface.cd"), std::string::npos);  // the stderr table
}

// --polish (nuisance_polish.h): the rounds in the report and the summary;
// the fit itself is the same where every flight's nuisances were at their
// best already.
TEST(FitCli, PolishWritesItsRounds) {
  const std::string dir = TempDir("fit-polish");
  const std::string balls = "'" + PaperDir() + "/observations/balls.json' --free cd,cm,speed";
  const RunResult plain = RunAerofit("fit " + balls + " --out plain.json", dir);
  const RunResult r = RunAerofit("fit " + balls + " --polish --out fit.json", dir);
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json p = nlohmann::json::parse(ReadText(dir + "/plain.json"));
  const nlohmann::json f = nlohmann::json::parse(ReadText(dir + "/fit.json"));
  EXPECT_FALSE(p.contains("polish"));
  ASSERT_TRUE(f.contains("polish"));
  const nlohmann::json& rounds = f["polish"]["rounds"];
  ASSERT_GE(rounds.size(), 1u);
  EXPECT_GT(rounds[0]["flights"].get<int>(), 0);
  for (const char* k : {"pooled", "given", "measured_spin", "turned_spin"}) {
    EXPECT_TRUE(rounds[0]["moved_from"].contains(k)) << k;
  }
  EXPECT_LE(rounds.back()["chi2_solved"].get<double>(),
            rounds[0]["chi2_before"].get<double>() + 1e-6);
  EXPECT_LE(f["model"]["chi2"].get<double>(), p["model"]["chi2"].get<double>() + 0.1);
  EXPECT_NE(r.output.find("nuisance polish"), std::string::npos) << r.output;
}

TEST(FitCli, UnidentifiableProblemIsSaidInPlainWords) {
  const std::string dir = TempDir("fit-unident");
  WriteText(dir + "/o.json", Observations(R"("x_end": {"value": 20, "sigma": 0.1})"));
  const RunResult r = RunAerofit("fit o.json --free cd,cm --out fit.json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json f = nlohmann::json::parse(ReadText(dir + "/fit.json"));
  EXPECT_FALSE(f["covariance"]["identifiable"].get<bool>());
  EXPECT_TRUE(f["families"]["surface"]["cd"]["sigma"].is_null());
  const std::string words = f["unidentifiable"].dump();
  EXPECT_NE(words.find("cannot tell apart"), std::string::npos) << words;
  EXPECT_NE(words.find("surface.cd"), std::string::npos);
  EXPECT_NE(r.output.find("NOT IDENTIFIABLE"), std::string::npos);
}

TEST(FitCli, NonConvergedFitExitsOneAndWritesNothing) {
  const std::string dir = TempDir("fit-noconv");
  WriteText(
      dir + "/o.json",
      Observations(
          R"("x_end": {"value": 18, "sigma": 0.01}, "t_end": {"value": 1.1, "sigma": 0.001})"));
  const RunResult r = RunAerofit("fit o.json --free cd,cm --max-iterations 1 --out fit.json", dir);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/fit.json"));
}

TEST(FitCli, BadObservationFilesExitTwoNamingFileAndKey) {
  const std::string dir = TempDir("fit-bad");
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases = {
      {Observations(R"("x_end": {"interval": [5, 3]})"), "flights[0].endpoints.x_end.interval"},
      {Observations(R"("x_end": {"value": 5, "sigma": 0})"), "flights[0].endpoints.x_end.sigma"},
      {Observations(R"("x_end": {"value": 5})"), "flights[0].endpoints.x_end.sigma"},
      {Observations(R"("x_end": {"value": NaN, "sigma": 1})"), "not valid JSON"},
      {Observations(R"("x_edn": {"value": 5, "sigma": 1})"), "flights[0].endpoints.x_edn"},
      {R"({"format": "aerofit.observations/1"})", "flights"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string name = "bad" + std::to_string(i) + ".json";
    WriteText(dir + "/" + name, cases[i].text);
    const RunResult r = RunAerofit("fit " + name + " --out fit.json", dir);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(name), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(cases[i].expected), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir + "/fit.json"));
  }
  WriteText(dir + "/good.json", Observations(R"("x_end": {"value": 18, "sigma": 0.1})"));
  RunResult r = RunAerofit("fit good.json --free nosuchobject.cd --out fit.json", dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("nosuchobject"), std::string::npos);
  r = RunAerofit("fit good.json --magnus-law quadratic --out fit.json", dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = RunAerofit("fit good.json --per-flight --bootstrap 5 --out fit.json", dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = RunAerofit("fit good.json --csv t.csv --out fit.json", dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--per-flight"), std::string::npos) << r.output;
  r = RunAerofit("fit good.json --bootstrap -3 --out fit.json", dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--bootstrap"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/fit.json"));
}

TEST(FitCli, PerFlightWritesTheTableAsJsonAndCsv) {
  const std::string dir = TempDir("fit-per-flight");
  const RunResult r = RunAerofit("fit '" + PaperDir() +
                                     "/observations/balls.json' --free cd --per-flight --out "
                                     "pf.json --csv pf.csv --threads 2",
                                 dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json f = nlohmann::json::parse(ReadText(dir + "/pf.json"));
  EXPECT_EQ(f["format"], "aerofit.per_flight/1");
  ASSERT_GE(f["flights"].size(), 3u);
  for (const auto& row : f["flights"]) {
    EXPECT_TRUE(row.contains("cd")) << row.dump();
    EXPECT_TRUE(row.contains("classical")) << row.dump();
  }
  const std::string csv = ReadText(dir + "/pf.csv");
  EXPECT_EQ(csv.rfind("name,object,family,converged", 0), 0u);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')),
            f["flights"].size() + 1);
  EXPECT_NE(r.output.find("fit --per-flight"), std::string::npos) << r.output;
}

TEST(FitCli, TheLumpedDiscBesideTheElementModel) {
  // The same landings and the same tables, fitted with Hummel & Hubbard's
  // lumped model (datasets/published/fits): the report names its
  // coefficients, and the comparison with the element model is by the
  // reports' chi2, AIC and BIC (README section 7).
  const std::string dir = TempDir("fit-lumped");
  const std::string fits = SourceDir() + "/datasets/published/fits/";
  RunResult r = RunAerofit(
      "fit '" + fits + "paper_frisbee_lumped.json' --free CL0,CD0,CM0 --out lumped.json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json f = nlohmann::json::parse(ReadText(dir + "/lumped.json"));
  const nlohmann::json& block = f["families"]["lumped"];
  EXPECT_EQ(block["family"], "lumped");
  for (const char* name : {"CL0", "CD0", "CM0"}) {
    EXPECT_TRUE(block[name]["free"].get<bool>()) << name;
    EXPECT_GT(block[name]["sigma"].get<double>(), 0.0) << name;
  }
  EXPECT_FALSE(block["CMq"]["free"].get<bool>());
  EXPECT_EQ(f["model"]["free_parameters"], 3);
  EXPECT_TRUE(f["classical"].contains("frisbee"));
  r = RunAerofit("fit '" + PaperDir() + "/observations/frisbee.json' --out element.json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json e = nlohmann::json::parse(ReadText(dir + "/element.json"));
  EXPECT_EQ(e["model"]["free_parameters"], 3);
  EXPECT_EQ(e["model"]["observations"], f["model"]["observations"]);
  // Both are finite numbers on the same four observations: which one is
  // smaller is the finding, not the test's business.
  EXPECT_TRUE(std::isfinite(f["model"]["aic"].get<double>()));
  EXPECT_TRUE(std::isfinite(e["model"]["aic"].get<double>()));

  // The tunnel tables, all six tunnel coefficients free: a table has no
  // rates, so CMq, CRr, CRp, CNr stay fixed.
  r = RunAerofit("fit '" + fits + "potts_crowther_lumped.json' --free CL0,CLa,CD0,CDa,CM0,CMa " +
                     "--out tunnel.json",
                 dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  f = nlohmann::json::parse(ReadText(dir + "/tunnel.json"));
  EXPECT_EQ(f["simulations"], 0);
  EXPECT_EQ(f["static_curves"][2]["out_of_reach"], 0) << "the lumped model has a CM";

  // Each model's names are refused for the other, exit 2 naming the entry.
  r = RunAerofit("fit '" + fits + "paper_frisbee_lumped.json' --free cd --out x.json", dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--free cd"), std::string::npos) << r.output;
  r = RunAerofit("fit '" + PaperDir() + "/observations/frisbee.json' --free CMq --out x.json", dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--free CMq"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.json"));
  // A lumped scenario with an elemental key exits 2 naming file and key.
  WriteText(dir + "/bad.json",
            R"({"format": "aerofit.scenario/1", "body": {"kind": "lumped_disc", "radius": 0.13,
                "mass": 0.038}, "coefficients": {"cd": 0.03},
                "launch": {"speed": 7, "pitch_deg": 11, "height": 1}})");
  r = RunAerofit("simulate bad.json --out s.json", dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("coefficients.cd"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/s.json"));
}

TEST(FitCli, WindTunnelTablesAloneAndWithThePapersFlights) {
  // Potts & Crowther's disc tables (datasets/published/fits): the element
  // model's CM is named out of reach; with the paper's frisbee flights one
  // block of coefficients serves both.
  const std::string dir = TempDir("fit-static");
  const std::string tables = SourceDir() + "/datasets/published/fits/potts_crowther_disc.json";
  RunResult r = RunAerofit("fit '" + tables + "' --free cd,cl --out fit.json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json f = nlohmann::json::parse(ReadText(dir + "/fit.json"));
  EXPECT_EQ(f["simulations"], 0);
  ASSERT_EQ(f["static_curves"].size(), 3u);
  EXPECT_EQ(f["static_curves"][2]["quantity"], "CM");
  EXPECT_EQ(f["static_curves"][2]["out_of_reach"], 13);
  EXPECT_EQ(f["static_curves"][0]["out_of_reach"], 0);
  EXPECT_EQ(f["residuals"]["static"].size(), 31u);
  EXPECT_FALSE(f["classical"].contains("frisbee"));
  EXPECT_NE(r.output.find("out of the model's reach"), std::string::npos) << r.output;
  const double cd_tables = f["families"]["prism"]["cd"]["value"].get<double>();

  r = RunAerofit("fit '" + PaperDir() + "/observations/frisbee.json' '" + tables +
                     "' --free cd,cl --out both.json",
                 dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  f = nlohmann::json::parse(ReadText(dir + "/both.json"));
  EXPECT_EQ(f["families"].size(), 1u);
  EXPECT_TRUE(f["residuals"]["flights"]["F1"].contains("endpoints"));
  EXPECT_EQ(f["residuals"]["flights"]["potts_crowther"]["static"]["n"], 31);
  EXPECT_TRUE(f["classical"].contains("frisbee"));
  EXPECT_NE(f["families"]["prism"]["cd"]["value"].get<double>(), cd_tables);

  // A bad table: a sigma of zero, named with its file and key; nothing written.
  nlohmann::json table = nlohmann::json::parse(
      ReadText(SourceDir() + "/datasets/published/potts_crowther_2002_disc_CD.json"));
  table["values"][2]["sigma"] = 0;
  WriteText(dir + "/bad_table.json", table.dump());
  WriteText(dir + "/o.json",
            R"({"format": "aerofit.observations/1", "flights": [{"name": "t", "scenario": ")" +
                PaperDir() + R"(/F1.json", "static": [{"table": "bad_table.json"}]}]})");
  r = RunAerofit("fit o.json --out bad.json", dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad_table.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("values[2].sigma"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/bad.json"));
}

// A camera file in OpenCV's format (tests/data/cameras/side_camera.yml, the
// example side camera as OpenCV writes it) named by an observations file: the
// program with the vision component reads it and fits the pixels exactly as
// with the JSON camera; without it, the file is refused, exit 2, naming the
// file, the key and the way out.
TEST(FitCli, AnOpenCvCameraFileIsReadWithVisionAndRefusedWithout) {
  const std::string dir = TempDir("fit-opencv-camera");
  std::filesystem::copy_file(std::string(AEROFIT_TEST_DATA_DIR) + "/cameras/side_camera.yml",
                             dir + "/side.yml");
  std::filesystem::copy_file(SourceDir() + "/vision/examples/side_camera.json", dir + "/side.json");
  // The truth, cd = 0.1, simulated, and seen by the side camera (no
  // distortion: x_C = R p_W + t, u = 1000 x/z + 639.5, v = 1000 y/z + 359.5),
  // at the centre of the ball's exact image, a conic whose centre lies
  // z^2 / (z^2 - R^2) times as far from the axis as the projected centre
  // (camera_parameters.h, SphereImage).
  nlohmann::json scenario = {
      {"format", "aerofit.scenario/1"},
      {"body",
       {{"kind", "sphere"}, {"radius", 0.036}, {"n_lat", 8}, {"n_lon", 12}, {"mass", 0.057}}},
      {"coefficients", {{"cd", 0.1}, {"cm", 0.0}}},
      {"launch", {{"speed", 10}, {"pitch_deg", 30}, {"height", 1}}},
      {"samples", {{"rate_hz", 20}}}};
  WriteText(dir + "/truth.json", scenario.dump());
  RunResult r = RunAerofit("simulate truth.json --out flight.json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json pixels = nlohmann::json::array();
  const nlohmann::json flight = nlohmann::json::parse(ReadText(dir + "/flight.json"));
  for (const auto& sample : flight["samples"]) {
    const double x = sample["position"][0], y = sample["position"][1], z = sample["position"][2];
    const double xc = x - 6, yc = -z + 1.5, zc = y + 10;
    const double conic = zc * zc / (zc * zc - 0.036 * 0.036);
    pixels.push_back({{"t", sample["t"]},
                      {"uv", {1000 * conic * xc / zc + 639.5, 1000 * conic * yc / zc + 359.5}},
                      {"sigma_px", 0.5},
                      {"camera", "side"}});
  }
  ASSERT_GT(pixels.size(), 10u);
  scenario["coefficients"]["cd"] = 0.15;  // the fit's start
  for (const std::string camera : {"side.json", "side.yml"}) {
    WriteText(dir + "/obs.json",
              nlohmann::json{
                  {"format", "aerofit.observations/1"},
                  {"cameras", {{"side", camera}}},
                  {"flights", {{{"name", "toss"}, {"scenario", scenario}, {"pixels", pixels}}}}}
                  .dump());
    r = RunAerofit("fit obs.json --free cd --out " + camera + ".fit.json", dir);
    if (camera == "side.yml" && !AEROFIT_WITH_VISION) {
      EXPECT_EQ(r.exit_code, 2) << r.output;
      for (const char* part : {"obs.json", "'cameras.side'", "side.yml", "vision component",
                               "aerofit calibrate --intrinsics"}) {
        EXPECT_NE(r.output.find(part), std::string::npos) << part << " not in: " << r.output;
      }
      EXPECT_FALSE(std::filesystem::exists(dir + "/side.yml.fit.json"));
      continue;
    }
    ASSERT_EQ(r.exit_code, 0) << camera << ": " << r.output;
    const nlohmann::json f = nlohmann::json::parse(ReadText(dir + "/" + camera + ".fit.json"));
    EXPECT_NEAR(f["families"]["surface"]["cd"]["value"].get<double>(), 0.1, 1e-6) << camera;
  }
  if (AEROFIT_WITH_VISION) {
    const nlohmann::json a = nlohmann::json::parse(ReadText(dir + "/side.json.fit.json"));
    const nlohmann::json b = nlohmann::json::parse(ReadText(dir + "/side.yml.fit.json"));
    EXPECT_EQ(a["families"], b["families"]) << "the same camera, read from either file";
  }
}

TEST(InvarianceCli, ReportsTestsVerdictAndPlot) {
  const std::string dir = TempDir("invariance");
  const RunResult r = RunAerofit(
      "invariance '" + PaperDir() + "/observations/balls.json' --out inv.json --plot inv.png", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(ReadText(dir + "/inv.json"));
  EXPECT_EQ(j["format"], "aerofit.invariance/1");
  EXPECT_TRUE(j["objects"].contains("tennis"));
  EXPECT_TRUE(j["likelihood_ratio"]["available"].get<bool>());
  EXPECT_FALSE(j["verdict"].get<std::string>().empty());
  EXPECT_GT(std::filesystem::file_size(dir + "/inv.png"), 10000u);
  EXPECT_NE(r.output.find("verdict"), std::string::npos);
}

}  // namespace
}  // namespace aerofit::testing
