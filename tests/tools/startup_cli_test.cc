// The aerofit program's start-up (tools/main.cc, docs/ARCHITECTURE.md "The
// program and its start-up"): the commands that fit nothing and film
// nothing run in a process that loads neither Ceres nor PLplot nor OpenCV;
// the others, and the figures, still run, through aerofit-fit, aerofit-video
// and the plot module. What a process loads is read from the dynamic
// loader's own account of it (LD_DEBUG=libs, inherited across the execs).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "test_util.h"
#include "tools/cli_util.h"

namespace aerofit::testing {
namespace {

namespace fs = std::filesystem;

struct Loaded {
  RunResult run;
  std::set<std::string> libraries;  // the file names the loader initialised
};

Loaded RunWithLoaderLog(const std::string& args, const std::string& dir) {
  const std::string log = dir + "/ld.log";
  fs::remove(log);
  // LD_DEBUG_OUTPUT writes the log to ld.log.PID, one per process.
  Loaded l;
  l.run = RunAerofitWithEnv("LD_DEBUG=libs LD_DEBUG_OUTPUT='" + log + "'", args, dir);
  const std::regex init(R"(calling init: (\S+))");
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().rfind("ld.log.", 0) != 0) continue;
    const std::string text = ReadText(e.path().string());
    for (std::sregex_iterator m(text.begin(), text.end(), init), end; m != end; ++m) {
      l.libraries.insert(fs::path((*m)[1].str()).filename().string());
    }
    fs::remove(e.path());
  }
  return l;
}

bool LoadsAny(const Loaded& l, const std::vector<std::string>& names) {
  for (const std::string& lib : l.libraries) {
    for (const std::string& n : names) {
      if (lib.find(n) != std::string::npos) return true;
    }
  }
  return false;
}

const std::vector<std::string> kCeres = {"ceres", "glog", "gflags", "cholmod", "lapack", "atlas"};
const std::vector<std::string> kPlplot = {"plplot", "aerofit-plot"};
const std::vector<std::string> kOpencv = {"opencv"};

std::string Listed(const Loaded& l) {
  std::string s;
  for (const std::string& lib : l.libraries) s += lib + " ";
  return s;
}

TEST(StartupCli, CommandsThatFitAndDrawNothingLoadNeitherCeresNorPlplot) {
  const std::string dir = TempDir("startup-light");
  fs::copy_file(std::string(AEROFIT_SOURCE_DIR) + "/datasets/paper/F1.json", dir + "/F1.json");
  for (const std::string args : {"--version", "--help", "simulate F1.json --out F1.flight.json",
                                 "static --help", "import --help", "simulate --help"}) {
    const Loaded l = RunWithLoaderLog(args, dir);
    EXPECT_EQ(l.run.exit_code, 0) << args << ": " << l.run.output;
    // The log is read: the C++ runtime is in it.
    EXPECT_TRUE(LoadsAny(l, {"libstdc++"})) << args << ": " << Listed(l);
    EXPECT_FALSE(LoadsAny(l, kCeres)) << args << ": " << Listed(l);
    EXPECT_FALSE(LoadsAny(l, kPlplot)) << args << ": " << Listed(l);
    EXPECT_FALSE(LoadsAny(l, kOpencv)) << args << ": " << Listed(l);
  }
  EXPECT_TRUE(fs::exists(dir + "/F1.flight.json"));
}

// The help lists every subcommand, those of the other programs too.
TEST(StartupCli, HelpListsEverySubcommand) {
  const RunResult r = RunAerofit("--help");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::vector<std::string> names = {"simulate", "static", "reproduce",  "fit",
                                    "compare",  "plan",   "invariance", "import"};
  if (AEROFIT_WITH_VISION) {
    for (const char* n : {"track", "video", "render", "calibrate"}) names.push_back(n);
  }
  for (const std::string& n : names) {
    EXPECT_NE(r.output.find("\n  " + n + " "), std::string::npos) << n << "\n" << r.output;
  }
}

TEST(StartupCli, FittingCommandsRunInAerofitFitWithCeresWithoutPlplot) {
  const std::string dir = TempDir("startup-fit");
  const Loaded l = RunWithLoaderLog("fit --help", dir);
  EXPECT_EQ(l.run.exit_code, 0) << l.run.output;
  EXPECT_NE(l.run.output.find("Fit elemental coefficients"), std::string::npos) << l.run.output;
  EXPECT_TRUE(LoadsAny(l, {"glog"})) << Listed(l);
  EXPECT_FALSE(LoadsAny(l, kPlplot)) << Listed(l);
  EXPECT_FALSE(LoadsAny(l, kOpencv)) << Listed(l);
}

TEST(StartupCli, FiguresAreDrawnByThePlotModule) {
  const std::string dir = TempDir("startup-plot");
  fs::copy_file(std::string(AEROFIT_SOURCE_DIR) + "/datasets/paper/F1.json", dir + "/F1.json");
  const Loaded l = RunWithLoaderLog("simulate F1.json --out F1.flight.json --plot F1.png", dir);
  ASSERT_EQ(l.run.exit_code, 0) << l.run.output;
  EXPECT_TRUE(LoadsAny(l, {"aerofit-plot.so"})) << Listed(l);
  EXPECT_TRUE(LoadsAny(l, {"libplplot"})) << Listed(l);
  EXPECT_FALSE(LoadsAny(l, kCeres)) << Listed(l);
  std::ifstream png(dir + "/F1.png", std::ios::binary);
  char magic[4] = {};
  png.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
}

}  // namespace
}  // namespace aerofit::testing
