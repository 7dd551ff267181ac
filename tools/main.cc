// aerofit: predict and identify the flight of sports objects.
//
// Built three times (tools/CMakeLists.txt), each program a superset of the
// one before, for start-up: a process's start is mostly the loading of its
// shared libraries.
//   aerofit        simulate, static, import: neither Ceres nor OpenCV;
//   aerofit-fit    and the commands that fit: Ceres (about 5 ms to load);
//   aerofit-video  every command: Ceres and all of OpenCV (a quarter of a
//                  second).
// A program executes the one that has the subcommand in its own place (the
// same arguments), before parsing; each lists every subcommand of the build
// in its --help (kCommands), so the help, the usage errors and the exit
// codes are those of one program. None links PLplot (support/plot.h).
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <string_view>

#include "aerofit/core/error.h"
#include "command.h"
#include "support/observation_files.h"
#include "support/program_files.h"

namespace aerofit::cli {

std::vector<Command>& RegisteredCommands() {
  static std::vector<Command> commands;
  return commands;
}

bool RegisterCommand(Command command) {
  RegisteredCommands().push_back(std::move(command));
  return true;
}

namespace {

// Every subcommand, in the order of --help, with its one line there.
struct CommandEntry {
  const char* name;
  const char* description;
};
constexpr CommandEntry kCommands[] = {
    {"simulate", "Simulate one flight from a scenario file"},
    {"static", "Hold the body in a virtual wind tunnel: classical CL, CD, CM from the model"},
    {"reproduce",
     "Run the paper's cases with its coefficients, refit them, and compare with the paper and "
     "the experiments"},
    {"fit", "Fit elemental coefficients (and launch nuisances) to observations"},
    {"compare",
     "Compare coefficient laws (constant, linear, saturating, ...) by AIC, BIC and "
     "cross-validation over flights"},
    {"plan", "Predict the sigmas a shoot will give, before filming (Cramer-Rao bound)"},
    {"invariance", "Test whether objects share the same elemental coefficients"},
    {"track", "Track a flying object through a video (fixed camera)"},
    {"video", "One phone clip of a ball to cd (and cm), the camera guessed and fitted"},
    {"render", "Render a simulated flight through a camera into a video, with its truth"},
    {"calibrate",
     "Calibrate a camera: chessboard intrinsics, pose from points, or a flight-plane model (or "
     "convert a camera file)"},
    {"import", "Turn real measurements into observations (SpinDOE, Statcast, OSP Tracker)"},
};

// A program this one executes, with the subcommands it has and this one has
// not (names separated by spaces; tools/CMakeLists.txt).
struct OtherProgram {
  const char* file;
  const char* kind;  // of its commands, for the message when it cannot be run
  std::string_view commands;
  bool Has(std::string_view name) const {
    for (std::string_view rest = commands; !rest.empty();) {
      const std::size_t space = rest.find(' ');
      if (rest.substr(0, space) == name) return true;
      rest = space == std::string_view::npos ? std::string_view() : rest.substr(space + 1);
    }
    return false;
  }
};
const std::vector<OtherProgram>& OtherPrograms() {
  static const std::vector<OtherProgram> programs = {
#ifdef AEROFIT_FIT_PROGRAM
      {AEROFIT_FIT_PROGRAM, "fitting", AEROFIT_FIT_COMMANDS},
#endif
#ifdef AEROFIT_VIDEO_PROGRAM
      {AEROFIT_VIDEO_PROGRAM, "video", AEROFIT_VIDEO_COMMANDS},
#endif
  };
  return programs;
}

const OtherProgram* ProgramWith(std::string_view name) {
  for (const OtherProgram& p : OtherPrograms()) {
    if (p.Has(name)) return &p;
  }
  return nullptr;
}

// The program this command line is for when not this one: the one that has
// its first word that is not an option (its subcommand).
const OtherProgram* ForOtherProgram(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg.empty() || arg[0] != '-') return ProgramWith(arg);
  }
  return nullptr;
}

// Replaces this process by `program` with the same arguments (argv[0] too),
// found by ProgramFilePlaces. Returns only if it could not be executed.
int ExecProgram(const OtherProgram& program, char** argv) {
  std::string tried;
  int error = ENOENT;
  for (const std::filesystem::path& place : ProgramFilePlaces(program.file)) {
    execv(place.c_str(), argv);
    if (errno != ENOENT) error = errno;
    tried += (tried.empty() ? "" : ", ") + place.lexically_normal().string();
  }
  std::cerr << "aerofit: failed: the " << program.kind << " commands are in " << program.file
            << ", which could not be run (" << tried << "): " << std::strerror(error) << "\n";
  return 1;
}

}  // namespace
}  // namespace aerofit::cli

int main(int argc, char** argv) {
  using namespace aerofit;
  if (const cli::OtherProgram* other = cli::ForOtherProgram(argc, argv)) {
    return cli::ExecProgram(*other, argv);
  }
  CLI::App app{
      "aerofit: element-wrench flight model of sports objects, and the "
      "identification of its aerodynamic coefficients"};
  app.require_subcommand(1);
  app.footer(
      "Each SUBCOMMAND --help ends with examples that work as written from the repository\n"
      "root (a test runs them). README.md has a guide through the toolkit, step by step.");
  app.set_version_flag("--version", "aerofit 0.1.0");
  const std::vector<cli::Command>& commands = cli::RegisteredCommands();
  for (const cli::Command& c : commands) {
    if (std::none_of(std::begin(cli::kCommands), std::end(cli::kCommands),
                     [&](const cli::CommandEntry& e) { return c.name == e.name; })) {
      std::cerr << "aerofit: failed: internal error: subcommand " << c.name
                << " is not in main.cc's kCommands\n";
      return 1;
    }
  }
  std::map<CLI::App*, std::function<int()>> runners;
  for (const cli::CommandEntry& entry : cli::kCommands) {
    const auto command = std::find_if(commands.begin(), commands.end(),
                                      [&](const cli::Command& c) { return c.name == entry.name; });
    if (command != commands.end()) {
      CLI::App* sub = app.add_subcommand(entry.name, entry.description);
      runners[sub] = command->setup(sub);
    } else if (cli::ProgramWith(entry.name)) {
      // Another program's: listed in --help; never parsed here (above).
      app.add_subcommand(entry.name, entry.description);
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    for (auto& [sub, run] : runners) {
      if (sub->parsed()) return run();
    }
    std::cerr << "aerofit: no subcommand given (see aerofit --help)\n";
    return 2;
#ifdef AEROFIT_VIDEO_PROGRAM
  } catch (const cli::NeedsVideoProgram&) {
    // An OpenCV camera file (support/observation_files.h).
    for (const cli::OtherProgram& p : cli::OtherPrograms()) {
      if (std::string_view(p.file) == AEROFIT_VIDEO_PROGRAM) return cli::ExecProgram(p, argv);
    }
    return 1;
#endif
  } catch (const InputError& e) {
    std::cerr << "aerofit: error: " << e.what() << "\n";
    return 2;
  } catch (const WorkError& e) {
    std::cerr << "aerofit: failed: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "aerofit: failed: " << e.what() << "\n";
    return 1;
  }
}
