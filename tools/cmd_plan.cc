// aerofit plan DESIGN.json... [--free cd,cm,...] [--out plan.json] [--plot plan.png]
//     [--target cd=2%] [--sweep fps=15:120[:N]] [--rank d-optimal|sigma:cd]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <sstream>

#include "aerofit/core/atomic_file.h"
#include "aerofit/core/error.h"
#include "aerofit/core/json_input.h"
#include "aerofit/fit/design.h"
#include "aerofit/fit/design_sweep.h"
#include "aerofit/fit/plan.h"
#include "command.h"
#include "support/fit_options.h"
#include "support/observation_files.h"
#include "support/output_paths.h"
#include "support/plan_plot.h"

namespace aerofit::cli {
namespace {

struct PlanOptions {
  std::vector<std::string> designs;
  std::vector<std::string> free;
  std::string out = "-";
  std::string plot;
  std::vector<std::string> targets;
  std::vector<std::string> sweeps;
  std::string rank;
};

// A design file: aerofit.design/1, or an observations file read with this
// program's camera readers.
Design ReadDesign(const std::string& path) {
  const nlohmann::json j = LoadJsonFile(path);
  if (j.is_object() && j.contains("format") && j["format"] == "aerofit.observations/1") {
    Design d;
    d.file = path;
    d.observations = ReadObservations(path);
    return d;
  }
  return LoadDesign(path);
}

PlanResult Plan(const Design& d, const std::vector<std::string>& free) {
  if (d.observations) {
    FitSettings s;
    s.free = free;
    return PlanObservations({*d.observations}, s);
  }
  return PlanDesign(d, free);
}

// "cd=2%" (relative) or "cd=0.001" (a sigma in report units).
struct Target {
  std::string name;
  double value = 0.0;
  bool relative = false;
};

Target ParseTarget(const std::string& text) {
  const std::size_t eq = text.find('=');
  Target t;
  t.name = text.substr(0, eq);
  std::string v = eq == std::string::npos ? "" : text.substr(eq + 1);
  if (!v.empty() && v.back() == '%') {
    t.relative = true;
    v.pop_back();
  }
  std::size_t used = 0;
  try {
    t.value = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (t.name.empty() || used == 0 || used != v.size() || !(t.value > 0) ||
      !std::isfinite(t.value)) {
    throw InputError("--target " + text +
                     ": expected NAME=P% (a relative sigma) or NAME=SIGMA, e.g. cd=2%");
  }
  if (t.relative) t.value /= 100.0;
  return t;
}

// The ranking criterion's score of a plan: smaller is better.
double Score(const PlanResult& p, const std::string& criterion) {
  if (criterion == "d-optimal") return LogDetCoefficientCovariance(p);
  const std::string name = criterion.substr(6);  // "sigma:NAME"
  const std::vector<int> idx = ParametersNamed(p, name);
  if (idx.empty()) return std::numeric_limits<double>::infinity();
  const double s = p.parameters[idx[0]].sigma;
  return std::isfinite(s) ? s : std::numeric_limits<double>::infinity();
}

nlohmann::json Finite(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json SweepPointJson(const PlanResult& p) {
  nlohmann::json sigma = nlohmann::json::object(), rel = nlohmann::json::object();
  for (const FitParameter& q : p.parameters) {
    sigma[q.name] = Finite(q.sigma);
    rel[q.name] = Finite(q.value != 0 ? q.sigma / std::abs(q.value) : std::nan(""));
  }
  return {{"identifiable", p.identifiable},
          {"rank", p.rank},
          {"observations", p.observations},
          {"sigma", sigma},
          {"relative_sigma", rel},
          {"log_det_coefficient_covariance", Finite(LogDetCoefficientCovariance(p))},
          {"seconds", p.seconds}};
}

int RunPlan(const PlanOptions& o) {
  CheckWritableDirectory(o.out, "--out");
  CheckWritableDirectory(o.plot, "--plot");
  const std::vector<std::string> free = SplitCommas(o.free);
  std::vector<Target> targets;
  for (const std::string& t : o.targets) targets.push_back(ParseTarget(t));
  std::vector<DesignSweep> sweep_specs;
  for (const std::string& s : o.sweeps) sweep_specs.push_back(ParseDesignSweep(s));
  if (!o.rank.empty() && o.rank != "d-optimal" &&
      !(o.rank.rfind("sigma:", 0) == 0 && o.rank.size() > 6)) {
    throw InputError("--rank " + o.rank + ": expected d-optimal or sigma:NAME (e.g. sigma:cd)");
  }

  std::vector<Design> designs;
  for (const std::string& f : o.designs) designs.push_back(ReadDesign(f));
  std::vector<PlanResult> plans;
  for (const Design& d : designs) {
    plans.push_back(Plan(d, free));
    if (designs.size() > 1) std::cerr << "plan of " << d.file << ":\n";
    std::cerr << PlanSummary(plans.back());
  }
  const PlanResult& base = plans.front();
  nlohmann::json report = PlanJson(base);
  report["format"] = "aerofit.plan/1";
  report["design"] = designs.front().file;

  // How many throws.
  nlohmann::json tj = nlohmann::json::array();
  for (const Target& t : targets) {
    for (const ThrowsNeeded& n : ThrowsForTarget(base, t.name, t.value, t.relative)) {
      char b[64];
      std::snprintf(b, sizeof b, "%.3g", n.target_sigma);
      std::cerr << "  target " << n.parameter << " sigma " << b;
      if (t.relative) {
        std::snprintf(b, sizeof b, " (%.3g%%)", 100 * t.value);
        std::cerr << b;
      }
      std::cerr << ": ";
      if (n.copies > 0) {
        std::cerr << n.copies << " cop" << (n.copies == 1 ? "y" : "ies")
                  << " of the design = " << n.throws << " throws (sigma " << n.sigma << "); "
                  << n.note << "\n";
      } else {
        std::cerr << n.note << "\n";
      }
      tj.push_back({{"parameter", n.parameter},
                    {"target_sigma", n.target_sigma},
                    {"target_relative", t.relative ? nlohmann::json(t.value) : nullptr},
                    {"copies", n.copies > 0 ? nlohmann::json(n.copies) : nullptr},
                    {"throws", n.copies > 0 ? nlohmann::json(n.throws) : nullptr},
                    {"sigma", n.copies > 0 ? Finite(n.sigma) : nullptr},
                    {"scaling", n.exact_scaling ? "1/sqrt(n)" : "information of n copies"},
                    {"note", n.note}});
    }
  }
  report["targets"] = tj;

  // Sweeps, one quantity at a time about the first design.
  std::vector<PlanSweepResult> sweeps;
  nlohmann::json sj = nlohmann::json::array();
  struct Candidate {
    std::string label;
    double score;
  };
  std::vector<Candidate> candidates;
  for (const DesignSweep& spec : sweep_specs) {
    PlanSweepResult s;
    s.quantity = spec.quantity;
    nlohmann::json points = nlohmann::json::array();
    int planned = 0;
    for (double v : spec.values) {
      const Design d = SweptDesign(designs.front(), spec.quantity, v);
      s.values.push_back(v);
      nlohmann::json pj;
      try {
        s.plans.push_back(Plan(d, free));
        s.errors.push_back("");
        pj = SweepPointJson(s.plans.back());
        ++planned;
        if (!o.rank.empty()) {
          std::ostringstream label;
          label << spec.quantity << "=" << v;
          candidates.push_back({label.str(), Score(s.plans.back(), o.rank)});
        }
      } catch (const InputError& e) {
        // A point the cameras do not see: the sweep goes on without it.
        s.plans.emplace_back();
        s.errors.push_back(e.what());
        pj = {{"error", e.what()}};
      }
      pj["value"] = v;
      points.push_back(pj);
    }
    if (planned == 0) {
      throw InputError("--sweep " + spec.quantity + ": no point of the sweep could be planned (" +
                       s.errors.front() + ")");
    }
    std::cerr << "  sweep " << spec.quantity << ":";
    for (std::size_t k = 0; k < s.values.size(); ++k) {
      std::cerr << (k ? "," : "") << " " << s.values[k] << " -> ";
      if (!s.errors[k].empty()) {
        std::cerr << "(not seen)";
        continue;
      }
      bool first = true;
      for (const FitParameter& p : s.plans[k].parameters) {
        if (!p.coefficient) continue;
        char b[32];
        std::snprintf(b, sizeof b, "%.3g%%",
                      p.value != 0 ? 100 * p.sigma / std::abs(p.value) : std::nan(""));
        std::cerr << (first ? "" : " ") << p.name << " " << b;
        first = false;
      }
    }
    std::cerr << "\n";
    sj.push_back({{"quantity", spec.quantity}, {"points", points}});
    sweeps.push_back(std::move(s));
  }
  report["sweeps"] = sj;
  if (designs.size() > 1) {
    nlohmann::json dj = nlohmann::json::array();
    for (std::size_t k = 0; k < designs.size(); ++k) {
      nlohmann::json one = PlanJson(plans[k]);
      one["design"] = designs[k].file;
      dj.push_back(one);
    }
    report["designs"] = dj;
  }
  if (!o.rank.empty()) {
    for (std::size_t k = 0; k < designs.size(); ++k) {
      candidates.insert(candidates.begin() + k, {designs[k].file, Score(plans[k], o.rank)});
    }
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& a, const Candidate& b) { return a.score < b.score; });
    nlohmann::json order = nlohmann::json::array();
    std::cerr << "  ranking by " << o.rank << " (best first):";
    for (const Candidate& c : candidates) {
      order.push_back({{"design", c.label}, {"score", Finite(c.score)}});
      std::cerr << " " << c.label;
    }
    std::cerr << "\n";
    report["ranking"] = {
        {"criterion", o.rank},
        {"score", o.rank == "d-optimal"
                      ? "log det of the coefficients' covariance (smaller is better)"
                      : "the predicted sigma of " + o.rank.substr(6) + " (smaller is better)"},
        {"order", order}};
  }
  if (!o.plot.empty()) WritePlanPlot(o.plot, base, sweeps);
  WriteFileAtomically(o.out, report.dump(2) + "\n");
  return 0;
}

const bool plan_registered = RegisterCommand(
    {"plan", [](CLI::App* sub) -> std::function<int()> {
       auto o = std::make_shared<PlanOptions>();
       sub->footer(
           "Examples:\n"
           "  aerofit plan datasets/plan/ball_side.json --free cd,cm,speed --target cd=2%\n"
           "  aerofit plan datasets/plan/ball_side.json --sweep fps=15:120:8 --plot plan.png\n"
           "  aerofit plan datasets/paper/observations/balls.json --free cd,cm --target cd=1%\n"
           "A design is aerofit.design/1 (FORMATS.md) or an observations file (its flights,\n"
           "times, cameras and sigmas; the observed values are ignored). --free as in\n"
           "`aerofit fit`. --sweep QUANTITY=LOW:HIGH[:N] or =A,B,... with QUANTITY fps,\n"
           "distance, exposure, cameras, speed, pitch_deg or throws; --rank orders the designs\n"
           "and sweep points by d-optimal (log det of the coefficients' covariance) or\n"
           "sigma:NAME.");
       sub->add_option("designs", o->designs, "Design files (aerofit.design/1 or observations)")
           ->required();
       sub->add_option("--free", o->free, "Free parameters, comma-separated (as `fit --free`)")
           ->allow_extra_args(false);
       sub->add_option("--out", o->out, "Plan JSON, aerofit.plan/1 (- for stdout)");
       sub->add_option("--plot", o->plot, "PNG of the predicted sigmas against the sweep");
       sub->add_option("--target", o->targets,
                       "NAME=P% or NAME=SIGMA: the throws needed for that sigma")
           ->allow_extra_args(false);
       sub->add_option("--sweep", o->sweeps, "QUANTITY=LOW:HIGH[:N] or QUANTITY=A,B,...")
           ->allow_extra_args(false);
       sub->add_option("--rank", o->rank, "d-optimal or sigma:NAME");
       return [o] { return RunPlan(*o); };
     }});

}  // namespace
}  // namespace aerofit::cli
