// The element mesh of a body (MODEL.md section 3): every element's body-frame
// centroid c_e (relative to the centre of mass), area A_e and outward vector
// area, in a structure of arrays so that the wrench loop vectorises.
//
// Two families: `surface` patches (balls, triangle meshes) feel drag only;
// `prism` cells (the frisbee) feel drag and lift. A mesh holds one family.
#ifndef AEROFIT_CORE_ELEMENT_MESH_H_
#define AEROFIT_CORE_ELEMENT_MESH_H_

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace aerofit {

// kLumped: a body with no elements, whose whole wrench is one lumped model
// (lumped_disc.h); its coefficients form a family of their own.
enum class ElementFamily { kSurface, kPrism, kLumped };

const char* FamilyName(ElementFamily family);  // "surface", "prism" or "lumped"

struct ElementMesh {
  ElementFamily family = ElementFamily::kSurface;
  // Body-frame centroids relative to the CoM [m].
  std::vector<double> cx, cy, cz;
  // Areas [m^2], all > 0.
  std::vector<double> area;
  // Outward unit normals (surface: the patch's mean normal; prism: the disc
  // axis +z_B). Used for projected areas, not by the force law.
  std::vector<double> nx, ny, nz;
  // 1 for the outer ring of a disc (MODEL.md 3.2), 0 otherwise.
  std::vector<std::uint8_t> boundary;

  // Magnus reference area A_M: 2 pi R t for a disc, the whole surface for a
  // surface body (MODEL.md section 4).
  double magnus_area = 0.0;
  // r_M = max |c_e|, the body's largest centroid radius.
  double magnus_radius = 0.0;
  double total_area = 0.0;
  // Reference area for classical coefficients of a disc (its planform pi R^2,
  // prism cells or lumped);
  // 0 for surface bodies, whose reference is the projected area along V.
  double planform_area = 0.0;
  // Bounds the double element loop uses to skip the lift band's width for
  // cells far from the flip line (element_loops.cc): A_e |c_e|^2 of each
  // element, the largest area and the largest |c_e|^2. Add keeps them;
  // FinishGeometry recomputes them, and must be called after the arrays are
  // edited in place.
  std::vector<double> area_centroid2;
  double max_area = 0.0;
  double max_centroid2 = 0.0;

  std::size_t size() const { return area.size(); }

  // Appends one element.
  void Add(const Eigen::Vector3d& centroid, double element_area, const Eigen::Vector3d& normal,
           bool is_boundary = false);
  // Recomputes total_area, magnus_radius and the loop's bounds
  // (area_centroid2, max_area, max_centroid2) from the elements.
  void FinishGeometry();
  // The area of the body's shadow on a plane normal to `direction`:
  // 1/2 sum_e A_e |n_e . d| for a closed surface (MODEL.md section 9).
  double ProjectedArea(const Eigen::Vector3d& direction) const;
};

// Prism cells of a disc of radius R and mean thickness t: n_r rings of equal
// width and n_th sectors (MODEL.md 3.2). A_M = 2 pi R t.
ElementMesh MakeDiscMesh(double radius, double thickness, int rings, int sectors);

// Surface patches of the superellipsoid of MODEL.md 3.1 (polar axis x_B),
// n_lat latitude bands by n_lon longitude sectors, with exact patch areas and
// area-weighted centroids by quadrature that copes with the |u|^(e-1)
// singularities of exponents other than 1.
ElementMesh MakeSuperellipsoidMesh(double a, double b, double c, double e1, double e2, int n_lat,
                                   int n_lon);

ElementMesh MakeSphereMesh(double radius, int n_lat, int n_lon);

// One surface element per triangle of a closed, consistently oriented mesh.
// The mesh is moved so that its area-weighted centroid (the CoM of a uniform
// shell) is the body origin. Throws InputError (naming `source`) when a face
// index is out of range, a triangle is degenerate, an edge is not shared by
// exactly two faces with opposite orientation, or the signed volume is not
// positive (faces pointing inwards).
ElementMesh MakeTriangleMesh(const std::vector<Eigen::Vector3d>& vertices,
                             const std::vector<std::array<int, 3>>& faces,
                             const std::string& source);

// A triangle soup read from an OBJ, an ASCII STL or a binary STL file.
struct TriangleSoup {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;
};
// Reads a mesh file (by content: "solid" + "facet" is ASCII STL, a size of
// 84 + 50 n bytes is binary STL, otherwise OBJ). Polygons in OBJ are
// fan-triangulated; STL vertices are welded by exact coordinates. Throws
// InputError naming the file and line.
TriangleSoup ReadMeshFile(const std::string& path);

}  // namespace aerofit

#endif  // AEROFIT_CORE_ELEMENT_MESH_H_
