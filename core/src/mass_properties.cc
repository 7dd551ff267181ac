#include "aerofit/core/mass_properties.h"

namespace aerofit {

Eigen::Vector3d AreaCentroid(const ElementMesh& mesh) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double total = 0.0;
  for (std::size_t e = 0; e < mesh.size(); ++e) {
    sum += mesh.area[e] * Eigen::Vector3d(mesh.cx[e], mesh.cy[e], mesh.cz[e]);
    total += mesh.area[e];
  }
  return total > 0.0 ? Eigen::Vector3d(sum / total) : Eigen::Vector3d::Zero();
}

Eigen::Matrix3d InertiaFromMesh(const ElementMesh& mesh, double mass) {
  double total = 0.0;
  for (double a : mesh.area) total += a;
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  if (total <= 0.0) return I;
  for (std::size_t e = 0; e < mesh.size(); ++e) {
    const double m = mass * mesh.area[e] / total;
    const Eigen::Vector3d c(mesh.cx[e], mesh.cy[e], mesh.cz[e]);
    // Point mass: m (|c|^2 Id - c c^T).
    I += m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  }
  return I;
}

}  // namespace aerofit
