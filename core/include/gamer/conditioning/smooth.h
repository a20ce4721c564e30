#pragma once
// Surface smoothing: angle-weighted vertex smoothing damped by the local structure tensor,
// interleaved with quality edge flips.
//
// Sources: Yu, Holst, Cheng, McCammon, "Feature-preserving adaptive mesh generation for molecular
// shape modeling and simulation", J. Mol. Graph. Model. 26 (2008) 1370-1380; GAMer 2 (Lee et al.,
// Biophys. J. 118, 2020) and its algorithm notes.
//
// Vertex move (one Jacobi step, every selected free vertex x from the same old positions):
//   for each neighbour s of x, with p and n the third vertices of the two faces of edge (x, s),
//   let u = unit(p - s), w = unit(n - s); the plane through s that perpendicularly bisects the angle
//   p-s-n has normal unit((u x w) x unit(u + w)) (u when degenerate). x_s is the projection of x onto
//   it, weighted by alpha_s = 1 + cos(p-s-n) = 1 + u.w. Target t = sum alpha_s x_s / sum alpha_s.
//   The displacement d = t - x is written in the eigenbasis (e_k, lambda_k) of the local structure
//   tensor T = sum n n^T over the unit normals of the faces incident to x and its neighbours up to
//   rings-1 edges away (geometry.h local_structure_tensor), and scaled by 1 / (1 + lambda_k):
//   x' = x + sum_k (e_k . d) / (1 + lambda_k) e_k, computed as x + (I + T)^-1 d (the same, without an
//   eigen-decomposition). Motion across the surface (large lambda) is damped, motion along it is
//   not, so the shape and the volume are kept.
//   Additions to the original: (1) noise term: noise_weight * (n . B) n is added to d before damping,
//   with n the eigenvector of T's largest eigenvalue (the surface normal) and B = U(x) - mean over
//   neighbours s of U(s), U the umbrella vector (neighbour centroid minus vertex); this discrete
//   bi-Laplacian removes normal noise (spikes) but leaves constant curvature alone, so spheres and
//   cylinders do not shrink.
//   (2) volume: with keep_volume the damped angle move loses its component along A = sum over the
//   faces (x, a, b) of (a - x) x (b - x): moving x by d changes the enclosed volume by d . A / 6, so
//   the angle move (which, like a Laplacian, shrinks curved surfaces) keeps the local volume to first
//   order; the noise term is not projected (it is what removes normal noise).
//   (3) pleats: when a face of x's star turns against the star's area vector (the surface folds
//   back on itself there: a pleat or a spike), the LST cannot tell it from a feature (its normals
//   spread in every direction, so every direction is damped); such a vertex moves to its
//   neighbours' centroid instead (umbrella move), without damping or volume projection.
//   (4) quality guard: if the move would make the smallest angle of the faces around x smaller
//   (neighbours where they are), it is halved, then halved again, else dropped.
//   (5) intersection guard (guard_intersections): the moves of a step are simultaneous, each checked
//   only against its neighbours' old positions, so on meshes with long thin triangles two moving
//   neighbours can fold a fan over, and a move across the surface can cross a nearby sheet. After
//   each step the faces of every vertex that moved further than a quarter of its clearance (distance
//   to the nearest face not incident to it) since it was last checked, or that moved at all while a
//   face not incident to it is nearer than a quarter of its longest edge, and of every vertex at or
//   next to an untested move whose fan is not certified embedded (a pleat), are tested exactly, and the
//   moves of the moved corners of every face pair that intersects now but not before the step are
//   shortened to half, a quarter, then put back, until none is left (move_guard.h); a flip whose new
//   faces would meet another face is refused.
// Fixed vertices: boundary vertices (on an edge with one face), non-manifold vertices (on an edge
// with three or more faces, or a pinch / bow-tie), isolated vertices, vertices not selected by the
// mask, and with preserve_ridges the ends of ridges and the corners: vertices on one sharp edge of
// the input (dihedral angle above ridge_angle), or on three or more. A vertex on exactly two sharp
// edges is on a ridge line and slides along it: its move goes to the nearest point of its two sharp
// edges (at most a third of the way along), so the ridge stays on the polyline it was while the
// triangles at it even out (fixing these vertices too kept 2JHO's SES at 1 degree through GAMer's
// tutorial recipe: the needles along its creases could neither move nor be flipped).
// Each iteration then runs one pass of independent quality flips (edge_flip.h) with the same
// ridge settings and mask. With cap_flips (not with preserve_ridges) the pass also removes caps at
// creases: a face (a, b, c) with an angle above 120 degrees at c whose edge (a, b) cannot be flipped
// without changing the shape (the surface folds at it) gets (a, b) flipped to (c, d) and c moved to
// the foot of its altitude on (a, b), when the foot lies in the middle 80 % of the edge, no face at
// c folds, and the smallest angle of the faces this changes rises. The new faces are the halves of
// the face (b, a, d), so the crease keeps its place (the same as splitting (a, b) at the foot and
// collapsing c into the new vertex). Such flips take c's neighbours out of the rest of the pass.
// Results do not depend on the number of OpenMP threads (Jacobi moves; flips chosen in a fixed
// order). The update is computed over a flat per-iteration copy of the adjacency.
#include <cstddef>
#include <memory>
#include <vector>

#include "gamer/conditioning/edge_flip.h"
#include "gamer/mesh/surface_mesh.h"
#include "gamer/types.h"

namespace gamer {

struct SmoothOptions {
  int iterations = 6;            // smoothing iterations (vertex pass + flip pass each), >= 0
  int rings = 2;                 // LST neighbourhood: faces of the (rings-1)-ring, 1..5
  double noise_weight = 1.0;     // normal noise term added to the target (see above), 0..2; 0 = GAMer's
  bool keep_volume = true;       // take the volume-changing part out of the angle move (see above); false = GAMer's
  bool flip_edges = true;        // run the edge-flip pass in every iteration
  bool guard_intersections = true;  // no new self-intersections: moves that make faces intersect are shortened or put back (see below)
  bool cap_flips = true;         // caps at creases: flip their long edge with the apex moved onto it (see below)
  bool preserve_ridges = false;  // keep sharp edges: no flips across them, their vertices slide along them (see above)
  double ridge_angle = 60.0;     // degrees between face normals above which an edge is sharp, (0, 180)
  EdgeFlipOptions flip;          // remaining flip settings; its ridge fields are taken from above
};

struct SmoothStats {
  int iterations = 0;               // iterations done
  std::size_t free_vertices = 0;    // vertices allowed to move
  std::size_t fixed_vertices = 0;   // live vertices kept fixed (boundary, non-manifold, mask, ridge)
  std::size_t ridge_vertices = 0;   // of those, fixed as a ridge's end or a corner (preserve_ridges)
  std::size_t ridge_sliding = 0;    // of the free vertices, those on a ridge line, moving only along it
  std::size_t vertices_moved = 0;   // distinct vertices whose position changed
  std::size_t flips = 0;            // edge flips over all iterations
  std::size_t moves_put_back = 0;   // vertex moves shortened or undone by the intersection guard, over all iterations
  std::size_t flips_refused = 0;    // flips the intersection guard refused (their new faces met another face)
  std::size_t cap_flips = 0;        // of the flips, cap flips (their apex moved onto the flipped edge)
  std::vector<std::size_t> flips_per_iteration;
  double max_displacement = 0;      // largest single-step move of a vertex
  double min_angle_before = 0, max_angle_before = 0;  // degrees, over every face
  double min_angle_after = 0, max_angle_after = 0;
};

// Throws MeshError naming the first invalid field (what smooth_surface checks first).
void check_options(const SmoothOptions& options);

// Smooths the whole surface (or the selected vertices).
// mask (optional): indexed by vertex handle (size >= mesh.capacity<0>()); true = selected, may move.
// progress (optional): called after every iteration with (fraction done, message); returning false
// cancels: the mesh is restored to its input state and gamer::Cancelled is thrown (a copy of the
// mesh is kept while a callback is given).
// Throws MeshError for invalid options or a mask of the wrong size, before changing anything.
SmoothStats smooth_surface(SurfaceMesh& mesh, const SmoothOptions& options = {},
                           const std::vector<bool>* mask = nullptr, const ProgressCallback& progress = {});

// ---------------------------------------------------------------- local smoothing
// For other algorithms (coarsening, hole filling): the same vertex move applied to a few vertices,
// without flips, reading the mesh's own adjacency (no whole-mesh preparation, cost proportional to
// the neighbourhoods). Each iteration is a Jacobi step over the listed vertices (shared between
// threads when there are many; the result does not depend on their number). Vertices that are
// not interior manifold vertices (boundary, non-manifold, isolated) are left in place.
struct VertexSmoothOptions {
  int iterations = 1;         // Jacobi steps, >= 0
  int rings = 2;              // LST neighbourhood as in SmoothOptions, 1..5
  double noise_weight = 1.0;  // as in SmoothOptions, 0..2
  bool keep_volume = true;    // as in SmoothOptions
};

// Scratch memory reused across calls (visit stamps sized to the mesh, one set per thread the call
// uses); pass one when calling often. One call at a time: concurrent callers each need their own.
struct SmoothWorkspace {
  SmoothWorkspace();
  ~SmoothWorkspace();
  SmoothWorkspace(SmoothWorkspace&&) noexcept;
  SmoothWorkspace& operator=(SmoothWorkspace&&) noexcept;
  struct Impl;
  std::unique_ptr<Impl> impl;
};

// Returns the number of listed vertices that moved. Dead or repeated handles in `vertices` are
// ignored. Throws MeshError for invalid options.
std::size_t smooth_vertices(SurfaceMesh& mesh, const std::vector<VertexId>& vertices,
                            const VertexSmoothOptions& options = {}, SmoothWorkspace* workspace = nullptr);

// Smallest and largest interior angle over every face, degrees ({0, 0} for a mesh without faces).
struct AngleRange {
  double min = 0, max = 0;
};
AngleRange angle_range_degrees(const SurfaceMesh& mesh);

// Faces with an angle below `angle` degrees, and how many of them touch a pleat: share a vertex with
// an edge of two faces whose normals differ by more than `pleat_angle` degrees, where the surface
// folds back on itself. Smoothing that keeps the shape leaves such folds in place (their angles are
// what remains below 15 degrees on the cell meshes after the conditioning pipeline).
struct SmallAngleFaces {
  std::size_t below = 0;     // faces with an angle below `angle`
  std::size_t at_pleat = 0;  // of those, faces touching a pleat
};
SmallAngleFaces small_angle_faces(const SurfaceMesh& mesh, double angle = 15.0, double pleat_angle = 120.0);

}  // namespace gamer
