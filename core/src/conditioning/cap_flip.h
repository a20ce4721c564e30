#pragma once
// Cap flips of smooth_surface's flip pass (internal).
//
// A cap is a face (a, b, c) with an angle of more than kCapAngle degrees at c: c lies close to the
// edge (a, b), and the angles at a and b are small. Where the surface folds at (a, b) (a crease, as
// the conditioning pipeline sharpens on segmented T-tubules), flipping (a, b) would cut across the
// fold, and the flip pass refuses it (a new face folds, or the area grows); moving c does not help
// either, since c cannot leave the edge without shrinking one of its angles. A cap flip does both at
// once: (a, b) is flipped to (c, d), d the third corner of the face across (a, b), and c moves to
// the foot of its altitude on (a, b). The two new faces are then the halves of the face (b, a, d),
// the crease stays where it was (now through c), and the cap is gone: the same as splitting (a, b)
// at the foot and collapsing c into the new vertex.
#include "gamer/mesh/surface_mesh.h"

namespace gamer::flip_detail {

struct CapFlip {
  Index apex = kInvalidIndex;  // the vertex that moves (p or n of the quad)
  Vec3 target;                 // where it goes: on the edge (a, b)
  double gain = 0;             // degrees by which the smallest angle of the changed faces rises
};

// Smallest angle (degrees) at a cap's apex.
inline constexpr double kCapAngle = 120.0;
// The foot must lie this far (fraction of the edge) from both ends: closer, a new edge would be short.
inline constexpr double kCapFootMargin = 0.1;

// The cap flip of edge (a, b) with faces (a, b, p) and (b, a, n), if one of them is a cap whose
// flip raises the smallest angle of every face it changes (the faces at the apex and the face
// across the edge, which it halves) and folds none of them. The caller checks topology, classes,
// the mask and the markers. True and fills `out` when there is one (the larger gain of the two
// apexes).
bool cap_flip(const SurfaceMesh& m, Index a, Index b, Index p, Index n, CapFlip& out);

}  // namespace gamer::flip_detail
