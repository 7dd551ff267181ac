// aerofit static SCENARIO.json [--aoa -10:30:1] [--speed V] [--spin W] [--out static.json]
//                [--csv F] [--plot F.png] [--compare TABLE.json ...]
//
// The element model in a virtual wind tunnel (core/wind_tunnel.h): the
// scenario's body and coefficients held at each angle of attack, speed and
// spin, reduced to classical coefficients, beside published tables.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "aerofit/core/atomic_file.h"
#include "aerofit/core/published_table.h"
#include "aerofit/core/scenario.h"
#include "aerofit/core/wind_tunnel.h"
#include "command.h"
#include "support/plot.h"
#include "support/static_compare.h"
#include "support/static_groups.h"
#include "support/static_plot.h"
#include "support/static_report.h"
#include "support/static_sweep.h"

namespace aerofit::cli {
namespace {

struct StaticOptions {
  std::string scenario;
  std::string aoa, speed, spin;  // empty: the defaults of the help text
  std::string out = "-";
  std::string csv, plot;
  std::vector<std::string> compare;
};

int RunStatic(const StaticOptions& o) {
  const Scenario scenario = LoadScenario(o.scenario);
  std::vector<PublishedTable> tables;
  for (const std::string& f : o.compare) tables.push_back(LoadPublishedTable(f));
  const StaticGrid grid = ParseStaticGrid(o.aoa, o.speed, o.spin, scenario);
  const TunnelAir air = ScenarioTunnelAir(scenario);
  const TunnelSpin spin_axis = DefaultTunnelSpin(scenario.body);
  const std::vector<StaticPoint> points =
      HoldAtGrid(scenario.Model(), grid, spin_axis, air.viscosity);

  const SweepAxis axis = SweptAxis(grid);
  const std::vector<StaticGroup> groups = GroupAlongAxis(points, axis);
  const StaticComparisons comparisons = CompareWithTables(tables, o.compare, groups, axis);

  const std::string json =
      StaticResultJson(o.scenario, scenario, air, spin_axis, points, comparisons.json).dump(2) +
      "\n";
  const std::string csv = o.csv.empty() ? "" : StaticCsv(points);
  if (!o.plot.empty()) {
    const bool spinning =
        std::any_of(grid.spins.begin(), grid.spins.end(), [](double w) { return w != 0; });
    WritePlot(o.plot, scenario.name + " in the wind tunnel",
              StaticPanels(points, groups, axis, tables, spinning), 1000, 360);
  }
  if (!o.csv.empty()) WriteFileAtomically(o.csv, csv);
  WriteFileAtomically(o.out, json);
  PrintStaticSummary(stderr, scenario, grid, air, spin_axis, points, comparisons.summary_lines);
  return 0;
}

const bool static_registered = RegisterCommand(
    {"static", [](CLI::App* sub) -> std::function<int()> {
       auto o = std::make_shared<StaticOptions>();
       sub->footer(
           "Angles, speeds and spins are lists and ranges: -10:30:1, 0,5,10, 2:8:2,20.\n"
           "Defaults: --aoa -10:30:1 for a disc, 0 for a ball; --speed the scenario's launch "
           "speed;\n--spin 0 (a disc spins about its axis, a ball gets backspin).\n"
           "Examples:\n"
           "  aerofit static datasets/paper/F1.json --aoa -10:30:1 --out F1_static.json "
           "--csv F1_static.csv --plot F1_static.png --compare "
           "datasets/published/potts_crowther_2002_disc_CL.json "
           "datasets/published/potts_crowther_2002_disc_CD.json "
           "datasets/published/potts_crowther_2002_disc_CM.json "
           "datasets/published/hummel_2003_frisbee_linear.json\n"
           "  aerofit static datasets/paper/F1.json --aoa 0,10 --spin 108 --out F1_spin.json\n"
           "  aerofit static datasets/paper/T2.json --speed 1:25:1 --out T2_static.json "
           "--plot T2_static.png --compare datasets/published/roos_willmarth_1971_sphere_CD.json "
           "datasets/published/cross_lindsey_2013_tennis_CD.json");
       sub->add_option("scenario", o->scenario,
                       "Scenario file (aerofit.scenario/1): body, "
                       "coefficients, air")
           ->required();
       sub->add_option("--aoa", o->aoa, "Angles of attack [deg]: a list and ranges A:B:STEP");
       sub->add_option("--speed", o->speed, "Air speeds [m/s]: a list and ranges");
       sub->add_option("--spin", o->spin, "Spin rates [rad/s]: a list and ranges");
       sub->add_option("--out", o->out, "Result JSON, aerofit.static/1 (- for stdout)");
       sub->add_option("--csv", o->csv, "CSV: one row per point, totals and each term's share");
       sub->add_option("--plot", o->plot,
                       "PNG of CL, CD, CM (and CY, CR with spin) with the tables");
       sub->add_option("--compare", o->compare,
                       "Published tables (aerofit.table/1) to compare and draw")
           ->expected(1, -1);
       return [o] { return RunStatic(*o); };
     }});

}  // namespace
}  // namespace aerofit::cli
