// Where the aerofit programs find each other and the plot module
// (tools/CMakeLists.txt): beside the running program (the build tree, and
// libexec/aerofit of an install for the programs installed there), else in
// libexec/aerofit relative to its directory (bin/aerofit of an install).
#ifndef AEROFIT_TOOLS_SUPPORT_PROGRAM_FILES_H_
#define AEROFIT_TOOLS_SUPPORT_PROGRAM_FILES_H_

#include <filesystem>
#include <string>
#include <vector>

namespace aerofit::cli {

// The paths to try for `file` (a program or module of aerofit), in order.
std::vector<std::filesystem::path> ProgramFilePlaces(const std::string& file);

}  // namespace aerofit::cli

#endif  // AEROFIT_TOOLS_SUPPORT_PROGRAM_FILES_H_
