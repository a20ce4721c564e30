#pragma once
// Whole-mesh operations: affine transforms, centring, outward orientation, splitting into
// connected components (GAMer 2's translate / scale / centeralize / getCenterRadius / splitSurfaces,
// plus a general 4x4 matrix, and with the original's defects fixed: a mirroring transform keeps the
// winding outward, splitting returns the largest component first).
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "gamer/mesh/surface_mesh.h"

namespace gamer {

// Moves every vertex by `offset`.
void translate(SurfaceMesh& mesh, const Vec3& offset);

// Scales about `center` by per-axis factors. A negative product of the factors mirrors the mesh;
// every face is then flipped so the winding stays outward. Throws MeshError for a zero or non-finite
// factor (before changing anything).
void scale(SurfaceMesh& mesh, const Vec3& factors, const Vec3& center = Vec3::Zero());
void scale(SurfaceMesh& mesh, double factor, const Vec3& center = Vec3::Zero());

// x -> M [x; 1] with M a 4x4 matrix acting on column vectors (homogeneous coordinates: the last
// row may be projective, the result is divided by w). A linear part with negative determinant
// flips every face, as in scale(). Throws MeshError, before changing anything, for non-finite
// entries, a singular linear part (|det| < 1e-12 * scale^3), or w <= 0 at some vertex (naming it).
void transform(SurfaceMesh& mesh, const Eigen::Matrix4d& matrix);

// Centre (mean of the vertex positions, as GAMer's getCenterRadius) and radius (largest distance
// of a vertex from it). {0, 0} for a mesh without vertices.
struct CenterRadius {
  Vec3 center = Vec3::Zero();
  double radius = 0;
};
CenterRadius center_radius(const SurfaceMesh& mesh);

// Translates the vertex centroid to the origin; returns the offset applied.
Vec3 centre(SurfaceMesh& mesh);

// Consistent winding for every orientable component (connected through edges with two faces),
// then every closed component with negative signed volume is flipped, so closed surfaces enclose a
// positive volume (outward normals). Open components keep the winding of their first face;
// non-orientable ones are left as they are and counted.
struct OrientStats {
  std::size_t components = 0;             // connected through edges with exactly two faces
  std::size_t closed_components = 0;      // of those, without boundary or non-manifold edge
  std::size_t non_orientable_components = 0;
  std::size_t faces_flipped = 0;          // by the consistency pass and the volume pass together
  std::size_t components_turned = 0;      // closed components flipped for positive volume
};
OrientStats orient_outward(SurfaceMesh& mesh);

// Connected components (faces sharing a vertex) as separate meshes, largest (most faces) first,
// ties in order of the first face. Each piece has its vertices renumbered in handle order, keeps
// markers, face orientation and the domain settings. Isolated vertices are dropped.
// vertex_handles (optional) receives, per piece, the source handle of each of its vertices.
std::vector<SurfaceMesh> split_components(const SurfaceMesh& mesh,
                                          std::vector<std::vector<Index>>* vertex_handles = nullptr);

}  // namespace gamer
