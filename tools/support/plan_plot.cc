#include "support/plan_plot.h"

#include <algorithm>
#include <cmath>

#include "support/plot.h"

namespace aerofit::cli {
namespace {

constexpr int kColours[] = {kBlue, kRed, kGreen, kOrange, kPurple, kBlack, kGrey};

// Relative sigma [%] of each coefficient of `plan`, by name.
std::vector<std::pair<std::string, double>> RelativeSigmas(const PlanResult& plan) {
  std::vector<std::pair<std::string, double>> out;
  for (const FitParameter& p : plan.parameters) {
    if (!p.coefficient) continue;
    out.emplace_back(p.name, p.value != 0 ? 100.0 * p.sigma / std::abs(p.value) : std::nan(""));
  }
  return out;
}

}  // namespace

void WritePlanPlot(const std::string& path, const PlanResult& base,
                   const std::vector<PlanSweepResult>& sweeps) {
  std::vector<Panel> panels;
  for (const PlanSweepResult& s : sweeps) {
    Panel panel;
    panel.title = "predicted sigma against " + s.quantity;
    panel.x_label = s.quantity;
    panel.y_label = "sigma / value [%]";
    std::vector<Curve> curves;
    for (std::size_t k = 0; k < s.values.size(); ++k) {
      if (!s.errors[k].empty()) continue;
      for (const auto& entry : RelativeSigmas(s.plans[k])) {
        // (A lambda may not capture a structured binding before C++20 in
        // clang.)
        const std::string& name = entry.first;
        const double rel = entry.second;
        if (!std::isfinite(rel)) continue;
        auto it = std::find_if(curves.begin(), curves.end(),
                               [&](const Curve& c) { return c.label == name; });
        if (it == curves.end()) {
          Curve c;
          c.label = name;
          c.colour = kColours[curves.size() % 7];
          curves.push_back(c);
          it = curves.end() - 1;
        }
        it->x.push_back(s.values[k]);
        it->y.push_back(rel);
      }
    }
    for (Curve& c : curves) {
      if (c.x.size() == 1) c.points = true;
    }
    panel.curves = std::move(curves);
    panels.push_back(std::move(panel));
  }
  if (sweeps.empty()) {
    // sigma_n = sigma with n copies of the design.
    Panel panel;
    panel.title = "predicted sigma against the number of copies of the design";
    panel.x_label = "copies of the design (" + std::to_string(base.flights) + " throw" +
                    (base.flights == 1 ? "" : "s") + " each)";
    panel.y_label = "sigma / value [%]";
    int colour = 0;
    for (std::size_t i = 0; i < base.parameters.size(); ++i) {
      const FitParameter& p = base.parameters[i];
      if (!p.coefficient || p.value == 0) continue;
      Curve c;
      c.label = p.name;
      c.colour = kColours[colour++ % 7];
      for (long n = 1; n <= 20; ++n) {
        const double s = SigmaWithCopies(base, static_cast<int>(i), n);
        if (!std::isfinite(s)) continue;
        c.x.push_back(static_cast<double>(n));
        c.y.push_back(100.0 * s / std::abs(p.value));
      }
      if (!c.x.empty()) panel.curves.push_back(c);
    }
    panels.push_back(std::move(panel));
  }
  WritePlot(path, "aerofit plan: predicted sigmas (Cramer-Rao bound)", panels);
}

}  // namespace aerofit::cli
