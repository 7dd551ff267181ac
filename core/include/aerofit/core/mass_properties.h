// Mass properties of a body from its element mesh (MODEL.md section 5).
#ifndef AEROFIT_CORE_MASS_PROPERTIES_H_
#define AEROFIT_CORE_MASS_PROPERTIES_H_

#include <Eigen/Core>

#include "aerofit/core/element_mesh.h"

namespace aerofit {

// Inertia tensor about the CoM in the body frame, the mass spread over the
// element centroids in proportion to area (a thin uniform shell for a surface
// body, a uniform lamina for a disc).
Eigen::Matrix3d InertiaFromMesh(const ElementMesh& mesh, double mass);

// Area-weighted centroid of the elements (zero for a mesh centred on its CoM).
Eigen::Vector3d AreaCentroid(const ElementMesh& mesh);

}  // namespace aerofit

#endif  // AEROFIT_CORE_MASS_PROPERTIES_H_
