// Running the real aerofit program from tests.
#ifndef AEROFIT_TESTS_TOOLS_CLI_UTIL_H_
#define AEROFIT_TESTS_TOOLS_CLI_UTIL_H_

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace aerofit::testing {

struct RunResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs `ENV aerofit ARGS` through the shell (ENV: assignments such as
// LD_DEBUG=libs, or empty), in `dir` if given.
inline RunResult RunAerofitWithEnv(const std::string& env, const std::string& args,
                                   const std::string& dir = "") {
  std::string cmd = (dir.empty() ? "" : "cd '" + dir + "' && ") + env + " '" + AEROFIT_EXE + "' " +
                    args + " 2>&1";
  RunResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), p)) r.output += buf.data();
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

// Runs `aerofit ARGS` through the shell, in `dir` if given.
inline RunResult RunAerofit(const std::string& args, const std::string& dir = "") {
  return RunAerofitWithEnv("", args, dir);
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Files in `dir` (to check that nothing half-written was left behind).
inline int CountFiles(const std::string& dir) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    (void)e;
    ++n;
  }
  return n;
}

}  // namespace aerofit::testing

#endif  // AEROFIT_TESTS_TOOLS_CLI_UTIL_H_
