#pragma once
// Quality edge flips of a SurfaceMesh: replacing the diagonal (a, b) of the quad formed by the two
// faces of an interior edge with the other diagonal (p, n).
//
// The pass follows GAMer's smoothing loop (Yu, Holst, Cheng, McCammon, "Feature-preserving adaptive
// mesh generation for molecular shape modeling and simulation", J. Mol. Graph. Model. 26, 2008;
// GAMer 2, Lee et al., Biophys. J. 2020): a non-interfering set of flips that raise the minimum angle
// and balance the valence, with the defects of the original removed (the ridge test compares
// degrees with degrees; markers are never mixed).
//
// A flip of edge e = (a, b) with faces (a, b, p) and (b, a, n) is allowed only when
//   * e has exactly two faces, consistently oriented, with the same marker (a marker interface is
//     never crossed, so every marker region keeps its faces and stays one region);
//   * none of a, b, p, n is a non-manifold vertex, and all four are selected by the mask;
//   * the edge (p, n) does not exist yet (no duplicate or non-manifold edge is created);
//   * neither new face is degenerate or folded (each new normal points the way of the old faces),
//     and the total area does not grow by more than `max_area_growth` (no knife faces on ridges);
//   * with preserve_ridges, the dihedral angle of e (angle between its face normals) is at most
//     ridge_angle degrees;
//   * no interior vertex is left with valence 3 (a boundary vertex keeps at least 2).
// Among the allowed flips the ones with positive score are candidates:
//   score = (min angle after - min angle before, degrees) - valence_weight * (valence excess change),
// where the valence excess is the sum over a, b, p, n of (valence - target)^2, target 6 inside
// and 4 on a boundary. A rescue flip, one that raises a local minimum angle below keep_min_angle,
// is scored by the angle gain alone (valence balance must not keep a sliver). A flip that lowers
// the local minimum angle must keep it at or above keep_min_angle, so neither a valence flip nor
// the reverse of a rescue flip is undone by a later one.
// Candidates are taken by decreasing score (ties by edge handle), skipping any whose quad shares a
// vertex with a quad already taken: the taken flips are independent, so their order does not
// matter, and the result is the same for any number of threads.
#include <cstddef>
#include <vector>

#include "gamer/mesh/surface_mesh.h"

namespace gamer {

struct EdgeFlipOptions {
  bool preserve_ridges = false;    // never flip an edge whose dihedral angle exceeds ridge_angle
  double ridge_angle = 60.0;       // degrees between the two face normals (0 = flat), in (0, 180)
  double valence_weight = 2.5;     // degrees of minimum angle worth one unit of valence excess (>= 0)
  double keep_min_angle = 20.0;    // degrees: a flip may lower the local minimum angle only down to this
  double max_area_growth = 1e-3;   // relative growth of the quad's area a flip may cause (>= 0)
};

struct EdgeFlipStats {
  std::size_t edges_considered = 0;  // edges that met every topological condition
  std::size_t candidates = 0;        // edges with a positive score
  std::size_t flipped = 0;           // flips performed (an independent subset of the candidates)
  std::size_t rejected_ridge = 0;    // edges skipped because of preserve_ridges
  std::size_t rejected_intersection = 0;  // flips refused by smooth_surface's intersection guard
  std::size_t cap_flips = 0;         // of the flips, cap flips (smooth_surface's cap_flips; see smooth.h)
};

// Throws MeshError naming the first invalid field (what flip_edges checks first).
void check_options(const EdgeFlipOptions& options);

// One pass of independent quality flips over the whole mesh.
// mask (optional): indexed by vertex handle (size >= mesh.capacity<0>()); true = selected. A flip
// needs all four quad vertices selected. nullptr = everything selected.
// Throws MeshError for invalid options or a mask of the wrong size (the mesh is then unchanged).
EdgeFlipStats flip_edges(SurfaceMesh& mesh, const EdgeFlipOptions& options = {},
                         const std::vector<bool>* mask = nullptr);

// Flips one edge if the topological conditions above hold (geometry is not looked at): exactly two
// consistently oriented faces with the same marker, (p, n) not an edge yet, no valence-3 interior
// vertex created. Returns the new edge, or an invalid handle when the flip is not possible.
// The new faces (a, n, p) and (n, b, p) carry the marker of the old ones.
EdgeId flip_edge(SurfaceMesh& mesh, EdgeId edge);

// Dihedral angle of an edge with two faces, in degrees: the angle between the face normals, 0 for a
// flat pair, 90 for a cube edge. Orientation-independent only for consistently oriented pairs.
// Throws MeshError when the edge does not have exactly two faces.
double dihedral_angle_degrees(const SurfaceMesh& mesh, EdgeId edge);

}  // namespace gamer
