// aerofit invariance OBSERVATIONS.json ... [--laws CANDIDATES.json [--candidate NAME]]
//   [--out invariance.json] [--plot estimates.png]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "aerofit/core/atomic_file.h"
#include "aerofit/core/error.h"
#include "aerofit/fit/invariance.h"
#include "aerofit/fit/law_candidates.h"
#include "aerofit/fit/observations.h"
#include "command.h"
#include "support/fit_options.h"
#include "support/observation_files.h"
#include "support/plot.h"

namespace aerofit::cli {
namespace {

struct InvarianceOptions {
  std::vector<std::string> files;
  std::string out = "-";
  std::string plot;
  std::string magnus_law;
  std::vector<std::string> free;
  std::string laws, candidate;
};

std::vector<Panel> EstimatePanels(const InvarianceResult& r) {
  std::vector<Panel> panels;
  std::vector<std::string> coefs;
  for (const ObjectEstimate& e : r.objects) {
    for (const std::string& n : e.names) {
      if (std::find(coefs.begin(), coefs.end(), n) == coefs.end()) coefs.push_back(n);
    }
  }
  for (const std::string& c : coefs) {
    Panel p;
    p.title = "elemental " + c + " per object (bars: 1 and 2 sigma)";
    p.x_label = "object";
    p.y_label = c;
    Curve pts{"estimate", {}, {}, kBlue, false, true};
    for (std::size_t k = 0; k < r.objects.size(); ++k) {
      const ObjectEstimate& e = r.objects[k];
      p.x_ticks.push_back(e.object + (e.identifiable ? "" : " (unident.)"));
      const auto it = std::find(e.names.begin(), e.names.end(), c);
      if (it == e.names.end()) continue;
      const std::size_t i = it - e.names.begin();
      const double x = k + 1.0, v = e.values[i], s = e.sigmas[i];
      pts.x.push_back(x);
      pts.y.push_back(v);
      if (std::isfinite(s)) {
        p.bars.push_back(ErrorBar{x, v, v - 2 * s, v + 2 * s, kGrey});
        p.bars.push_back(ErrorBar{x, v, v - s, v + s, kBlue});
      }
    }
    p.curves.push_back(pts);
    for (const FitParameter& q : r.shared.parameters) {
      if (!q.coefficient || q.name.substr(q.name.find('.') + 1) != c) continue;
      p.curves.push_back(Curve{"shared (" + q.block + ")",
                               {0.5, r.objects.size() + 0.5},
                               {q.value, q.value},
                               kRed,
                               true,
                               false});
    }
    panels.push_back(p);
  }
  return panels;
}

// With laws: one panel per law tested, each object's fitted curve (solid
// over its own observed range, dashed beyond it) with its 95% band over its
// range, and the shared curve with its band over the union range. The
// dashed extensions and the bands are cut to the solid curves' values and
// as much again around them: a drop's line extrapolated to Re 5e5 would
// otherwise squeeze every other curve flat.
std::vector<Panel> CurvePanels(const InvarianceResult& r) {
  std::vector<Panel> panels;
  const int palette[] = {kBlue, kGreen, kOrange, kPurple, kBlack, kGrey};
  for (const LawOverlap& l : r.laws) {
    Panel p;
    p.title = l.family + " " + l.coefficient + " (" + l.law + " in " + l.group +
              ") per object: solid where its flights were seen, dashed beyond; 95% bands";
    p.x_label = l.group == "Re"  ? "Reynolds number"
                : l.group == "S" ? "spin ratio S"
                                 : "alpha [rad]";
    p.y_label = l.coefficient;
    int n = 0;
    for (const LawCurve& c : r.curves) {
      if (c.coefficient != l.coefficient || c.group != l.group) continue;
      const bool shared = c.candidate == "shared";
      if (shared && c.block != l.family) continue;
      if (!shared &&
          std::find(l.objects.begin(), l.objects.end(), c.candidate) == l.objects.end()) {
        continue;
      }
      double lo = -INFINITY, hi = INFINITY;
      int colour = kRed;
      if (!shared) {
        colour = palette[n++ % 6];
        FlowGroup g = FlowGroup::kReynolds;
        ParseFlowGroup(l.group, &g);
        for (const ObjectEstimate& e : r.objects) {
          if (e.object != c.candidate) continue;
          lo = e.observed[static_cast<int>(g)].min;
          hi = e.observed[static_cast<int>(g)].max;
        }
      }
      Curve inside{c.candidate, {}, {}, colour, false, false};
      Curve beyond{"", c.x, c.value, colour, true, false};
      Curve band_lo{"", {}, {}, colour, true, false}, band_hi{"", {}, {}, colour, true, false};
      for (std::size_t i = 0; i < c.x.size(); ++i) {
        if (c.x[i] < lo || c.x[i] > hi) continue;
        inside.x.push_back(c.x[i]);
        inside.y.push_back(c.value[i]);
        if (!std::isfinite(c.sigma[i])) continue;
        band_lo.x.push_back(c.x[i]);
        band_lo.y.push_back(c.value[i] - 1.96 * c.sigma[i]);
        band_hi.x.push_back(c.x[i]);
        band_hi.y.push_back(c.value[i] + 1.96 * c.sigma[i]);
      }
      // An object whose flights sit at one value: a point, not a line.
      if (inside.x.size() < 2) {
        std::size_t nearest = 0;
        for (std::size_t i = 0; i < c.x.size(); ++i) {
          if (std::abs(c.x[i] - 0.5 * (lo + hi)) < std::abs(c.x[nearest] - 0.5 * (lo + hi))) {
            nearest = i;
          }
        }
        inside.points = true;
        inside.x = {c.x[nearest]};
        inside.y = {c.value[nearest]};
      }
      if (!shared) p.curves.push_back(beyond);
      p.curves.push_back(inside);
      if (band_lo.x.size() >= 2) {
        p.curves.push_back(band_lo);
        p.curves.push_back(band_hi);
      }
    }
    double y_lo = INFINITY, y_hi = -INFINITY;
    for (const Curve& c : p.curves) {
      if (c.dashed) continue;
      for (double y : c.y) {
        y_lo = std::min(y_lo, y);
        y_hi = std::max(y_hi, y);
      }
    }
    if (y_lo <= y_hi) {
      const double margin = std::max(0.5 * (y_hi - y_lo), 0.05 * std::max(std::abs(y_hi), 1e-12));
      for (Curve& c : p.curves) {
        if (!c.dashed) continue;
        Curve kept = c;
        kept.x.clear();
        kept.y.clear();
        for (std::size_t i = 0; i < c.x.size(); ++i) {
          if (c.y[i] < y_lo - margin || c.y[i] > y_hi + margin) continue;
          kept.x.push_back(c.x[i]);
          kept.y.push_back(c.y[i]);
        }
        c = std::move(kept);
      }
      std::erase_if(p.curves, [](const Curve& c) { return c.dashed && c.x.size() < 2; });
    }
    panels.push_back(std::move(p));
  }
  return panels;
}

int RunInvariance(const InvarianceOptions& o) {
  std::vector<Observations> obs;
  for (const std::string& f : o.files) obs.push_back(ReadObservations(f));
  FitSettings s;
  s.magnus_law = MagnusLawOption(o.magnus_law);
  s.free = SplitCommas(o.free);
  if (!o.candidate.empty() && o.laws.empty()) {
    throw InputError("--candidate " + o.candidate +
                     ": only with --laws (it names one of its candidates)");
  }
  std::vector<LawCandidate> candidates;
  const LawCandidate* candidate = nullptr;
  if (!o.laws.empty()) {
    candidates = LoadLawCandidates(o.laws);
    candidate = &SelectLawCandidate(candidates, o.candidate, o.laws);
  }
  const InvarianceResult r = TestInvariance(obs, s, candidate);
  std::ostringstream t;
  t << "object          family   coefficient  value        sigma      robust sigma        "
       "identifiable\n";
  for (const ObjectEstimate& e : r.objects) {
    for (std::size_t i = 0; i < e.names.size(); ++i) {
      char b[240];
      std::snprintf(b, sizeof b, "%-15s %-8s %-12s %-12.5g %-10.3g %-10.3g %-8s %s\n",
                    e.object.c_str(), e.family.c_str(), e.names[i].c_str(), e.values[i],
                    e.sigmas[i], std::sqrt(e.robust_covariance(i, i)), e.robust_kind.c_str(),
                    e.identifiable ? "yes" : "NO");
      t << b;
    }
  }
  for (const FitParameter& q : r.shared.parameters) {
    if (!q.coefficient) continue;
    char b[200];
    std::snprintf(b, sizeof b, "%-15s %-8s %-12s %-12.5g %-10.3g\n", "(shared)", q.block.c_str(),
                  q.name.substr(q.name.find('.') + 1).c_str(), q.value, q.sigma);
    t << b;
  }
  char b[300];
  if (!r.candidate.empty())
    t << "laws: candidate '" << r.candidate << "' of " << r.candidate_file << "\n";
  t << "object          flights  Re along the observed flights     S along the observed flights\n"
       "                                (min / median / max)             (min / median / max)\n";
  for (const ObjectEstimate& e : r.objects) {
    const GroupRange& re = e.observed[static_cast<int>(FlowGroup::kReynolds)];
    const GroupRange& sr = e.observed[static_cast<int>(FlowGroup::kSpinRatio)];
    std::snprintf(b, sizeof b, "%-15s %7d  %9.3g %9.3g %9.3g       %7.3g %7.3g %7.3g\n",
                  e.object.c_str(), e.flights, re.min, re.median, re.max, sr.min, sr.median,
                  sr.max);
    t << b;
    for (const std::string& f : e.fixed)
      t << "  " << e.object << ": " << f << " fixed (not determined by its flights)\n";
  }
  for (const LawOverlap& l : r.laws) {
    t << "law " << l.family << "." << l.coefficient << " (" << l.law << " in " << l.group
      << "): objects span " << l.min << " to " << l.max << "; ";
    if (l.common_min <= l.common_max) {
      t << "all cover " << l.common_min << " to " << l.common_max << "\n";
    } else {
      t << "no range common to all\n";
    }
  }
  for (const std::string& w : r.warnings) t << "warning: " << w << "\n";
  std::snprintf(b, sizeof b,
                "Wald chi2 %.4g (dof %d, p %.3g); likelihood ratio %.4g (dof %d, p %.3g)\n",
                r.wald.statistic, r.wald.dof, r.wald.p_value, r.likelihood_ratio.statistic,
                r.likelihood_ratio.dof, r.likelihood_ratio.p_value);
  t << b;
  if (r.wald_robust.available) {
    std::snprintf(b, sizeof b, "robust Wald chi2 %.4g (dof %d, p %.3g)\n", r.wald_robust.statistic,
                  r.wald_robust.dof, r.wald_robust.p_value);
    t << b;
  }
  t << "verdict: " << r.verdict << "\n";
  if (!o.plot.empty()) {
    std::vector<Panel> panels = CurvePanels(r);
    for (Panel& p : EstimatePanels(r)) panels.push_back(std::move(p));
    WritePlot(o.plot, "cross-object invariance", panels);
  }
  WriteFileAtomically(o.out, r.report.dump(2) + "\n");
  std::cerr << t.str();
  return 0;
}

const bool invariance_registered = RegisterCommand(
    {"invariance", [](CLI::App* sub) -> std::function<int()> {
       auto o = std::make_shared<InvarianceOptions>();
       sub->footer(
           "Examples:\n  aerofit invariance datasets/paper/observations/balls.json "
           "--out invariance.json --plot invariance.png\n"
           "  aerofit invariance datasets/paper/observations/balls.json --laws "
           "datasets/laws/balls_magnus_laws.json --candidate 'linear in S' --free cd,cm "
           "--out invariance_laws.json --plot invariance_laws.png\n"
           "With --laws, the candidate's coefficients (aerofit.laws/1, as for compare) are given\n"
           "to every flight and the tests run on the laws' parameters: one curve for all?");
       sub->add_option("observations", o->files, "Observation files")->required();
       sub->add_option("--out", o->out, "Invariance report JSON (- for stdout)");
       sub->add_option("--plot", o->plot, "PNG of the estimates per object");
       sub->add_option("--magnus-law", o->magnus_law, "paper or linear");
       sub->add_option("--free", o->free,
                       "Free coefficients or law parameters (default cd, cm; cl for discs)");
       sub->add_option("--laws", o->laws,
                       "Coefficient laws (aerofit.laws/1) given to every flight before the test");
       sub->add_option("--candidate", o->candidate,
                       "With --laws: the candidate to test (needed when the file has several)");
       return [o] { return RunInvariance(*o); };
     }});

}  // namespace
}  // namespace aerofit::cli
