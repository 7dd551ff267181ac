// SceneFactResidual: a fact a user clicked in a frame (observations.h,
// SceneFactObservation) as residuals on that camera's block
// (camera_parameters.h). Each is a geometric quantity g of the two clicked
// pixels under the camera, zero when the camera agrees with the fact:
//   vertical line  g = n . up_C with n the unit normal of the plane through
//                  the camera centre and the two pixels' rays: the world's
//                  vertical lies in that plane
//   horizon        g_i = r_i . up_C for each pixel's unit ray r_i: the ray
//                  is level (one residual per point)
//   plane points   g = |X_1 - X_2| - distance with X_i where the ray meets
//                  the flight plane y_W = 0
// divided by its sigma: the clicks' sigma_px carried through g to first
// order at the camera the fit starts from (central differences in the four
// pixel coordinates), and for plane points the distance's own sigma added
// in quadrature. Fixing the sigma at the start keeps each residual a plain
// weighted one; it changes by the camera's change over the fit, a few per
// cent.
// Parameter block: the camera block (kCameraBlockSize).
#ifndef AEROFIT_FIT_SCENE_FACT_RESIDUAL_H_
#define AEROFIT_FIT_SCENE_FACT_RESIDUAL_H_

#include <ceres/ceres.h>

#include <cmath>

#include "aerofit/camera/camera_parameters.h"
#include "aerofit/fit/differentiation.h"
#include "aerofit/fit/observations.h"

namespace aerofit {

class SceneFactResidual {
 public:
  // `base` must outlive the residual; `start` is the camera block the fit
  // starts from (for the sigmas). Throws InputError naming the fact's key
  // when the fact has no geometry under that camera (a plane point whose
  // ray misses the flight plane, or two pixels on one ray).
  SceneFactResidual(const CameraModel* base, const SceneFactObservation& fact, const double* start);

  // The raw quantities g (above) without the sigma; false when a ray misses
  // the plane.
  template <typename T>
  static bool Evaluate(const CameraModel& base, const SceneFactObservation& fact,
                       const Eigen::Vector2d uv[2], const T* camera, T* g) {
    using std::sqrt;
    const Vec3<T> r0 = PixelRay(base, camera, uv[0]), r1 = PixelRay(base, camera, uv[1]);
    switch (fact.kind) {
      case SceneFactKind::kVerticalLine: {
        const Vec3<T> n = r0.cross(r1);
        g[0] = n.dot(CameraFrameUp(camera)) / sqrt(n.squaredNorm());
        return true;
      }
      case SceneFactKind::kHorizon: {
        const Vec3<T> up = CameraFrameUp(camera);
        g[0] = r0.dot(up) / sqrt(r0.squaredNorm());
        g[1] = r1.dot(up) / sqrt(r1.squaredNorm());
        return true;
      }
      case SceneFactKind::kPlanePoints: {
        // The rays in W from the centre (x, -distance, height) to y_W = 0.
        const Mat3<T> R_CW = CameraRotation(camera[kYaw], camera[kCameraPitch], camera[kRoll]);
        const Vec3<T> c(camera[kCameraX], -camera[kDistance], camera[kCameraHeight]);
        Vec3<T> X[2];
        const Vec3<T> rays[2] = {r0, r1};
        for (int i = 0; i < 2; ++i) {
          const Vec3<T> d = R_CW.transpose() * rays[i];
          const T s = camera[kDistance] / d[1];
          if (!(ValueOf(s) > 0.0)) return false;
          X[i] = c + s * d;
        }
        g[0] = sqrt((X[0] - X[1]).squaredNorm()) - T(fact.distance);
        return true;
      }
    }
    return false;
  }

  template <typename T>
  bool operator()(const T* camera, T* residual) const {
    if (!Evaluate(*base_, fact_, fact_.uv, camera, residual)) return false;
    for (int i = 0; i < fact_.residual_count(); ++i) residual[i] /= T(sigma_[i]);
    return true;
  }

  // Each residual's sigma in g's units.
  const double* sigma() const { return sigma_; }

  static ceres::CostFunction* Create(const CameraModel* base, const SceneFactObservation& fact,
                                     const double* start,
                                     Differentiation differentiation = Differentiation::kAutomatic);

 private:
  const CameraModel* base_;
  SceneFactObservation fact_;
  double sigma_[2] = {1.0, 1.0};
};

}  // namespace aerofit

#endif  // AEROFIT_FIT_SCENE_FACT_RESIDUAL_H_
