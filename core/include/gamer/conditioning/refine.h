#pragma once
// Refinement by midpoint subdivision: each refined face is split 1 -> 4 at its edge midpoints
// (as GAMer's refineMesh), every child keeps its parent's marker (including the centre child,
// which the original reset), and orientation is kept.
// With a mask only the faces whose three vertices are selected are split 1 -> 4; their neighbours
// are split just enough to stay conforming (red-green closure): a face with one split edge into 2,
// with two into 3 (the quad left over is cut along the diagonal with the larger minimum angle), with
// three into 4. New midpoint vertices sit exactly halfway (no projection).
// Existing vertex handles are kept; face handles of refined faces are not.
#include <cstddef>
#include <vector>

#include "gamer/mesh/surface_mesh.h"

namespace gamer {

struct RefineStats {
  std::size_t vertices_before = 0, vertices_after = 0;
  std::size_t faces_before = 0, faces_after = 0;
  std::size_t faces_split = 0;   // faces replaced by 4 children
  std::size_t faces_closed = 0;  // neighbours split into 2 or 3 to stay conforming
};

// mask (optional): indexed by vertex handle (size >= capacity<0>()); true = selected.
// nullptr refines every face. Throws MeshError for a mask of the wrong size (mesh unchanged).
RefineStats refine(SurfaceMesh& mesh, const std::vector<bool>* mask = nullptr);

}  // namespace gamer
