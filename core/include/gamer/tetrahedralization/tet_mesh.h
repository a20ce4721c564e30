#pragma once
// TetMesh: a 3-dimensional colored simplicial complex in R^3, the same template and API as
// SurfaceMesh. Vertices carry a position and a marker, triangles a boundary/interface marker,
// tetrahedra a region marker; the stored order of a tetrahedron has positive volume.
#include <type_traits>
#include <vector>

#include "gamer/mesh/mesh_arrays.h"
#include "gamer/mesh/simplicial_complex.h"

namespace gamer {

struct TetVertex {
  Vec3 position = Vec3::Zero();
  int marker = kUnmarked;
};
struct TetFace {
  int marker = kUnmarked;
};
struct TetCell {
  int marker = kUnmarked;
};

struct TetColors {
  template <int K>
  using Data = std::conditional_t<
      K == 0, TetVertex,
      std::conditional_t<K == 2, TetFace, std::conditional_t<K == 3, TetCell, NoData>>>;
  using Global = NoData;
};

using TetMesh = SimplicialComplex<3, TetColors>;
extern template class SimplicialComplex<3, TetColors>;

// Builds a tetrahedral mesh from arrays in linear time; arrays.faces/face_markers mark triangles of
// the complex (a listed face that is not a triangle of a cell is an error naming it), arrays.vertex_markers
// (if not empty) are the vertex markers.
TetMesh tet_from_arrays(const TetArrays& arrays, BuildReport* report = nullptr);

// Extracts arrays; faces lists every triangle with a marker other than kUnmarked; vertex_markers has one
// marker per vertex.
TetArrays to_arrays(const TetMesh& mesh);

// Signed volume of the tetrahedron as stored (positive for the orientation convention).
double signed_volume(const TetMesh& mesh, CellId c);

}  // namespace gamer
