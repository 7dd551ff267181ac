// aerofit compare OBSERVATIONS.json... --laws CANDIDATES.json [--folds K] [--out compare.json]
//   [--plot laws.png [--per-flight-points]]
#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "aerofit/core/atomic_file.h"
#include "aerofit/core/error.h"
#include "aerofit/fit/law_comparison.h"
#include "aerofit/fit/per_flight.h"
#include "command.h"
#include "support/fit_options.h"
#include "support/observation_files.h"
#include "support/plot.h"

namespace aerofit::cli {
namespace {

struct CompareOptions {
  std::vector<std::string> files;
  std::string laws;
  int folds = 5;
  std::string out = "-";
  std::string plot;
  bool per_flight_points = false;
  std::vector<std::string> free;
  std::string magnus_law;
  bool per_object = false;
  int max_iterations = 200;
  int threads = 0;
  bool polish = false;
};

// One panel per coefficient and group: every candidate's fitted curve with
// its 95% band (dashed), constants as flat lines, and, if given, each
// flight's own constant fitted alone at its launch value of the group.
std::vector<Panel> LawPanels(const LawComparison& c, const PerFlightResult* points) {
  std::map<std::pair<std::string, std::string>, Panel> panels;  // (block.coefficient, group)
  std::map<std::string, std::pair<double, double>> span;        // group -> x range
  for (const LawCurve& k : c.curves) {
    if (k.group.empty()) continue;
    auto& s = span.try_emplace(k.group, k.x.front(), k.x.back()).first->second;
    s.first = std::min(s.first, k.x.front());
    s.second = std::max(s.second, k.x.back());
  }
  std::map<std::string, int> colour;
  const int palette[] = {kBlue, kRed, kGreen, kOrange, kPurple, kBlack, kGrey};
  for (const CandidateScore& s : c.candidates) {
    colour[s.name] = palette[colour.size() % 7];
  }
  // A panel for each coefficient some candidate gives a law of a group;
  // the other candidates' constants are drawn flat on it.
  std::set<std::pair<std::string, std::string>> with_law;
  for (const LawCurve& k : c.curves) {
    if (!k.group.empty()) with_law.insert({k.block + "." + k.coefficient, k.group});
  }
  for (const LawCurve& k : c.curves) {
    for (const auto& [group, range] : span) {
      if (!k.group.empty() && k.group != group) continue;
      const std::string coef = k.block + "." + k.coefficient;
      if (!with_law.count({coef, group})) continue;
      Panel& p = panels[{coef, group}];
      p.title = coef + " against " + group + " (dashed: 95% band)";
      p.x_label = group == "Re"           ? "Reynolds number"
                  : group == "Re_element" ? "Reynolds number (each element's; the body's here)"
                  : group == "S"          ? "spin ratio S"
                                          : "alpha [rad]";
      p.y_label = k.coefficient;
      std::vector<double> x = k.x, v = k.value, s = k.sigma;
      if (k.group.empty()) {
        x = {range.first, range.second};
        v = {k.value.front(), k.value.front()};
        s = {k.sigma.front(), k.sigma.front()};
      }
      Curve line{k.candidate, x, v, colour[k.candidate], false, false};
      Curve lo{"", x, {}, colour[k.candidate], true, false};
      Curve hi{"", x, {}, colour[k.candidate], true, false};
      for (std::size_t i = 0; i < x.size(); ++i) {
        lo.y.push_back(v[i] - 1.96 * s[i]);
        hi.y.push_back(v[i] + 1.96 * s[i]);
      }
      p.curves.push_back(line);
      p.curves.push_back(lo);
      p.curves.push_back(hi);
    }
  }
  if (points) {
    for (auto& [key, p] : panels) {
      const std::string coef = key.first.substr(key.first.find('.') + 1);
      Curve pts{"each flight alone", {}, {}, kBlack, false, true};
      for (const FlightFit& f : points->flights) {
        if (!f.converged) continue;
        const auto it = std::find(f.names.begin(), f.names.end(), coef);
        if (it == f.names.end() || !f.free[it - f.names.begin()]) continue;
        const std::size_t i = it - f.names.begin();
        const double x = key.second == "S" ? f.spin_ratio : f.reynolds;
        if (key.second == "alpha") continue;
        pts.x.push_back(x);
        pts.y.push_back(f.value[i]);
        if (std::isfinite(f.sigma_scaled[i])) {
          p.bars.push_back(ErrorBar{x, f.value[i], f.value[i] - f.sigma_scaled[i],
                                    f.value[i] + f.sigma_scaled[i], kGrey, 0.0});
        }
      }
      if (!pts.x.empty()) p.curves.push_back(pts);
    }
  }
  std::vector<Panel> out;
  for (auto& [key, p] : panels) out.push_back(std::move(p));
  return out;
}

int RunCompare(const CompareOptions& o) {
  std::vector<Observations> obs;
  for (const std::string& f : o.files) obs.push_back(ReadObservations(f));
  const std::vector<LawCandidate> candidates = LoadLawCandidates(o.laws);
  FitSettings s;
  s.free = SplitCommas(o.free);
  s.magnus_law = MagnusLawOption(o.magnus_law);
  s.sharing = o.per_object ? CoefficientSharing::kObject : CoefficientSharing::kFamily;
  s.max_iterations = o.max_iterations;
  s.threads = ThreadsOption(o.threads);
  s.polish_nuisances = o.polish;
  if (o.per_flight_points && o.plot.empty()) {
    throw InputError("--per-flight-points: only with --plot (they are drawn, not reported)");
  }
  const LawComparison c = CompareLaws(obs, candidates, s, o.folds);
  std::cerr << c.summary;
  if (c.best_aic.empty()) {
    std::cerr << "aerofit compare: no candidate's fit converged; no result written\n";
    return 1;
  }
  if (!o.plot.empty()) {
    PerFlightResult points;
    if (o.per_flight_points) points = FitEachFlight(obs, s, s.threads);
    WritePlot(o.plot, "coefficient laws", LawPanels(c, o.per_flight_points ? &points : nullptr));
  }
  WriteFileAtomically(o.out, c.report.dump(2) + "\n");
  return 0;
}

const bool compare_registered = RegisterCommand(
    {"compare", [](CLI::App* sub) -> std::function<int()> {
       auto o = std::make_shared<CompareOptions>();
       sub->footer(
           "Example:\n"
           "  aerofit compare datasets/paper/observations/balls.json --laws "
           "datasets/laws/balls_magnus_laws.json --folds 2 --out compare.json --plot laws.png\n"
           "The candidates file (aerofit.laws/1) lists {\"name\", \"coefficients\"}: the\n"
           "coefficients each candidate gives every flight (docs/FORMATS.md, MODEL.md 4.4).");
       sub->add_option("observations", o->files, "Observation files (aerofit.observations/1)")
           ->required();
       sub->add_option("--laws", o->laws, "Candidate laws (aerofit.laws/1)")->required();
       sub->add_option("--folds", o->folds,
                       "Cross-validation folds over flights (default 5; 0: none)");
       sub->add_option("--out", o->out, "Comparison JSON (- for stdout)");
       sub->add_option("--plot", o->plot, "PNG of the fitted laws with their 95% bands");
       sub->add_flag("--per-flight-points", o->per_flight_points,
                     "With --plot: each flight's own constants, fitted alone, as points");
       sub->add_option("--free", o->free,
                       "Free parameters, as for fit (default: every parameter of cd, cm, and "
                       "cl of discs, and each flight's free_launch)");
       sub->add_option("--magnus-law", o->magnus_law, "paper or linear (default: the scenarios')");
       sub->add_flag("--per-object", o->per_object, "One coefficient block per object");
       sub->add_option("--max-iterations", o->max_iterations, "Solver iterations (default 200)");
       sub->add_option("--threads", o->threads, "Threads (0: every core)");
       sub->add_flag("--polish", o->polish,
                     "Polish every fit's launch nuisances (fit --polish): each flight refitted "
                     "alone from several starts, so that the laws are compared at the best "
                     "nuisances each allows");
       return [o] { return RunCompare(*o); };
     }});

}  // namespace
}  // namespace aerofit::cli
