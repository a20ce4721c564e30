#pragma once
// Plain arrays of a surface or volume mesh: what readers return, writers take, and what crosses into
// Python. SurfaceMesh::from_arrays / to_arrays convert to and from the simplicial complex.
#include <string>
#include <vector>

#include "gamer/types.h"

namespace gamer {

struct SurfaceArrays {
  std::vector<Vec3> vertices;
  std::vector<Triangle> faces;  // counter-clockwise seen from outside
  std::vector<int> markers;     // one per face, or empty for "all unmarked"
};

struct TetArrays {
  std::vector<Vec3> vertices;
  std::vector<Tetrahedron> cells;      // positive orientation: (b-a)x(c-a).(d-a) > 0
  std::vector<int> cell_markers;       // one per cell (region attribute), or empty
  std::vector<Triangle> faces;         // marked boundary and interface faces
  std::vector<int> face_markers;       // one per entry of faces
  std::vector<int> vertex_markers;     // one per vertex, or empty for "all kUnmarked" (see
                                       // boundary_vertex_markers in gamer/tetrahedralization/tetrahedralize.h)
};

}  // namespace gamer
