// aerofit reproduce [datasets/paper] [--out report.json] [--plots DIR]
//
// Runs the paper's seven cases with the paper's coefficients and sets the
// result beside the paper's own simulated values and the experiments. The
// differences are shown, not tuned away (MODEL.md section 9).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include "aerofit/core/atomic_file.h"
#include "aerofit/core/error.h"
#include "command.h"
#include "support/flight_tables.h"
#include "support/paper_cases.h"
#include "support/plot.h"
#include "support/reproduce_refit.h"

namespace aerofit::cli {
namespace {

struct ReproduceOptions {
  std::string dir = "datasets/paper";
  std::string out;
  std::string plots;
  bool refit = true;
};

// The landing spread of a chaotic case: launches changed by 1e-12 relative
// and integrator tolerances changed tenfold.
nlohmann::json LandingSpread(const Scenario& base) {
  std::vector<Scenario> variants;
  for (double f : {-1e-12, 1e-12}) {
    Scenario s = base;
    s.launch.speed *= 1 + f;
    variants.push_back(s);
    s = base;
    s.launch.pitch *= 1 + f;
    variants.push_back(s);
  }
  for (double k : {0.1, 10.0}) {
    Scenario s = base;
    s.options.integrator.tolerance *= k;
    s.options.integrator.rtol *= k;
    variants.push_back(s);
  }
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (const Scenario& s : variants) {
    const FlightResult<double> r = RunScenario(s);
    xmin = std::min(xmin, r.end.state.p_W[0]);
    xmax = std::max(xmax, r.end.state.p_W[0]);
    ymin = std::min(ymin, r.end.state.p_W[1]);
    ymax = std::max(ymax, r.end.state.p_W[1]);
  }
  return {{"runs", variants.size()},
          {"x_end", {xmin, xmax}},
          {"y_end", {ymin, ymax}},
          {"note",
           "launch changed by 1e-12 relative and integrator tolerance changed "
           "tenfold: the spread, not one number, is the paper-law result"}};
}

std::string Fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

int RunReproduce(const ReproduceOptions& o) {
  const PaperCases paper = LoadPaperCases(o.dir);
  nlohmann::json report;
  report["format"] = "aerofit.reproduce/1";
  report["source"] = paper.source;
  report["interval_rule"] = paper.interval_rule;
  report["coefficients"] =
      "the paper's: prism cd 0.03, cl 0.085, cm 0 (not given); surface cd 0.1, cm 0.31";
  nlohmann::json cases = nlohmann::json::array();

  std::optional<PaperRefit> refit;
  if (o.refit) refit = RefitPaper(paper);

  std::ostringstream table;
  table << "case quantity    paper-sim  experiment      ours(paper coef)  "
           "ours-paper  ours-exp  in-exp";
  if (refit) table << "  refit-pred  in-exp";
  table << "\n";
  std::vector<std::pair<std::string, std::vector<Panel>>> figures;
  for (const PaperCase& c : paper.cases) {
    const FlightResult<double> r = RunScenario(c.scenario);
    const auto ours = FlightQuantities(r);
    nlohmann::json jc;
    jc["id"] = c.id;
    jc["object"] = c.object;
    jc["scenario"] = c.scenario_path;
    jc["event"] = {{"kind", EndKindName(r.end.kind)}, {"reached", r.end.reached}};
    jc["ours"] = ours;
    jc["paper_simulation"] = c.paper_simulation;
    if (!c.paper_text.empty()) jc["paper_text"] = c.paper_text;
    nlohmann::json exp, diff_paper, diff_exp, accepts;
    std::set<std::string> keys;
    for (const auto& [k, v] : c.paper_simulation) keys.insert(k);
    for (const auto& [k, m] : c.experiment) keys.insert(k);
    for (const std::string& k : keys) {
      const auto po = c.paper_simulation.find(k);
      const auto eo = c.experiment.find(k);
      const auto oo = ours.find(k);
      std::string line = c.id + "   " + k;
      line.resize(16, ' ');
      char buf[256];
      std::snprintf(
          buf, sizeof buf, "%-10s %-15s %-17s ",
          po != c.paper_simulation.end() ? Fmt(po->second).c_str() : "-",
          eo != c.experiment.end() ? eo->second.Describe().c_str() : "-",
          oo != ours.end() ? Fmt(oo->second).c_str() : (k == "y_at_plane" ? "not reached" : "-"));
      line += buf;
      if (oo != ours.end() && po != c.paper_simulation.end()) {
        diff_paper[k] = oo->second - po->second;
        std::snprintf(buf, sizeof buf, "%-11s ", Fmt(oo->second - po->second).c_str());
      } else {
        std::snprintf(buf, sizeof buf, "%-11s ", "-");
      }
      line += buf;
      if (eo != c.experiment.end()) {
        const Measured& m = eo->second;
        nlohmann::json je;
        if (m.low) je["interval"] = {*m.low, *m.high};
        if (m.value) je = {{"value", *m.value}, {"sigma", *m.sigma}};
        if (m.upper) je["upper"] = *m.upper;
        if (m.Centre()) je["fitted_as"] = {{"value", *m.Centre()}, {"sigma", *m.Sigma()}};
        exp[k] = je;
        if (oo != ours.end()) {
          const bool ok = m.Accepts(oo->second);
          accepts[k] = ok;
          const std::string d = m.Centre() ? Fmt(oo->second - *m.Centre()) : "-";
          std::snprintf(buf, sizeof buf, "%-9s %-6s", d.c_str(), ok ? "yes" : "NO");
          if (m.Centre()) diff_exp[k] = oo->second - *m.Centre();
        } else {
          accepts[k] = false;
          std::snprintf(buf, sizeof buf, "%-9s %-6s", "-", "NO");
        }
        line += buf;
      } else {
        line += "-         -     ";
      }
      if (refit) {
        const auto pred = refit->predictions.find(c.id);
        std::string pv = "-", ok = "-";
        if (pred != refit->predictions.end()) {
          const auto q = pred->second.find(k);
          if (q != pred->second.end()) {
            pv = Fmt(q->second);
            if (eo != c.experiment.end()) ok = eo->second.Accepts(q->second) ? "yes" : "NO";
          } else if (k == "y_at_plane") {
            pv = "not reached";
          }
        }
        std::snprintf(buf, sizeof buf, "  %-11s %-6s", pv.c_str(), ok.c_str());
        line += buf;
      }
      table << line << "\n";
    }
    jc["experiment"] = exp;
    jc["ours_minus_paper"] = diff_paper;
    jc["ours_minus_experiment"] = diff_exp;
    jc["within_experiment"] = accepts;
    if (!c.experiment_note.empty()) jc["experiment_note"] = c.experiment_note;
    jc["inconsistencies"] = c.inconsistencies;
    jc["notes"] = c.scenario.notes;
    if (c.chaotic) {
      jc["landing_spread_paper_law"] = LandingSpread(c.scenario);
      Scenario lin = c.scenario;
      lin.coefficients.magnus_law = MagnusLaw::kLinear;
      jc["ours_linear_magnus_law"] = FlightQuantities(RunScenario(lin));
    }
    if (refit) {
      const auto pred = refit->predictions.find(c.id);
      if (pred != refit->predictions.end()) jc["refit_prediction"] = pred->second;
    }
    cases.push_back(jc);

    if (!o.plots.empty()) {
      Panel side = SideViewPanel(), top = TopViewPanel();
      const FlightResult<double> dense = DenseFlight(c.scenario);
      AddFlightCurves(dense, "ours, paper coefficients", kBlue, false, &side, &top);
      if (refit) {
        const auto rs = refit->scenarios.find(c.id);
        if (rs != refit->scenarios.end()) {
          AddFlightCurves(DenseFlight(rs->second), "ours, refit coefficients", kOrange, true, &side,
                          &top);
        }
      }
      const auto px = c.paper_simulation.find("x_end");
      const auto py = c.paper_simulation.find("y_end");
      if (px != c.paper_simulation.end()) {
        Curve pt{"paper's simulation (landing)", {px->second}, {0.0}, kRed, false, true};
        side.curves.push_back(pt);
        if (py != c.paper_simulation.end()) {
          top.curves.push_back(
              Curve{"paper's simulation (landing)", {px->second}, {py->second}, kRed, false, true});
        }
      }
      const auto pyp = c.paper_simulation.find("y_at_plane");
      if (pyp != c.paper_simulation.end() && c.scenario.options.event.kind == EventKind::kPlaneX) {
        top.curves.push_back(Curve{"paper's simulation at the plane",
                                   {c.scenario.options.event.plane_x},
                                   {pyp->second},
                                   kRed,
                                   false,
                                   true});
      }
      const auto ex = c.experiment.find("x_end");
      const auto ey = c.experiment.find("y_end");
      auto span = [](const Measured& m, double* a, double* b) {
        if (m.low) {
          *a = *m.low, *b = *m.high;
        } else if (m.value) {
          *a = *m.value - *m.sigma, *b = *m.value + *m.sigma;
        } else {
          *a = -*m.upper, *b = *m.upper;
        }
      };
      if (ex != c.experiment.end()) {
        double x0, x1, y0 = -0.05, y1 = 0.05;
        span(ex->second, &x0, &x1);
        side.boxes.push_back(Box{"experiment (landing x)", x0, x1, y0, y1, kGreen});
        if (ey != c.experiment.end()) span(ey->second, &y0, &y1);
        top.boxes.push_back(Box{"experiment (landing region)", x0, x1, y0, y1, kGreen});
      }
      const auto eyp = c.experiment.find("y_at_plane");
      if (eyp != c.experiment.end() && eyp->second.upper) {
        const double X = c.scenario.options.event.plane_x;
        top.boxes.push_back(Box{"goal mouth (experiment: |y| < 2.42 m)", X, X, -*eyp->second.upper,
                                *eyp->second.upper, kGreen});
      }
      figures.emplace_back(c.id, std::vector<Panel>{side, top});
    }
  }
  report["cases"] = cases;
  if (refit) report["refit"] = refit->report;

  // Write every output only after all the work succeeded.
  if (!o.plots.empty()) {
    std::filesystem::create_directories(o.plots);
    for (const auto& [id, panels] : figures) {
      WritePlot((std::filesystem::path(o.plots) / (id + ".png")).string(), id + ": paper case",
                panels);
    }
  }
  if (!o.out.empty()) WriteFileAtomically(o.out, report.dump(2) + "\n");
  std::FILE* table_stream = o.out == "-" ? stderr : stdout;
  std::fputs(table.str().c_str(), table_stream);
  if (refit) std::fputs(refit->summary.c_str(), table_stream);
  std::fprintf(stderr, "reproduce: %zu cases from %s%s%s\n", paper.cases.size(), o.dir.c_str(),
               o.out.empty() ? "" : ", report ", o.out.c_str());
  return 0;
}

const bool reproduce_registered = RegisterCommand(
    {"reproduce", [](CLI::App* sub) -> std::function<int()> {
       auto o = std::make_shared<ReproduceOptions>();
       sub->footer(
           "Example:\n"
           "  aerofit reproduce datasets/paper --no-refit --out report.json --plots plots\n"
           "Without --no-refit it also refits the paper's coefficients to its experiments and\n"
           "adds the refit's predictions (about a minute more), as tools/main_job.sh does.");
       sub->add_option("dir", o->dir, "Paper dataset directory (with cases.json)");
       sub->add_option("--out", o->out, "JSON report (- for stdout)");
       sub->add_option("--plots", o->plots, "Directory for one PNG per case");
       sub->add_flag("!--no-refit", o->refit, "Skip the refit of the coefficients");
       return [o] { return RunReproduce(*o); };
     }});

}  // namespace
}  // namespace aerofit::cli
