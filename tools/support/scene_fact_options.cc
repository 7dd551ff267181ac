#include "support/scene_fact_options.h"

#include <cmath>
#include <sstream>

#include "aerofit/core/error.h"
#include "support/sweep.h"

namespace aerofit::cli {

void AddSceneFactOptions(CLI::App* sub, SceneFactOptions* o) {
  sub->add_option("--vertical", o->vertical,
                  "U1,V1,U2,V2: two pixels on the image of a vertical line (a post, a wall "
                  "edge): the camera's roll")
      ->allow_extra_args(false);
  sub->add_option("--horizon", o->horizon,
                  "U1,V1,U2,V2: two pixels on the horizon (eye level): pitch and roll")
      ->allow_extra_args(false);
  sub->add_option("--plane-points", o->plane_points,
                  "U1,V1,U2,V2,METRES: two pixels of the flight plane a known distance apart")
      ->allow_extra_args(false);
  sub->add_option("--click-sigma", o->click_sigma,
                  "How well each clicked pixel is placed [px] (1)");
}

namespace {

std::vector<double> Numbers(const std::string& option, const std::string& text, std::size_t count,
                            const char* shape) {
  std::vector<double> v;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) v.push_back(ParseNumber(item, option, text));
  if (v.size() != count) throw InputError(option + " " + text + ": expected " + shape);
  return v;
}

SceneFactObservation Fact(SceneFactKind kind, const std::string& option, const std::string& text,
                          double click_sigma) {
  const bool plane = kind == SceneFactKind::kPlanePoints;
  const std::vector<double> v =
      Numbers(option, text, plane ? 5 : 4, plane ? "U1,V1,U2,V2,METRES" : "U1,V1,U2,V2");
  SceneFactObservation f;
  f.kind = kind;
  f.camera = 0;
  f.uv[0] = Eigen::Vector2d(v[0], v[1]);
  f.uv[1] = Eigen::Vector2d(v[2], v[3]);
  if ((f.uv[0] - f.uv[1]).norm() < 1.0) {
    throw InputError(option + " " + text + ": the two pixels must be at least a pixel apart");
  }
  f.sigma_px = click_sigma;
  if (plane) {
    if (!(v[4] > 0)) throw InputError(option + " " + text + ": the distance must be positive");
    f.distance = v[4];
  }
  f.key = option.substr(2) + " " + text;
  f.source = option + " " + text;
  return f;
}

}  // namespace

std::vector<SceneFactObservation> ParseSceneFacts(const SceneFactOptions& o) {
  if (!(o.click_sigma > 0) || !std::isfinite(o.click_sigma)) {
    throw InputError("--click-sigma: must be positive (pixels)");
  }
  std::vector<SceneFactObservation> facts;
  for (const std::string& t : o.vertical) {
    facts.push_back(Fact(SceneFactKind::kVerticalLine, "--vertical", t, o.click_sigma));
  }
  for (const std::string& t : o.horizon) {
    facts.push_back(Fact(SceneFactKind::kHorizon, "--horizon", t, o.click_sigma));
  }
  for (const std::string& t : o.plane_points) {
    facts.push_back(Fact(SceneFactKind::kPlanePoints, "--plane-points", t, o.click_sigma));
  }
  return facts;
}

}  // namespace aerofit::cli
