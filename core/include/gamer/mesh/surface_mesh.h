#pragma once
// SurfaceMesh: a 2-dimensional colored simplicial complex in R^3 (DESIGN.md §3). Vertices carry a
// position, faces an integer boundary marker; the stored vertex order of a face is its orientation
// (counter-clockwise seen from outside). The mesh-level record holds the domain settings that
// tetrahedralization reads.
#include <optional>
#include <type_traits>
#include <vector>

#include "gamer/mesh/mesh_arrays.h"
#include "gamer/mesh/simplicial_complex.h"

namespace gamer {

struct SurfaceVertex {
  Vec3 position = Vec3::Zero();
};
struct SurfaceFace {
  int marker = kUnmarked;
};

// How a closed surface takes part in tetrahedralization.
struct DomainSettings {
  int marker = 1;                       // region attribute of the tetrahedra inside
  bool is_hole = false;                 // the inside gets no tetrahedra
  std::optional<double> max_volume;     // volume constraint of the region's tetrahedra
  std::optional<Vec3> region_point;     // a point strictly inside; found automatically when absent
};

struct SurfaceColors {
  template <int K>
  using Data = std::conditional_t<K == 0, SurfaceVertex, std::conditional_t<K == 2, SurfaceFace, NoData>>;
  using Global = DomainSettings;
};

using SurfaceMesh = SimplicialComplex<2, SurfaceColors>;
extern template class SimplicialComplex<2, SurfaceColors>;

// Builds a mesh from arrays in linear time. Vertex i of the arrays becomes vertex handle i.
// Throws MeshError naming the vertex or face for: non-finite coordinates, an index out of range,
// a face repeating a vertex, a marker array of the wrong length. Faces with the vertex set of an
// earlier face are dropped; report (optional) says which.
SurfaceMesh surface_from_arrays(const SurfaceArrays& arrays, BuildReport* report = nullptr);

// Extracts arrays, renumbering live vertices consecutively in handle order. vertex_of_row, when
// given, receives the handle of every output vertex row.
SurfaceArrays to_arrays(const SurfaceMesh& mesh, std::vector<Index>* vertex_of_row = nullptr);

// Everything "Check Topology" shows. Edges are given by their two vertex handles.
struct TopologyReport {
  std::size_t vertices = 0, edges = 0, faces = 0;
  std::size_t components = 0;
  std::vector<std::array<Index, 2>> boundary_edges;      // in exactly one face
  std::vector<std::array<Index, 2>> nonmanifold_edges;   // in three or more faces
  std::vector<std::array<Index, 2>> inconsistent_edges;  // two faces that disagree on orientation
  std::vector<Index> nonmanifold_vertices;               // bow-ties and pinches
  std::vector<Index> isolated_vertices;                  // in no face
  bool orientable = true;
  long long euler_characteristic = 0;
  bool closed() const { return boundary_edges.empty(); }
  bool manifold() const { return nonmanifold_edges.empty() && nonmanifold_vertices.empty(); }
  bool consistently_oriented() const { return inconsistent_edges.empty(); }
};
TopologyReport topology(const SurfaceMesh& mesh);

}  // namespace gamer
