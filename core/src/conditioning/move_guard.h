#pragma once
// Intersection guard for vertex moves (smoothing, normal smoothing): a step of simultaneous vertex
// moves must not create a self-intersection that was not there before it.
//
// Why it is needed: the moves are Jacobi steps, each checked only against its neighbours' old
// positions, so two neighbours that both move can fold a fan over (on cell meshes with long thin
// triangles a vertex slides further than the width of a sliver next to it), and a move across
// the surface can cross a nearby sheet.
//
// How it stays cheap: every vertex has a clearance, a lower bound on its distance to the nearest
// face that is not incident to it, and a drift, how far it moved since the clearance was
// measured. Only the faces of vertices whose drift exceeds kCheckFraction of their clearance (or
// that moved at all in a thin place, see kThinFraction), and of the vertices around such a move
// whose fan is not certified embedded (a pleat, see add_folded_fans), are tested exactly (BVH query
// with the predicates of intersections.h); a pair that intersects now but not at the positions before the
// step shortens the moves of the moved corners of both faces to half (at most kHalvings times,
// then puts them back), and the faces of those vertices are tested again, until no new pair is
// left. Last, the moves that together leave a face with a smaller angle than min(kAngleFloor, the
// mesh's smallest before the step) are put back (neighbours that move at once, each checked against
// the other's old place, can do that), so a guarded step never lowers the mesh's smallest angle.
// Clearances are measured lazily: when a move would use up a vertex's clearance it is
// measured again at the positions before the step, but only out to kMeasureReach times what the
// move needs (at least to the thin-place distance, never beyond the vertex's longest edge, which
// is the clearance when nothing is nearer), so the search stays in the vertex's own
// neighbourhood. Faces that already intersected something before the step (a tangled input) are
// left alone: the guard keeps clean parts clean, it does not freeze tangles. Edge flips are
// checked before they are made: a flip whose new faces meet another face is refused unless its
// quad was tangled already.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "conditioning/smooth_detail.h"
#include "gamer/analysis/bvh.h"
#include "gamer/mesh/geometry.h"
#include "gamer/mesh/surface_mesh.h"

namespace gamer::smooth_detail {

class MoveGuard {
 public:
  // Fraction of its clearance a vertex may drift before its faces are tested exactly: small
  // enough that two faces drifting towards each other are both tested before they can meet.
  static constexpr double kCheckFraction = 0.25;
  // A clearance is measured out to this many times the clearance the current move needs, so that it
  // covers the next few moves of about the same length without being measured again.
  static constexpr double kMeasureReach = 3.0;
  // The same when no step follows: a clearance then only has to tell whether the move is within
  // kCheckFraction of it, and a search out to just over what the move needs (the margin over 1
  // keeps rounding from testing a move that a longer search would not) tells the same.
  static constexpr double kDecideReach = 1.125;
  // A move that makes a new pair is halved this many times before it is put back: most such moves
  // are a fold of a thin fan, which a shorter move avoids while keeping some of the smoothing.
  static constexpr int kHalvings = 2;
  // A vertex with a face not incident to it nearer than this fraction of its longest edge sits in a
  // thin place (a fold, a pleat, a sliver fan), where two faces can be much closer than any vertex is
  // to a face: its faces are tested exactly whenever it moves, whatever its drift.
  static constexpr double kThinFraction = 0.25;
  // No step takes the smallest angle of the mesh below min(this, what it was), in radians (15
  // degrees, as coarsening's floor): losses above it are the price of smoothing.
  static constexpr double kAngleFloor = 15.0 * 3.14159265358979323846 / 180.0;

  // Indexes the live faces of m; no clearance is known yet.
  explicit MoveGuard(const SurfaceMesh& m);
  // Edge flips (smooth_surface's flip pass): true when the faces (a, n, p) and (n, b, p) that would
  // replace the faces (a, b, p), (b, a, n) of edge (a, b) meet no other face, or the old ones met
  // one already. For a cap flip (apex p or n moving to target, cap_flip.h) the new faces and the
  // apex's other faces are taken with the apex at target, and none may meet another face. Call
  // after settle (the index then holds the current positions).
  bool flip_allowed(const SurfaceMesh& m, Index a, Index b, Index p, Index n, Index apex = kInvalidIndex,
                    const Vec3& target = Vec3::Zero()) const;
  // A flip was made: the new faces take the removed faces' places in the index, each with the box
  // of the whole quad, so later queries of the same flip pass see them. For a cap flip the apex's
  // faces grow to their new boxes and its drift grows by its move (from `from`).
  void flipped(const SurfaceMesh& m, FaceId old1, FaceId old2, FaceId new1, FaceId new2, Index apex = kInvalidIndex,
               const Vec3& from = Vec3::Zero());
  // After a step: `moved` lists the vertex handles that moved, `old` their positions before the
  // step (same order); m holds the new positions, vf the faces at each vertex (the step's topology).
  // Shortens or puts back moves as described above and returns how many vertices had their move
  // shortened or put back. last: no step, flip or query follows (normal_smooth's last pass), so the
  // index is brought to the new positions only when an exact test needs it and no clearance is
  // measured for a next step; the moves are the same.
  std::size_t settle(SurfaceMesh& m, const VertexFaces& vf, const LargeVector<Index>& moved,
                     const LargeVector<Vec3>& old, bool last = false);

 private:
  void index_faces(const SurfaceMesh& m);
  void refit(const SurfaceMesh& m);
  // True when face t (vertex names), its corners at pos(v), meets another face at pos; faces
  // containing both skip_a and skip_b are not looked at.
  template <class Position>
  bool meets_any(const SurfaceMesh& m, const Triangle& t, Position&& pos, Index skip_a, Index skip_b) const;
  // Distance from v to the nearest face not incident to v, all at pos(), searched out to `reach` or
  // to the thin-place distance (kThinFraction times v's longest edge) if that is further, but never
  // beyond the longest edge; the distance searched to is returned when nothing is nearer. thin:
  // whether a face lies nearer than the thin-place distance. The index must hold the boxes of the
  // positions pos() gives.
  template <class Position>
  double clearance(const SurfaceMesh& m, Index v, Position&& pos, double reach, bool& thin) const;
  // Adds to check the faces at every vertex w whose fan has an untested move in it and is not
  // certified embedded (coarsen_guard.h fan_embedded: no two of its faces meet), the certificate kept
  // from an earlier step while the fan's vertices have moved less than its margin. A vertex's
  // clearance bounds its distance to the faces not at it, but a face at a neighbour w can be folded
  // onto another face at w by far less: at a pleat two faces at w lie nearly on top of each other,
  // and a move of a hundredth of an edge makes them cross (seen in GAMer's recipe on 2JHO, session 10).
  // last: no step follows (no margin is kept).
  void add_folded_fans(const SurfaceMesh& m, const VertexFaces& vf, const LargeVector<Index>& tested, bool last,
                       LargeVector<Index>& check);
  // Drops the fan certificates of f's corners (a flip changed their fans).
  void forget_fans_at(const SurfaceMesh& m, FaceId f);
  // Appends the faces at v to out, each once.
  void incident_faces(const SurfaceMesh& m, Index v, LargeVector<Index>& out) const;

  Bvh bvh_;                     // over the live faces, item boxes at the last refit (or grown since)
  LargeVector<Index> faces_;    // BVH item -> face handle
  LargeVector<Index> item_of_;  // face handle -> BVH item
  LargeVector<double> clearance_, drift_;  // per vertex handle
  LargeVector<char> thin_;                 // per vertex handle: clearance's `thin` when last measured
  // settle's scratch, all entries back at their reset value between calls: vertex handle -> row
  // of `moved` (kInvalidIndex), face handle -> in the current check list (0), vertex handle ->
  // tangle state (0, unknown).
  LargeVector<Index> slot_;
  LargeVector<char> in_check_, tangle_state_;
  // Per row of `moved`: move length, halvings so far, the round of the last one, the whole move.
  LargeVector<double> step_;
  LargeVector<std::uint8_t> shortened_;
  LargeVector<std::uint32_t> shortened_in_;
  LargeVector<Vec3> full_;
  LargeVector<Index> remeasure_, tested_, check_;
  // The whole-step angle check: faces now worse than before the step and below kAngleFloor; the
  // rows of `moved` with a face below the step's floor.
  LargeVector<Index> got_worse_, worse_;
  // Per vertex handle: the margin of its fan's certificate (-1: none) and how far the fan's vertices
  // may have moved since (add_folded_fans). Scratch: tested (0 between calls); the folded fans.
  LargeVector<double> fan_margin_, fan_travel_;
  LargeVector<char> fan_tested_;
  LargeVector<Index> fans_folded_;
};

// One Jacobi step of a smoother: movable[i] goes to moved[i] where ok[i] (and it differs); with a
// guard, moves that make faces intersect are then shortened or put back (settle). Every vertex that
// ended up elsewhere gets ever[v] = 1 and counts for max_displacement. vf: the faces at each vertex
// (the mesh's topology now). step_vertices and step_old are scratch. last: the guard is not used
// after this step (settle). Returns the number of moves the guard shortened or put back.
template <class Movable, class Moved, class Ok, class Ever>
std::size_t guarded_step(SurfaceMesh& mesh, const VertexFaces& vf, const Movable& movable, const Moved& moved,
                         const Ok& ok, MoveGuard* guard, LargeVector<Index>& step_vertices, LargeVector<Vec3>& step_old,
                         double& max_displacement, Ever& ever, bool last = false) {
  step_vertices.clear();
  step_old.clear();
  // Room for every move at once: growing by doubling touches fresh memory twice (a first call).
  step_vertices.reserve(movable.size());
  step_old.reserve(movable.size());
  for (std::size_t i = 0; i < movable.size(); ++i) {
    if (!ok[i]) continue;
    Vec3& x = mesh.data(VertexId(movable[i])).position;
    if (moved[i] == x) continue;
    step_vertices.push_back(movable[i]);
    step_old.push_back(x);
    x = moved[i];
  }
  const std::size_t put_back = guard ? guard->settle(mesh, vf, step_vertices, step_old, last) : 0;
  for (std::size_t i = 0; i < step_vertices.size(); ++i) {
    const double d = (position(mesh, step_vertices[i]) - step_old[i]).norm();
    if (d == 0) continue;
    max_displacement = std::max(max_displacement, d);
    ever[step_vertices[i]] = 1;
  }
  return put_back;
}

}  // namespace gamer::smooth_detail
