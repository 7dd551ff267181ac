// WritePlot through the plot module aerofit-plot.so (support/plot.h), loaded
// at the first figure and kept for the rest of the process.
#include <dlfcn.h>

#include "aerofit/core/error.h"
#include "support/plot.h"
#include "support/program_files.h"

namespace aerofit::cli {
namespace {

WritePlotFunction LoadPlotModule() {
  std::string tried;
  for (const std::filesystem::path& place : ProgramFilePlaces(AEROFIT_PLOT_MODULE)) {
    if (void* module = dlopen(place.c_str(), RTLD_NOW | RTLD_LOCAL)) {
      if (void* entry = dlsym(module, kWritePlotSymbol)) {
        return reinterpret_cast<WritePlotFunction>(entry);
      }
    }
    tried += (tried.empty() ? "" : "; ") + std::string(dlerror());
  }
  throw WorkError("the figures are drawn by " AEROFIT_PLOT_MODULE ", which could not be loaded (" +
                  tried + ")");
}

}  // namespace

void WritePlot(const std::string& path, const std::string& title, const std::vector<Panel>& panels,
               int width, int height_per_panel) {
  static const WritePlotFunction write = LoadPlotModule();
  std::string error;
  switch (write(path, title, panels, width, height_per_panel, &error)) {
    case 0:
      return;
    case 2:
      throw InputError(error);
    default:
      throw WorkError(error);
  }
}

}  // namespace aerofit::cli
