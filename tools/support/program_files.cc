#include "support/program_files.h"

#include <system_error>

namespace aerofit::cli {

std::vector<std::filesystem::path> ProgramFilePlaces(const std::string& file) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path dir = ec ? std::filesystem::path(".") : self.parent_path();
  return {dir / file, dir / AEROFIT_LIBEXEC_RELATIVE / file};
}

}  // namespace aerofit::cli
