#include "aerofit/core/element_mesh.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "aerofit/core/error.h"

namespace aerofit {

const char* FamilyName(ElementFamily family) {
  switch (family) {
    case ElementFamily::kPrism:
      return "prism";
    case ElementFamily::kLumped:
      return "lumped";
    case ElementFamily::kSurface:
      break;
  }
  return "surface";
}

void ElementMesh::Add(const Eigen::Vector3d& centroid, double element_area,
                      const Eigen::Vector3d& normal, bool is_boundary) {
  cx.push_back(centroid.x());
  cy.push_back(centroid.y());
  cz.push_back(centroid.z());
  area.push_back(element_area);
  nx.push_back(normal.x());
  ny.push_back(normal.y());
  nz.push_back(normal.z());
  boundary.push_back(is_boundary ? 1 : 0);
  const double c2 =
      centroid.x() * centroid.x() + centroid.y() * centroid.y() + centroid.z() * centroid.z();
  area_centroid2.push_back(element_area * c2);
  max_area = std::max(max_area, element_area);
  max_centroid2 = std::max(max_centroid2, c2);
}

void ElementMesh::FinishGeometry() {
  total_area = 0.0;
  magnus_radius = 0.0;
  max_area = 0.0;
  max_centroid2 = 0.0;
  area_centroid2.resize(size());
  for (std::size_t e = 0; e < size(); ++e) {
    total_area += area[e];
    const double c2 = cx[e] * cx[e] + cy[e] * cy[e] + cz[e] * cz[e];
    magnus_radius = std::max(magnus_radius, std::sqrt(c2));
    area_centroid2[e] = area[e] * c2;
    max_area = std::max(max_area, area[e]);
    max_centroid2 = std::max(max_centroid2, c2);
  }
}

double ElementMesh::ProjectedArea(const Eigen::Vector3d& direction) const {
  const double n = direction.norm();
  if (n == 0.0) return 0.0;
  if (family == ElementFamily::kPrism) {
    // A thin disc: its planform seen at an angle.
    return planform_area * std::abs(direction.z()) / n;
  }
  const Eigen::Vector3d d = direction / n;
  double sum = 0.0;
  for (std::size_t e = 0; e < size(); ++e) {
    sum += area[e] * std::abs(nx[e] * d.x() + ny[e] * d.y() + nz[e] * d.z());
  }
  return 0.5 * sum;
}

ElementMesh MakeDiscMesh(double radius, double thickness, int rings, int sectors) {
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    throw InputError("disc radius must be a positive finite number");
  }
  if (!(thickness > 0.0) || !std::isfinite(thickness)) {
    throw InputError("disc thickness must be a positive finite number");
  }
  if (rings < 1 || sectors < 3) {
    throw InputError("a disc needs at least 1 ring and 3 sectors");
  }
  ElementMesh mesh;
  mesh.family = ElementFamily::kPrism;
  const double dR = radius / rings;
  const double dth = 2.0 * std::numbers::pi / sectors;
  const double sinc = std::sin(dth / 2.0) / (dth / 2.0);
  for (int i = 0; i < rings; ++i) {
    const double ri = i * dR, ro = (i + 1) * dR;
    const double A = dth * (ro * ro - ri * ri) / 2.0;
    const double rc = (2.0 / 3.0) * (ro * ro * ro - ri * ri * ri) / (ro * ro - ri * ri) * sinc;
    for (int j = 0; j < sectors; ++j) {
      const double th = (j + 0.5) * dth;
      mesh.Add(Eigen::Vector3d(rc * std::cos(th), rc * std::sin(th), 0.0), A,
               Eigen::Vector3d::UnitZ(), i == rings - 1);
    }
  }
  mesh.FinishGeometry();
  mesh.magnus_area = 2.0 * std::numbers::pi * radius * thickness;
  mesh.planform_area = std::numbers::pi * radius * radius;
  return mesh;
}

ElementMesh MakeSphereMesh(double radius, int n_lat, int n_lon) {
  return MakeSuperellipsoidMesh(radius, radius, radius, 1.0, 1.0, n_lat, n_lon);
}

}  // namespace aerofit
