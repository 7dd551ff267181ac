// Figures of flights and estimates, drawn with PLplot's cairo PNG driver.
//
// PLplot (some 11 shared libraries, 5 ms of a process start) is linked only
// by the module aerofit-plot.so (support/plot.cc), which WritePlot
// (support/plot_module.cc) loads with dlopen at the first figure: the
// commands that draw none never load it.
#ifndef AEROFIT_TOOLS_SUPPORT_PLOT_H_
#define AEROFIT_TOOLS_SUPPORT_PLOT_H_

#include <string>
#include <vector>

namespace aerofit::cli {

struct Curve {
  std::string label;
  std::vector<double> x, y;
  int colour = 1;  // PLplot cmap0 index
  bool dashed = false;
  bool points = false;  // markers instead of a line
};

// An axis-aligned region (an experimental interval) or error bar.
struct Box {
  std::string label;
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  int colour = 3;
};

struct ErrorBar {
  double x = 0, y = 0, low = 0, high = 0;  // vertical bar from low to high
  int colour = 1;
  double cap = 0.05;  // half-width of the end caps, in x units
};

struct Panel {
  std::string title, x_label, y_label;
  std::vector<Curve> curves;
  std::vector<Box> boxes;
  std::vector<ErrorBar> bars;
  // Tick labels for x positions 1..n (estimate plots); empty for numbers.
  std::vector<std::string> x_ticks;
  // The legend in the top left corner rather than the top right (for
  // curves that rise to the right).
  bool legend_left = false;
};

// Writes the panels stacked vertically into one PNG (atomically). Throws
// aerofit::InputError if the file cannot be written.
void WritePlot(const std::string& path, const std::string& title, const std::vector<Panel>& panels,
               int width = 1000, int height_per_panel = 420);

// The plot module's one exported function: WritePlot's work. Returns 0, or
// the kind of its error (1 aerofit::WorkError, 2 aerofit::InputError) with
// its message in *error; exceptions do not cross the module's boundary.
using WritePlotFunction = int (*)(const std::string& path, const std::string& title,
                                  const std::vector<Panel>& panels, int width, int height_per_panel,
                                  std::string* error);
inline constexpr char kWritePlotSymbol[] = "aerofit_write_plot";

// Colours (cmap0 after our palette).
constexpr int kBlack = 1, kRed = 2, kGreen = 3, kBlue = 4, kOrange = 5, kGrey = 6, kPurple = 7;

}  // namespace aerofit::cli

#endif  // AEROFIT_TOOLS_SUPPORT_PLOT_H_
