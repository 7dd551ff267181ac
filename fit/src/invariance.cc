#include "aerofit/fit/invariance.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "aerofit/core/error.h"
#include "aerofit/core/flight.h"
#include "aerofit/fit/statistics.h"
#include "report_format.h"

namespace aerofit {

using report::FiniteOrNull;
using report::Fmt;

namespace {

// Objects in order of appearance.
std::vector<std::string> ObjectsInOrder(const std::vector<Observations>& observations) {
  std::vector<std::string> objects;
  for (const Observations& o : observations) {
    for (const FlightObservations& f : o.flights) {
      if (std::find(objects.begin(), objects.end(), f.object) == objects.end()) {
        objects.push_back(f.object);
      }
    }
  }
  return objects;
}

// The observations of one object's flights.
std::vector<Observations> FlightsOf(const std::vector<Observations>& observations,
                                    const std::string& name) {
  std::vector<Observations> subset;
  for (const Observations& o : observations) {
    Observations s = o;
    s.flights.clear();
    for (const FlightObservations& f : o.flights) {
      if (f.object == name) s.flights.push_back(f);
    }
    if (!s.flights.empty()) subset.push_back(std::move(s));
  }
  return subset;
}

// Whether the --free entry `e` names a coefficient or a law parameter
// ("cd", "cm.a", "surface.cd", "tennis.cm.a").
bool IsCoefficientEntry(const std::string& e) {
  for (std::size_t start = 0;;) {
    const std::size_t dot = e.find('.', start);
    const std::string part = e.substr(start, dot == std::string::npos ? dot : dot - start);
    if (part == "cd" || part == "cl" || part == "cm") return true;
    if (dot == std::string::npos) return false;
    start = dot + 1;
  }
}

// One object fitted on its own. A coefficient parameter that no
// observation of this object depends on (cm of a ball that does not spin;
// the far side, `at` and `width` of a drag crisis its flights never come
// near, where the step is flat to the last digit) is fixed and the object
// refitted, so that what the object does determine enters the tests;
// `fixed` gets their names, `notes` why. A combination of parameters the
// data cannot resolve (the intercept and slope of a line at one S) is not
// fixed: fixing one would bias the other by the value chosen, so the object
// is then not identifiable on its own, as it says.
FitResult FitObjectAlone(const std::string& object, const std::vector<Observations>& subset,
                         const FitSettings& separate, std::vector<std::string>* fixed,
                         std::vector<std::string>* notes) {
  FitResult r = FitObservations(subset, separate);
  if (!r.converged || r.no_effect.empty()) return r;
  FitSettings again = separate;
  again.free.clear();
  for (const std::string& e : separate.free) {
    if (!IsCoefficientEntry(e)) again.free.push_back(e);
  }
  std::vector<std::string> dropped;
  bool any_left = false;
  for (const FitParameter& p : r.parameters) {
    if (!p.coefficient) continue;
    if (std::find(r.no_effect.begin(), r.no_effect.end(), p.name) != r.no_effect.end()) {
      dropped.push_back(p.name.substr(p.name.find('.') + 1));
    } else {
      again.free.push_back(p.name);
      any_left = true;
    }
  }
  // No coefficient among them, or none left free: the fit as it is.
  if (dropped.empty() || !any_left) return r;
  FitResult refit = FitObservations(subset, again);
  if (!refit.converged) return r;
  for (const std::string& d : dropped) {
    fixed->push_back(d);
    notes->push_back(d + " fixed: no observation of " + object + " depends on it");
  }
  return refit;
}

GroupRange RangeOf(std::vector<double> v) {
  // A flight that could not be flown gives NaN: left out (and a sort with
  // NaN in it has no order to keep).
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return {v.front(), n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]), v.back()};
}

// The launch values of each group over the fit's flights.
std::array<GroupRange, 3> GroupRanges(const FitResult& r) {
  std::array<std::vector<double>, 3> at;
  for (const Scenario& s : r.fitted_scenarios) {
    const FlowGroups<double> g = LaunchGroups(s);
    for (int k = 0; k < 3; ++k) at[k].push_back(g.of(static_cast<FlowGroup>(k)));
  }
  std::array<GroupRange, 3> out;
  for (int k = 0; k < 3; ++k) out[k] = RangeOf(at[k]);
  return out;
}

// The groups along each fitted flight (ObjectEstimate::observed): the
// fitted scenario flown in double from its launch to its last point or
// pixel (to its end when it has endpoints, or nothing timed), sampled at 16
// instants. Without fitted scenarios for every flight: the launch values.
std::array<GroupRange, 3> ObservedGroupRanges(const std::vector<Observations>& subset,
                                              const FitResult& r) {
  std::vector<const FlightObservations*> flights;
  for (const Observations& o : subset) {
    for (const FlightObservations& f : o.flights) flights.push_back(&f);
  }
  if (flights.size() != r.fitted_scenarios.size()) return GroupRanges(r);
  constexpr int kInstants = 16;
  std::array<std::vector<double>, 3> at;
  for (std::size_t i = 0; i < flights.size(); ++i) {
    const FlightObservations& f = *flights[i];
    const Scenario& s = r.fitted_scenarios[i];
    double last = -1.0;
    for (const PointObservation& p : f.points) last = std::max(last, p.t - f.t0);
    for (const PixelObservation& p : f.pixels) last = std::max(last, p.t - f.t0);
    FlightOptions options = s.options;
    if (last > 0.0 && f.endpoints.empty()) {
      options.event.kind = EventKind::kNone;
      options.max_time = last + 1e-9;
    }
    double end = last;
    if (!(last > 0.0 && f.endpoints.empty())) {
      end = SimulateFlight(s.Model(), s.launch, options).end.state.t;
    }
    std::vector<double> times;
    for (int k = 0; k < kInstants; ++k) times.push_back(end * k / (kInstants - 1));
    const FlightResult<double> flown = SimulateFlight(s.Model(), s.launch, options, times);
    for (const FlightSample<double>& x : flown.samples) {
      if (!x.valid) continue;
      const Mat3<double> R_WB = RotationOf(x.q_WB);
      const FlowGroups<double> g = FlowGroupsAt(
          s.body.mesh, s.air.rho, s.coefficients.laws.viscosity,
          Vec3<double>(R_WB.transpose() * x.v_W), Vec3<double>(R_WB.transpose() * x.w_W));
      for (int k = 0; k < 3; ++k) at[k].push_back(g.of(static_cast<FlowGroup>(k)));
    }
  }
  std::array<GroupRange, 3> out;
  for (int k = 0; k < 3; ++k) out[k] = RangeOf(at[k]);
  return out;
}

// Objects of one family must carry laws of one shape: the shared fit needs
// it, and the Wald test compares parameters of the same names.
void CheckLawShapes(const std::vector<Observations>& observations) {
  std::map<std::string, std::pair<std::string, CoefficientLaws>> first;  // family -> (who, laws)
  for (const Observations& o : observations) {
    for (const FlightObservations& f : o.flights) {
      if (f.scenario.body.family() == ElementFamily::kLumped) continue;
      const std::string family = FamilyName(f.scenario.body.family());
      const auto [it, inserted] = first.try_emplace(
          family, "flight '" + f.name + "' of '" + f.object + "'", f.scenario.coefficients.laws);
      if (!inserted && !it->second.second.SameShape(f.scenario.coefficients.laws)) {
        throw InputError(o.file + ": flight '" + f.name + "' of '" + f.object +
                         "' has coefficient laws of another shape than " + it->second.first +
                         " (family " + family +
                         "): the objects tested must share the laws' shape (--laws gives every "
                         "flight the same)");
      }
    }
  }
}

// The object's coefficients, their covariance and the notes of its fit.
ObjectEstimate EstimateOf(const std::string& name, const std::vector<Observations>& subset,
                          const FitResult& r, const std::vector<std::string>& fixed,
                          const std::vector<std::string>& fixed_notes) {
  ObjectEstimate e;
  e.object = name;
  e.fixed = fixed;
  e.flights = static_cast<int>(r.fitted_scenarios.size());
  e.groups = GroupRanges(r);
  e.observed = ObservedGroupRanges(subset, r);
  e.identifiable = r.identifiable;
  e.chi2 = r.chi2;
  e.observations = r.observations;
  std::vector<int> idx;
  for (std::size_t i = 0; i < r.parameters.size(); ++i) {
    const FitParameter& p = r.parameters[i];
    if (!p.coefficient) continue;
    e.names.push_back(p.name.substr(p.name.find('.') + 1));
    e.values.push_back(p.value);
    e.sigmas.push_back(p.sigma);
    idx.push_back(static_cast<int>(i));
  }
  e.family = FamilyName(subset.front().flights.front().scenario.body.family());
  e.covariance.resize(idx.size(), idx.size());
  e.robust_covariance.resize(idx.size(), idx.size());
  const bool sandwich = r.sandwich_computed && r.sandwich_covariance.rows() == r.covariance.rows();
  e.robust_kind = sandwich ? "sandwich" : "scaled";
  for (std::size_t a = 0; a < idx.size(); ++a) {
    for (std::size_t b = 0; b < idx.size(); ++b) {
      e.covariance(a, b) = r.covariance(idx[a], idx[b]);
      e.robust_covariance(a, b) =
          sandwich ? r.sandwich_covariance(idx[a], idx[b])
                   : r.covariance(idx[a], idx[b]) * r.sigma_scale * r.sigma_scale;
    }
  }
  e.notes = r.unidentifiable;
  for (const std::string& n : fixed_notes) e.notes.push_back(n);
  for (const std::string& w : r.warnings) e.notes.push_back(w);
  return e;
}

EqualityTest LikelihoodRatio(const std::vector<ObjectEstimate>& separate, const FitResult& shared,
                             const std::vector<std::string>& objects) {
  double chi2_sep = 0.0;
  int k_sep = 0;
  for (const ObjectEstimate& e : separate) chi2_sep += e.chi2;
  // Determined parameters of the separate fits: refit ranks.
  for (const ObjectEstimate& e : separate) {
    k_sep += e.identifiable ? static_cast<int>(e.names.size()) : 0;
  }
  int k_shared = 0;
  for (const FitParameter& p : shared.parameters) k_shared += p.coefficient;
  // Unidentifiable objects contribute what their data determine: at most
  // their observations.
  for (const ObjectEstimate& e : separate) {
    if (!e.identifiable) k_sep += std::min<int>(e.observations, e.names.size());
  }
  EqualityTest lr;
  lr.statistic = std::max(0.0, shared.chi2 - chi2_sep);
  lr.dof = k_sep - k_shared;
  lr.objects = objects;
  lr.available = lr.dof > 0;
  lr.p_value = lr.available ? ChiSquareSurvival(lr.statistic, lr.dof) : std::nan("");
  return lr;
}

// Adds one family's objects to the Wald test `w`. Objects may determine
// different coefficients (a drop only cd): equality is the linear
// hypothesis theta_k = S_k mu, tested by generalised least squares over the
// union of their coefficients. False (and `w` unchanged) when the family
// has no spare degree of freedom.
using CovarianceOf = Eigen::MatrixXd ObjectEstimate::*;

bool AddWaldFamily(const std::vector<const ObjectEstimate*>& list, CovarianceOf cov,
                   EqualityTest* w) {
  std::vector<std::string> uni;
  for (const ObjectEstimate* e : list) {
    for (const std::string& nm : e->names) {
      if (std::find(uni.begin(), uni.end(), nm) == uni.end()) uni.push_back(nm);
    }
  }
  const int q = static_cast<int>(uni.size());
  // Each coefficient in units of its largest sigma: a law's parameters
  // differ by many orders (cd.c1 of Re ~ 1e-7 beside cd.c0 ~ 0.1), and the
  // statistic does not change with the units.
  Eigen::VectorXd unit = Eigen::VectorXd::Zero(q);
  for (const ObjectEstimate* e : list) {
    for (std::size_t i = 0; i < e->names.size(); ++i) {
      const double s = std::sqrt((e->*cov)(i, i));
      const int j = std::find(uni.begin(), uni.end(), e->names[i]) - uni.begin();
      if (std::isfinite(s)) unit[j] = std::max(unit[j], s);
    }
  }
  for (int j = 0; j < q; ++j) {
    if (!(unit[j] > 0)) unit[j] = 1.0;
  }
  Eigen::MatrixXd info_sum = Eigen::MatrixXd::Zero(q, q);
  Eigen::VectorXd weighted = Eigen::VectorXd::Zero(q);
  std::vector<Eigen::MatrixXd> infos, selections;
  std::vector<Eigen::VectorXd> scaled;
  int total = 0;
  for (const ObjectEstimate* e : list) {
    const int p = static_cast<int>(e->names.size());
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(p, q);
    Eigen::VectorXd u(p);
    for (int i = 0; i < p; ++i) {
      const int j = std::find(uni.begin(), uni.end(), e->names[i]) - uni.begin();
      S(i, j) = 1.0;
      u[i] = unit[j];
    }
    const Eigen::MatrixXd c = u.asDiagonal().inverse() * (e->*cov) * u.asDiagonal().inverse();
    const Eigen::MatrixXd info = c.inverse();
    const Eigen::VectorXd v =
        Eigen::Map<const Eigen::VectorXd>(e->values.data(), p).cwiseQuotient(u);
    infos.push_back(info);
    selections.push_back(S);
    scaled.push_back(v);
    info_sum += S.transpose() * info * S;
    weighted += S.transpose() * info * v;
    total += p;
  }
  if (total <= q) return false;
  const Eigen::VectorXd mean = info_sum.ldlt().solve(weighted);
  for (std::size_t k = 0; k < list.size(); ++k) {
    const Eigen::VectorXd d = scaled[k] - selections[k] * mean;
    w->statistic += d.dot(infos[k] * d);
    w->objects.push_back(list[k]->object);
  }
  w->dof += total - q;
  return true;
}

// Largest pairwise difference per coefficient both objects determine, in
// combined sigmas; kept in `out` when larger than the one there.
void UpdateLargestDifference(const std::vector<const ObjectEstimate*>& list, CovarianceOf cov,
                             InvarianceResult* out) {
  for (std::size_t a = 0; a < list.size(); ++a) {
    for (std::size_t b = a + 1; b < list.size(); ++b) {
      for (std::size_t i = 0; i < list[a]->names.size(); ++i) {
        const auto it = std::find(list[b]->names.begin(), list[b]->names.end(), list[a]->names[i]);
        if (it == list[b]->names.end()) continue;
        const std::size_t jb = it - list[b]->names.begin();
        const double diff = list[a]->values[i] - list[b]->values[jb];
        const double s = std::sqrt((list[a]->*cov)(i, i) + (list[b]->*cov)(jb, jb));
        if (s > 0 && std::abs(diff) / s > out->largest_difference_sigma) {
          out->largest_difference_sigma = std::abs(diff) / s;
          out->largest_difference = list[a]->names[i] + ": " + list[a]->object + " " +
                                    Fmt(list[a]->values[i], 4) + " vs " + list[b]->object + " " +
                                    Fmt(list[b]->values[jb], 4) + " (" +
                                    Fmt(std::abs(diff) / s, 3) + " combined sigma)";
        }
      }
    }
  }
}

// Wald, per family, over identifiable objects, with each object's
// covariance `cov`; and the largest difference within the families tested
// (when `largest`).
void WaldTest(CovarianceOf cov, EqualityTest* w, InvarianceResult* out, bool largest) {
  std::map<std::string, std::vector<const ObjectEstimate*>> by_family;
  for (const ObjectEstimate& e : out->objects) {
    if (e.identifiable && (e.*cov).allFinite() && !e.names.empty()) {
      by_family[e.family].push_back(&e);
    }
  }
  for (const auto& [family, list] : by_family) {
    if (list.size() < 2) continue;
    if (AddWaldFamily(list, cov, w) && largest) UpdateLargestDifference(list, cov, out);
  }
  w->available = w->dof > 0;
  w->p_value = w->available ? ChiSquareSurvival(w->statistic, w->dof) : std::nan("");
}

// The verdict, in plain words.
std::string Verdict(const InvarianceResult& out) {
  std::string v;
  const EqualityTest& w = out.wald;
  const EqualityTest& lr = out.likelihood_ratio;
  const bool any = w.available || lr.available;
  if (!any) {
    v = "no test possible: fewer than two objects have identifiable coefficients "
        "and the shared fit has no spare degrees of freedom";
  } else {
    // The robust test decides when it can; the formal ones trust every
    // flight to follow the model.
    const EqualityTest& rw = out.wald_robust;
    const double p = rw.available
                         ? rw.p_value
                         : std::min(w.available ? w.p_value : 1.0, lr.available ? lr.p_value : 1.0);
    const bool laws = !out.laws.empty();
    if (p >= 0.05) {
      v = std::string("consistent: one set of ") +
          (laws ? "laws (the same curves)" : "coefficients") +
          " fits every object within the uncertainties (smallest p = " + Fmt(p, 3) + ")";
    } else {
      v = std::string("not consistent: the objects need different ") +
          (laws ? "laws (curves)" : "coefficients") + " (smallest p = " + Fmt(p, 3) + ")";
      if (!out.largest_difference.empty()) v += "; largest difference " + out.largest_difference;
    }
    if (rw.available) {
      v += " (robust Wald test, each object's sandwich or scaled covariance; the formal Wald "
           "and likelihood-ratio p = " +
           (w.available ? Fmt(w.p_value, 3) : std::string("-")) + ", " +
           (lr.available ? Fmt(lr.p_value, 3) : std::string("-")) + ")";
    }
  }
  std::vector<std::string> left_out;
  for (const ObjectEstimate& e : out.objects) {
    if (!e.identifiable) left_out.push_back(e.object);
  }
  if (!left_out.empty()) {
    v += ". Not identifiable on their own (left out of the Wald test): ";
    for (std::size_t i = 0; i < left_out.size(); ++i) v += (i ? ", " : "") + left_out[i];
  }
  for (const LawOverlap& l : out.laws) {
    if (!l.apart.empty()) {
      v += ". Some objects' ranges of " + l.group + " do not overlap: the equality of their " +
           l.coefficient + " curves is tested by extrapolation (see warnings)";
      break;
    }
  }
  return v;
}

// The report: aerofit.invariance/1.
nlohmann::json Report(const InvarianceResult& out) {
  nlohmann::json j;
  j["format"] = "aerofit.invariance/1";
  nlohmann::json objs = nlohmann::json::object();
  for (const ObjectEstimate& e : out.objects) {
    nlohmann::json o = {{"family", e.family},
                        {"identifiable", e.identifiable},
                        {"chi2", e.chi2},
                        {"observations", e.observations}};
    for (std::size_t i = 0; i < e.names.size(); ++i) {
      o[e.names[i]] = {{"value", e.values[i]}, {"sigma", FiniteOrNull(e.sigmas[i])}};
    }
    o["robust_covariance"] = e.robust_kind;
    for (std::size_t i = 0; i < e.names.size(); ++i) {
      o[e.names[i]]["sigma_robust"] = FiniteOrNull(std::sqrt(e.robust_covariance(i, i)));
    }
    o["notes"] = e.notes;
    o["fixed"] = e.fixed;
    o["flights"] = e.flights;
    // The groups' ranges; alpha only for discs, whose laws may use it.
    auto ranges = [&e](const std::array<GroupRange, 3>& of) {
      nlohmann::json out = nlohmann::json::object();
      for (int k = 0; k < 3; ++k) {
        if (k == static_cast<int>(FlowGroup::kAngleOfAttack) && e.family != "prism") continue;
        out[FlowGroupName(static_cast<FlowGroup>(k))] = {
            {"min", of[k].min}, {"median", of[k].median}, {"max", of[k].max}};
      }
      return out;
    };
    o["launch"] = ranges(e.groups);
    o["observed"] = ranges(e.observed);
    objs[e.object] = o;
  }
  j["objects"] = objs;
  j["shared"] = out.shared.report;
  auto test_json = [](const EqualityTest& t) {
    return nlohmann::json{{"statistic", t.statistic},
                          {"dof", t.dof},
                          {"p_value", FiniteOrNull(t.p_value)},
                          {"available", t.available},
                          {"objects", t.objects}};
  };
  j["wald"] = test_json(out.wald);
  j["likelihood_ratio"] = test_json(out.likelihood_ratio);
  j["wald_robust"] = test_json(out.wald_robust);
  j["largest_difference"] = out.largest_difference;
  j["verdict"] = out.verdict;
  j["laws"] = out.candidate.empty()
                  ? nlohmann::json()
                  : nlohmann::json{{"candidate", out.candidate}, {"file", out.candidate_file}};
  nlohmann::json overlap = nlohmann::json::array();
  for (const LawOverlap& l : out.laws) {
    nlohmann::json apart = nlohmann::json::array();
    for (const auto& [a, b] : l.apart) apart.push_back({a, b});
    overlap.push_back(
        {{"family", l.family},
         {"coefficient", l.coefficient},
         {"law", l.law},
         {"of", l.group},
         {"objects", l.objects},
         {"range", {l.min, l.max}},
         {"common", l.common_min <= l.common_max ? nlohmann::json{l.common_min, l.common_max}
                                                 : nlohmann::json()},
         {"apart", apart}});
  }
  j["law_overlap"] = overlap;
  nlohmann::json curves = nlohmann::json::array();
  for (const LawCurve& c : out.curves) {
    nlohmann::json sig = nlohmann::json::array();
    for (double v : c.sigma) sig.push_back(FiniteOrNull(v));
    curves.push_back({{"object", c.candidate},
                      {"block", c.block},
                      {"coefficient", c.coefficient},
                      {"of", c.group},
                      {"x", c.x},
                      {"value", c.value},
                      {"sigma_scaled", sig}});
  }
  j["curves"] = curves;
  j["warnings"] = out.warnings;
  j["notes"] = {
      "objects.*.launch: each object's flights' Re and S at their fitted launches (min, median, "
      "max); a law is evaluated along the whole flight, whose values drift from these as the "
      "ball slows",
      "law_overlap: for each law of a shared block, the union of its objects' launch ranges of "
      "its group and the range every object covers (null: none); apart: pairs whose ranges do "
      "not overlap, whose equal curves would be an extrapolation",
      "curves: each object's own fitted law and the shared one over the union range, with the "
      "1-sigma band of the fit's scaled covariance (NaN where a fit has none)"};
  return j;
}

// The laws (not constants) of the shared fit's blocks, with their
// objects' ranges of the law's group; warnings for ranges that do not
// overlap.
void LawOverlaps(InvarianceResult* out) {
  for (const auto& [key, laws] : out->shared.coefficient_laws) {
    if (!laws.active) continue;
    for (int k = 0; k < 3; ++k) {
      const CoefficientLaw& law = laws.law[k];
      if (law.form == LawForm::kConstant) continue;
      LawOverlap l;
      l.family = key;
      l.coefficient = ElementalCoefficientName(k);
      l.group = FlowGroupName(law.group);
      l.law = LawFormName(law.form);
      std::vector<const ObjectEstimate*> of;
      for (const ObjectEstimate& e : out->objects) {
        if (e.family == key && e.flights > 0) of.push_back(&e);
      }
      if (of.empty()) continue;
      const int g = static_cast<int>(law.group);
      l.min = l.common_min = of.front()->observed[g].min;
      l.max = l.common_max = of.front()->observed[g].max;
      for (const ObjectEstimate* e : of) {
        l.objects.push_back(e->object);
        l.min = std::min(l.min, e->observed[g].min);
        l.max = std::max(l.max, e->observed[g].max);
        l.common_min = std::max(l.common_min, e->observed[g].min);
        l.common_max = std::min(l.common_max, e->observed[g].max);
      }
      for (std::size_t a = 0; a < of.size(); ++a) {
        for (std::size_t b = a + 1; b < of.size(); ++b) {
          const GroupRange& ra = of[a]->observed[g];
          const GroupRange& rb = of[b]->observed[g];
          if (ra.max >= rb.min && rb.max >= ra.min) continue;
          l.apart.emplace_back(of[a]->object, of[b]->object);
        }
      }
      // One warning per law, naming each pair apart with its ranges.
      if (!l.apart.empty()) {
        std::string pairs;
        for (std::size_t i = 0; i < l.apart.size(); ++i) {
          const ObjectEstimate* ea = nullptr;
          const ObjectEstimate* eb = nullptr;
          for (const ObjectEstimate* e : of) {
            if (e->object == l.apart[i].first) ea = e;
            if (e->object == l.apart[i].second) eb = e;
          }
          pairs += (i ? "; " : "") + l.apart[i].first + " (" + Fmt(ea->observed[g].min, 3) +
                   " to " + Fmt(ea->observed[g].max, 3) + ") and " + l.apart[i].second + " (" +
                   Fmt(eb->observed[g].min, 3) + " to " + Fmt(eb->observed[g].max, 3) + ")";
        }
        out->warnings.push_back(l.coefficient + " (" + l.law + " in " + l.group + "): the " +
                                l.group + " along the observed flights of " +
                                std::to_string(l.apart.size()) +
                                " pairs of objects do not overlap, so the equality of their "
                                "curves is an extrapolation of at least one of them beyond its "
                                "data: " +
                                pairs);
      }
      out->laws.push_back(std::move(l));
    }
  }
}

// Each object's fitted law and the shared one over the union range.
void LawCurves(const std::vector<FitResult>& fits, InvarianceResult* out) {
  for (const LawOverlap& l : out->laws) {
    const int k = l.coefficient == "cd" ? 0 : l.coefficient == "cl" ? 1 : 2;
    const std::vector<double> xs = Span(l.min, l.max, 41);
    for (std::size_t i = 0; i < out->objects.size(); ++i) {
      const std::string& name = out->objects[i].object;
      const auto laws = fits[i].coefficient_laws.find(name);
      if (out->objects[i].family != l.family || laws == fits[i].coefficient_laws.end()) continue;
      LawCurve c{name, name, l.coefficient, l.group, {}, {}, {}};
      SampleLaw(fits[i], name, laws->second, k, xs, &c);
      out->curves.push_back(std::move(c));
    }
    LawCurve c{"shared", l.family, l.coefficient, l.group, {}, {}, {}};
    SampleLaw(out->shared, l.family, out->shared.coefficient_laws.at(l.family), k, xs, &c);
    out->curves.push_back(std::move(c));
  }
}

}  // namespace

InvarianceResult TestInvariance(const std::vector<Observations>& given, const FitSettings& settings,
                                const LawCandidate* candidate) {
  InvarianceResult out;
  const std::vector<Observations> observations =
      candidate ? WithCandidate(given, *candidate) : given;
  if (candidate) {
    out.candidate = candidate->name;
    out.candidate_file = candidate->file;
  }
  const std::vector<std::string> objects = ObjectsInOrder(observations);
  if (objects.size() < 2) {
    throw InputError("invariance needs flights of at least two objects (found " +
                     std::to_string(objects.size()) + ")");
  }
  CheckLawShapes(observations);
  // Each object on its own.
  FitSettings separate = settings;
  separate.sharing = CoefficientSharing::kObject;
  std::vector<FitResult> fits;
  for (const std::string& name : objects) {
    const std::vector<Observations> subset = FlightsOf(observations, name);
    std::vector<std::string> fixed, notes;
    FitResult r = FitObjectAlone(name, subset, separate, &fixed, &notes);
    if (!r.converged) {
      throw WorkError("the fit of object '" + name + "' did not converge (" + r.termination + ")");
    }
    out.objects.push_back(EstimateOf(name, subset, r, fixed, notes));
    fits.push_back(std::move(r));
  }
  // All together with shared family coefficients.
  FitSettings shared = settings;
  shared.sharing = CoefficientSharing::kFamily;
  out.shared = FitObservations(observations, shared);
  if (!out.shared.converged) {
    throw WorkError("the shared fit did not converge (" + out.shared.termination + ")");
  }
  out.likelihood_ratio = LikelihoodRatio(out.objects, out.shared, objects);
  // The largest difference in the robust test's sigmas.
  WaldTest(&ObjectEstimate::covariance, &out.wald, &out, false);
  WaldTest(&ObjectEstimate::robust_covariance, &out.wald_robust, &out, true);
  if (!out.wald_robust.available) {
    EqualityTest again;  // only for the largest difference in formal sigmas
    WaldTest(&ObjectEstimate::covariance, &again, &out, true);
  }
  LawOverlaps(&out);
  LawCurves(fits, &out);
  out.verdict = Verdict(out);
  out.report = Report(out);
  return out;
}

}  // namespace aerofit
