// The scene facts of `video` and `calibrate --track` given on the command
// line: --vertical U1,V1,U2,V2, --horizon U1,V1,U2,V2 and
// --plane-points U1,V1,U2,V2,METRES (each repeatable), every click to
// --click-sigma pixels (docs/FORMATS.md `scene_facts` has their meaning).
#ifndef AEROFIT_TOOLS_SUPPORT_SCENE_FACT_OPTIONS_H_
#define AEROFIT_TOOLS_SUPPORT_SCENE_FACT_OPTIONS_H_

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "aerofit/fit/observations.h"

namespace aerofit::cli {

struct SceneFactOptions {
  std::vector<std::string> vertical, horizon, plane_points;
  double click_sigma = 1.0;
};

// Adds the four options to a subcommand.
void AddSceneFactOptions(CLI::App* sub, SceneFactOptions* o);

// The facts, for camera 0. Throws InputError naming the option and its value
// (not four or five numbers, two pixels less than a pixel apart, a distance or
// a sigma not positive).
std::vector<SceneFactObservation> ParseSceneFacts(const SceneFactOptions& o);

}  // namespace aerofit::cli

#endif  // AEROFIT_TOOLS_SUPPORT_SCENE_FACT_OPTIONS_H_
