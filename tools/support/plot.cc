#include "support/plot.h"

#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "aerofit/core/atomic_file.h"
#include "aerofit/core/error.h"

namespace aerofit::cli {
namespace {

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void Pad() {
    if (!std::isfinite(lo)) lo = 0, hi = 1;
    if (hi - lo < 1e-9) {
      lo -= 0.5;
      hi += 0.5;
    }
    const double p = 0.05 * (hi - lo);
    lo -= p;
    hi += p;
  }
};

void SetPalette() {
  // 0 white background, then black, red, green, blue, orange, grey, purple.
  static PLINT r[] = {255, 0, 214, 44, 31, 255, 127, 148};
  static PLINT g[] = {255, 0, 39, 160, 119, 127, 127, 103};
  static PLINT b[] = {255, 0, 40, 44, 180, 14, 127, 189};
  plscmap0(r, g, b, 8);
}

void DrawPanel(const Panel& p) {
  Range xr, yr;
  for (const Curve& c : p.curves) {
    for (double v : c.x) xr.Add(v);
    for (double v : c.y) yr.Add(v);
  }
  for (const Box& b : p.boxes) {
    xr.Add(b.x0), xr.Add(b.x1), yr.Add(b.y0), yr.Add(b.y1);
  }
  for (const ErrorBar& e : p.bars) {
    xr.Add(e.x), yr.Add(e.low), yr.Add(e.high);
  }
  if (!p.x_ticks.empty()) {
    xr.Add(0.5);
    xr.Add(p.x_ticks.size() + 0.5);
  }
  xr.Pad();
  yr.Pad();
  pladv(0);
  plvpor(0.1, 0.95, 0.15, 0.88);
  plwind(xr.lo, xr.hi, yr.lo, yr.hi);
  plcol0(kBlack);
  plschr(0, 0.9);
  if (p.x_ticks.empty()) {
    plbox("bcnstg", 0, 0, "bcnstvg", 0, 0);
  } else {
    plbox("bc", 0, 0, "bcnstvg", 0, 0);
    for (std::size_t i = 0; i < p.x_ticks.size(); ++i) {
      plmtex("b", 1.2, (i + 1 - xr.lo) / (xr.hi - xr.lo), 0.5, p.x_ticks[i].c_str());
    }
  }
  pllab(p.x_label.c_str(), p.y_label.c_str(), p.title.c_str());
  for (const Box& b : p.boxes) {
    plcol0(b.colour);
    PLFLT bx[] = {b.x0, b.x1, b.x1, b.x0, b.x0};
    PLFLT by[] = {b.y0, b.y0, b.y1, b.y1, b.y0};
    pllsty(2);
    plline(5, bx, by);
    pllsty(1);
  }
  for (const ErrorBar& e : p.bars) {
    plcol0(e.colour);
    PLFLT x[] = {e.x, e.x};
    PLFLT y[] = {e.low, e.high};
    plline(2, x, y);
    PLFLT cx[] = {e.x - e.cap, e.x + e.cap};
    PLFLT lo[] = {e.low, e.low}, hi[] = {e.high, e.high};
    plline(2, cx, lo);
    plline(2, cx, hi);
  }
  std::vector<const char*> texts;
  std::vector<PLINT> opts, line_colours, line_styles, sym_colours, sym_numbers;
  std::vector<PLFLT> line_widths, sym_scales;
  std::vector<const char*> symbols;
  for (const Curve& c : p.curves) {
    if (c.x.empty()) continue;
    plcol0(c.colour);
    std::vector<PLFLT> x(c.x.begin(), c.x.end()), y(c.y.begin(), c.y.end());
    if (c.points) {
      plpoin(static_cast<PLINT>(x.size()), x.data(), y.data(), 17);
    } else {
      pllsty(c.dashed ? 3 : 1);
      plwidth(2.0);
      plline(static_cast<PLINT>(x.size()), x.data(), y.data());
      plwidth(1.0);
      pllsty(1);
    }
    if (!c.label.empty()) {
      texts.push_back(c.label.c_str());
      opts.push_back(c.points ? PL_LEGEND_SYMBOL : PL_LEGEND_LINE);
      line_colours.push_back(c.colour);
      line_styles.push_back(c.dashed ? 3 : 1);
      line_widths.push_back(2.0);
      sym_colours.push_back(c.colour);
      sym_numbers.push_back(3);
      sym_scales.push_back(1.0);
      symbols.push_back("#(728)");
    }
  }
  for (const Box& b : p.boxes) {
    if (b.label.empty()) continue;
    texts.push_back(b.label.c_str());
    opts.push_back(PL_LEGEND_LINE);
    line_colours.push_back(b.colour);
    line_styles.push_back(2);
    line_widths.push_back(1.0);
    sym_colours.push_back(b.colour);
    sym_numbers.push_back(0);
    sym_scales.push_back(1.0);
    symbols.push_back("");
  }
  if (!texts.empty()) {
    PLFLT lw, lh;
    std::vector<PLINT> text_colours(texts.size(), kBlack);
    plschr(0, 0.7);
    pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             PL_POSITION_TOP | (p.legend_left ? PL_POSITION_LEFT : PL_POSITION_RIGHT) |
                 PL_POSITION_INSIDE,
             0.01, 0.01, 0.08, 0, kBlack, 1, 0, 0, static_cast<PLINT>(texts.size()), opts.data(),
             1.0, 1.0, 1.6, 1.0, text_colours.data(), texts.data(), nullptr, nullptr, nullptr,
             nullptr, line_colours.data(), line_styles.data(), line_widths.data(),
             sym_colours.data(), sym_scales.data(), sym_numbers.data(), symbols.data());
    plschr(0, 1.0);
  }
}

void DrawPlot(const std::string& path, const std::string& title, const std::vector<Panel>& panels,
              int width, int height_per_panel) {
  WriteWithTemporary(path, [&](const std::string& tmp) {
    plsdev("pngcairo");
    plsfnam(tmp.c_str());
    const int n = std::max<int>(1, static_cast<int>(panels.size()));
    plspage(0, 0, width, height_per_panel * n, 0, 0);
    SetPalette();
    plstar(1, n);
    for (const Panel& p : panels) {
      Panel q = p;
      if (&p == &panels.front() && !title.empty()) {
        q.title = title + (p.title.empty() ? "" : ": " + p.title);
      }
      DrawPanel(q);
    }
    plend();
  });
}

}  // namespace
}  // namespace aerofit::cli

// The module's entry (plot.h, WritePlotFunction); the only symbol it exports.
extern "C" __attribute__((visibility("default"))) int aerofit_write_plot(
    const std::string& path, const std::string& title,
    const std::vector<aerofit::cli::Panel>& panels, int width, int height_per_panel,
    std::string* error) {
  static_assert(std::is_same_v<decltype(&aerofit_write_plot), aerofit::cli::WritePlotFunction>);
  try {
    aerofit::cli::DrawPlot(path, title, panels, width, height_per_panel);
    return 0;
  } catch (const aerofit::InputError& e) {
    *error = e.what();
    return 2;
  } catch (const std::exception& e) {
    *error = e.what();
    return 1;
  }
}
