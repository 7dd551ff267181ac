#include "aerofit/fit/scene_fact_residual.h"

#include "aerofit/core/error.h"

namespace aerofit {

SceneFactResidual::SceneFactResidual(const CameraModel* base, const SceneFactObservation& fact,
                                     const double* start)
    : base_(base), fact_(fact) {
  const int n = fact.residual_count();
  double g[2];
  if (!Evaluate(*base, fact, fact.uv, start, g)) {
    throw InputError(fact.source +
                     ": a point's ray does not meet the flight plane y = 0 under the "
                     "camera's start (is it a point of the flight plane?)");
  }
  // dg/d(uv) by central differences, a tenth of a pixel.
  double var[2] = {0.0, 0.0};
  const double h = 0.1;
  for (int p = 0; p < 2; ++p) {
    for (int c = 0; c < 2; ++c) {
      Eigen::Vector2d plus[2] = {fact.uv[0], fact.uv[1]}, minus[2] = {fact.uv[0], fact.uv[1]};
      plus[p][c] += h;
      minus[p][c] -= h;
      double gp[2], gm[2];
      if (!Evaluate(*base, fact, plus, start, gp) || !Evaluate(*base, fact, minus, start, gm)) {
        throw InputError(fact.source + ": a point lies on the flight plane's horizon");
      }
      for (int i = 0; i < n; ++i) {
        const double d = (gp[i] - gm[i]) / (2.0 * h);
        var[i] += d * d * fact.sigma_px * fact.sigma_px;
      }
    }
  }
  for (int i = 0; i < n; ++i) {
    if (fact.kind == SceneFactKind::kPlanePoints) {
      var[i] += fact.sigma_distance * fact.sigma_distance;
    }
    if (!(var[i] > 0.0) || !std::isfinite(var[i])) {
      throw InputError(fact.source + ": the two pixels say nothing about the camera (on one ray?)");
    }
    sigma_[i] = std::sqrt(var[i]);
  }
}

ceres::CostFunction* SceneFactResidual::Create(const CameraModel* base,
                                               const SceneFactObservation& fact,
                                               const double* start,
                                               Differentiation differentiation) {
  return MakeCostFunction<SceneFactResidual, kCameraBlockSize>(
      new SceneFactResidual(base, fact, start), fact.residual_count(), differentiation);
}

}  // namespace aerofit
