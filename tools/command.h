// The aerofit command line: one small file per subcommand (tools/cmd_*.cc),
// each registering itself here; tools/main.cc lists them all.
//
// Exit codes (FORMATS.md): 0 success, 1 the work ran but failed
// (aerofit::WorkError), 2 bad input or usage (aerofit::InputError, CLI11
// parse errors). Errors are one clear line on stderr.
#ifndef AEROFIT_TOOLS_COMMAND_H_
#define AEROFIT_TOOLS_COMMAND_H_

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace aerofit::cli {

struct Command {
  std::string name;  // one of main.cc's kCommands, which gives its description
  // Fills the subcommand `sub` (main() added it to the program's app) with
  // its options; returns the function that runs it (called after parsing
  // when this subcommand was chosen), which returns the exit code.
  std::function<std::function<int()>(CLI::App* sub)> setup;
};

// Called from a static initialiser in each cmd_*.cc.
bool RegisterCommand(Command command);
std::vector<Command>& RegisteredCommands();

}  // namespace aerofit::cli

#endif  // AEROFIT_TOOLS_COMMAND_H_
