// aerofit simulate SCENARIO.json [--out flight.json] [--csv FILE] [--plot FILE.png]
#include <cstdio>
#include <iostream>

#include "aerofit/core/atomic_file.h"
#include "aerofit/core/scenario.h"
#include "command.h"
#include "support/flight_tables.h"
#include "support/plot.h"

namespace aerofit::cli {
namespace {

struct SimulateOptions {
  std::string scenario;
  std::string out = "-";
  std::string csv;
  std::string plot;
};

int RunSimulate(const SimulateOptions& o) {
  const Scenario scenario = LoadScenario(o.scenario);
  const FlightResult<double> flight = RunScenario(scenario);
  const std::string json = FlightResultJson(scenario, flight).dump(2) + "\n";
  // Compute every output before writing any, so that a failure leaves none.
  std::string csv;
  FlightResult<double> dense;
  if (!o.csv.empty() || !o.plot.empty()) dense = DenseFlight(scenario);
  if (!o.csv.empty()) csv = FlightCsv(scenario, dense);
  if (!o.plot.empty()) {
    Panel side = SideViewPanel(), top = TopViewPanel();
    AddFlightCurves(dense, scenario.name, kBlue, false, &side, &top);
    WritePlot(o.plot, scenario.name, {side, top});
  }
  if (!o.csv.empty()) WriteFileAtomically(o.csv, csv);
  WriteFileAtomically(o.out, json);
  const FlightSample<double>& e = flight.end.state;
  std::fprintf(stderr,
               "%s: %s; %s at t = %.4f s, x = %.4f m, y = %.4f m, "
               "z = %.4f m%s (%d steps)\n",
               scenario.name.c_str(), DescribeAerodynamics(scenario.body).c_str(),
               EndKindName(flight.end.kind), e.t, e.p_W[0], e.p_W[1], e.p_W[2],
               flight.end.kind == EndKind::kPlaneX && !flight.end.reached
                   ? " (plane not reached: ground first)"
                   : "",
               flight.stats.steps);
  for (const std::string& n : scenario.notes) {
    std::fprintf(stderr, "  note: %s\n", n.c_str());
  }
  return 0;
}

const bool simulate_registered = RegisterCommand(
    {"simulate", [](CLI::App* sub) -> std::function<int()> {
       auto o = std::make_shared<SimulateOptions>();
       sub->footer(
           "Example:\n  aerofit simulate datasets/paper/F1.json --out F1.json "
           "--csv F1.csv --plot F1.png");
       sub->add_option("scenario", o->scenario, "Scenario file (aerofit.scenario/1)")->required();
       sub->add_option("--out", o->out, "Flight result JSON (- for stdout)");
       sub->add_option("--csv", o->csv, "CSV of samples with the wrench split by term");
       sub->add_option("--plot", o->plot, "PNG with side (x-z) and top (x-y) views");
       return [o] { return RunSimulate(*o); };
     }});

}  // namespace
}  // namespace aerofit::cli
