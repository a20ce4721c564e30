// smooth_surface with preserve_ridges at a facet tip: a vertex v whose two sharp edges are two sides
// of one face (v, a, b) whose third side is sharp too. Such a v is on no ridge line, so it moves
// freely; sliding it along its sharp edges (what a ridge-line vertex does) could never raise the
// face's angles at a or b: a slide towards a keeps the direction from a to v, so the angle at a, and
// turns the direction from b to v towards a, narrowing the angle at b (and the other way round).
// Coarsening leaves such facets at the creases of 2JHO's SES (docs/conditioning.md, "GAMer's
// protein recipe on 2JHO").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "gamer/conditioning/edge_flip.h"
#include "gamer/conditioning/smooth.h"
#include "gamer/mesh/geometry.h"

using namespace gamer;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180 / kPi;

// An open fan of 8 faces around v = vertex 0 at the origin: a flat top face (v, a, b) with a = (1, 0, 0)
// and b at 45 degrees and radius 0.3 (its angle at a about 15 degrees), the other 7 faces going down
// a cone to ring vertices at z = -2, and a face (b, a, y) across (a, b) going down too. The top's
// three sides are sharp (its neighbours' normals are 70 degrees and more off), the cone's spokes are
// not (about 20 and 40 degrees), so v has exactly two sharp edges, v-a and v-b. Only v is interior.
SurfaceMesh facet_tip() {
  SurfaceArrays s;
  s.vertices.push_back(Vec3::Zero());
  for (int k = 0; k < 8; ++k) {
    const double t = k * kPi / 4, r = k == 1 ? 0.3 : 1.0, z = k <= 1 ? 0.0 : -2.0;
    s.vertices.push_back({r * std::cos(t), r * std::sin(t), z});
  }
  s.vertices.push_back({1.5 * std::cos(kPi / 8), 1.5 * std::sin(kPi / 8), -2.0});  // y, vertex 9
  for (Index k = 0; k < 8; ++k) s.faces.push_back({0, 1 + k, 1 + (k + 1) % 8});
  s.faces.push_back({2, 1, 9});
  return surface_from_arrays(s);
}

// The angle of face (p, q, r) at p, degrees.
double angle_at(const SurfaceMesh& m, Index p, Index q, Index r) {
  const Vec3 u = position(m, q) - position(m, p), w = position(m, r) - position(m, p);
  return std::atan2(u.cross(w).norm(), u.dot(w)) * kDeg;
}

}  // namespace

TEST(SmoothRidgeFacets, AFacetTipMovesFreelyAndMendsTheFacet) {
  const SurfaceMesh input = facet_tip();
  // The premise: v's sharp edges are v-a and v-b, and the top's third side (a, b) is sharp too.
  input.for_each<1>([&](EdgeId e) {
    if (input.up_count(e) != 2) return;
    const auto& n = input.vertices(e);
    const bool top_side = (n[0] == 0 && n[1] <= 2) || (n[0] == 1 && n[1] == 2);
    EXPECT_EQ(dihedral_angle_degrees(input, e) > 60, top_side) << n[0] << "-" << n[1];
  });
  const double at_a = angle_at(input, 1, 2, 0), at_b = angle_at(input, 2, 0, 1);
  ASSERT_LT(at_a, 16.0);  // the top's smallest angle is at a: no slide of v can raise it

  SurfaceMesh m = input;
  SmoothOptions o;
  o.iterations = 10;
  o.preserve_ridges = true;
  o.flip_edges = false;  // the top and its neighbours stay the same faces: only v's moves act
  const SmoothStats st = smooth_surface(m, o);
  EXPECT_EQ(st.ridge_facet_tips, 1u);
  EXPECT_EQ(st.ridge_sliding, 0u);
  EXPECT_EQ(st.free_vertices, 1u);
  // Mended: the smaller of the top's angles at a and b rises by a degree or more, which no slide
  // along v-a or v-b could do (see the top of the file).
  const double after = std::min(angle_at(m, 1, 2, 0), angle_at(m, 2, 0, 1));
  EXPECT_GT(after, std::min(at_a, at_b) + 1.0);
  // The smallest angle of the fan does not get smaller (the move's quality guard).
  EXPECT_GE(angle_range_degrees(m).min, angle_range_degrees(input).min - 1e-9);
}
