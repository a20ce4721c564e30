#pragma once
// Coarsening by vertex removal (GAMer 2: Lee et al., Biophys. J. 2020, and its documentation,
// "Mesh decimation"; GAMer 1: Yu, Holst, Cheng, McCammon, J. Struct. Biol. 2008).
//
// A free vertex v is removed when its criterion is below `rate`:
//   dense:    (longest edge at v / mean edge length of the mesh)^dense_weight
//   flat:     (lambda2 / lambda1)^flat_weight, eigenvalues (decreasing) of the local structure
//             tensor at v over `rings` rings (0 on a plane, ~1 on a sphere or saddle)
//   combined: the product of the factors whose weight is > 0 (GAMer's `coarse`).
// The mean edge length is taken once per pass, as in GAMer. Each pass removes an independent set
// (no two removed vertices share an edge), chosen greedily in increasing criterion order (ties by
// vertex handle), so the result does not depend on storage order beyond handles. The hole left by
// v (its link polygon) is re-triangulated without new vertices by triangulate_polygon
// (max-min-angle dynamic programme) among valid triangulations only: no triangle folds against
// the removed faces or v's normal, no chord duplicates an existing edge (which would also make it
// non-manifold), no triangle duplicates an existing face. After each pass the link vertices of
// the removed vertices get `smooth_iterations` Jacobi steps of the LST-damped angle-weighted vertex
// move (smooth.h smooth_vertices, as GAMer smooths the old 1-ring after each removal), of which
// only the part tangent to the surface (the vertex's area-weighted normal before the move) is
// kept, so flat regions stay exactly flat. Masked vertices, vertices on a ridge or corner (a face
// normal more than 25 degrees from their mean normal) and marker-interface vertices do not move
// (sharp edges and interface curves are kept exactly); a face the move would fold, or whose smallest
// angle would drop below min(18 degrees, its own), has its corners put back.
//
// Sliver rounds (sliver_angle > 0): after the criterion candidates of a pass, the corners of faces
// with an angle below sliver_angle are tried, worst face first, in rounds of independent sets (at
// most 8 per pass, each after the first looking only around the previous one), and removed where
// the best re-triangulation of the hole has a larger smallest angle than the hole's faces: slivers
// that moving vertices cannot repair (needles lose an end of their short edge, caps their apex).
// Volume (keep_volume): a removal changes the enclosed volume by the signed volume of the new
// faces' cones from the removed vertex (exact; a cap is cut off where the surface is curved); the
// hole's rim vertices then move along their normals by the distance that gives it back to first
// order (moving u by d changes the volume by d . C_u / 6, C_u the sum of its faces' area vectors).
// Masked, marker-interface and boundary rim vertices stay. These moves are made at the end of the
// pass together with the smoothing, as one move (summed per vertex, scaled by one factor so that
// they give back exactly the volume cut off) under the same repairs.
// Intersection guard (guard_intersections): no pass makes two faces intersect that did not
// (intersections.h's rules). The faces are in a spatial index that follows every change of the pass
// (coarsen_guard.h), so each hole's chosen triangulation is checked against the faces as they are,
// those made earlier in the pass included, and the end-of-pass move puts back the corners of any
// pair of faces that intersect after it and did not before.
// What is never removed (and why, reported per vertex among the candidates whose criterion was met):
//   boundary (on an edge with one face), nonmanifold (an edge with 3+ faces, or a pinched star),
//   marker_interface (incident faces carry different markers: removal would merge regions; a kept
//   interface vertex keeps both sides' markers exact), masked (mask false), and
//   no_valid_triangulation (every triangulation of the link folds or duplicates an edge/face),
//   would_intersect (guard_intersections: the chosen triangulation of the hole meets a face outside
//   the star; so coarsening does not make a clean surface intersect itself where a thin part or a
//   fold comes close to the hole).
// Differences from GAMer, on purpose: GAMer copies an arbitrary incident face's marker into the
// new faces (markers bleed across interfaces) and throws "Hole ring is not closed" on boundary and
// non-manifold vertices; it re-triangulates by valence order without fold checks.
#include <cstdint>
#include <vector>

#include "gamer/mesh/surface_mesh.h"

namespace gamer {

enum class KeepReason : std::uint8_t {
  boundary = 0,
  nonmanifold = 1,
  marker_interface = 2,
  masked = 3,
  no_valid_triangulation = 4,
  inconsistent_orientation = 5,  // two incident faces disagree on orientation
  would_lower_min_angle = 6,     // the best re-triangulation has an angle below min(18 deg, the star's)
  would_intersect = 7,           // the best re-triangulation meets another face (guard_intersections)
};
const char* to_string(KeepReason r);

// No removal or rim move lowers a face's smallest angle below min(this, what it had), in degrees.
// The sliver rounds' default is the same angle: they take apart the faces below it, which the floor
// keeps from being filled over.
inline constexpr double kCoarsenAngleFloorDeg = 18.0;

// What coarsen, coarsen_dense and coarsen_flat share (each options struct below derives from it, so
// `o.keep_volume = false` works on all three).
struct CoarsenCommonOptions {
  int iterations = 1;          // passes; each pass re-evaluates the criterion
  int smooth_iterations = 1;   // local smoothing steps of the holes' link vertices after each pass; 0 = none
  double sliver_angle = kCoarsenAngleFloorDeg;  // degrees, [0, 60): corners of faces with a smaller
                               // angle are removed too where that raises the smallest angle of their
                               // hole; 0 = off
  bool keep_volume = true;     // give the volume a removal cuts off back to its hole's rim (see above)
  bool guard_intersections = true;  // no pass makes two faces intersect that did not (see above)
  ProgressCallback progress;   // called once per pass; returning false throws Cancelled (mesh unchanged)
};

struct CoarsenOptions : CoarsenCommonOptions {
  double rate = 1.6;          // remove v when its criterion is below this
  double dense_weight = 10;   // exponent of (longest incident edge / mean edge length); 0 = not used
  double flat_weight = 0.5;   // exponent of lambda2/lambda1 of the LST; 0 = not used
  int rings = 2;              // LST neighbourhood, 1..5 (flat criterion only)
};

// GAMer's coarse_dense: defaults rate 1.6, weight 10.
struct CoarsenDenseOptions : CoarsenCommonOptions {
  double rate = 1.6;
  double weight = 10;
};
// GAMer's coarse_flat: defaults rate 0.016, weight 0.5.
struct CoarsenFlatOptions : CoarsenCommonOptions {
  double rate = 0.016;
  double weight = 0.5;
  int rings = 2;
};

struct CoarsenStats {
  std::size_t vertices_before = 0, vertices_after = 0;
  std::size_t faces_before = 0, faces_after = 0;
  std::vector<std::size_t> removed_per_pass;
  std::size_t sliver_vertices_removed = 0;  // of those, removed in the sliver rounds
  double min_angle_before_deg = 0, min_angle_after_deg = 0;  // over the whole mesh
  // Vertices whose criterion was met (in the last pass that met it) but that were kept, with the
  // reason; handles of the mesh after the call (kept vertices keep their handles), sorted.
  std::vector<Index> kept;
  std::vector<KeepReason> kept_reasons;
};

// mask: nullptr, or one entry per vertex slot (capacity<0>()); false = the vertex is "masked":
// never removed, never moved. Throws MeshError for bad options (rate <= 0 or not finite, negative
// weights, rings outside 1..5, iterations < 0, a mask of the wrong size).
CoarsenStats coarsen(SurfaceMesh& mesh, const CoarsenOptions& options = {}, const std::vector<bool>* mask = nullptr);
CoarsenStats coarsen_dense(SurfaceMesh& mesh, const CoarsenDenseOptions& options = {},
                           const std::vector<bool>* mask = nullptr);
CoarsenStats coarsen_flat(SurfaceMesh& mesh, const CoarsenFlatOptions& options = {},
                          const std::vector<bool>* mask = nullptr);

// Smallest interior angle of any face, in degrees (180 for an empty mesh).
double min_face_angle_deg(const SurfaceMesh& mesh);

}  // namespace gamer
