// smooth_surface's intersection guard (core/src/conditioning/move_guard.h) at a pleat: two faces that
// share a vertex w lie nearly on top of each other, and a move of another corner of one of them,
// far from the other face and well within its own clearance, makes them cross. Neither the moved
// vertex's clearance nor the thin-place test sees it; the guard catches it by certifying the fans
// around the move (add_folded_fans).
#include <gtest/gtest.h>

#include <cmath>

#include "conditioning/move_guard.h"
#include "gamer/analysis/intersections.h"
#include "gamer/mesh/geometry.h"
#include "gamer/mesh/mesh_arrays.h"

namespace gamer {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Vertex a (0) at (10, 0, 0) inside a closed ring of five vertices at distance 10 in the plane z = 0
// (w, vertex 1, at the origin; the ring's faces have angles of 72 and 54 degrees): a's fan is flat
// and embedded. Over the face (a, b, w) lies the small face (w, c, d), 1 away from w in directions
// 20 and 35 degrees, at heights 0.05 and 0.012: it touches the ring's faces only at w.
SurfaceMesh pleat() {
  SurfaceArrays s;
  const Vec3 a(10, 0, 0);
  s.vertices.push_back(a);
  for (int k = 0; k < 5; ++k) {
    const double t = kPi + k * 2 * kPi / 5;  // k = 0: w at the origin
    s.vertices.push_back(a + 10 * Vec3(std::cos(t), std::sin(t), 0));
  }
  for (int k = 0; k < 5; ++k) s.faces.push_back({0, Index(1 + k), Index(1 + (k + 1) % 5)});
  const double c = 20 * kPi / 180, d = 35 * kPi / 180;
  s.vertices.push_back(Vec3(std::cos(c), std::sin(c), 0.05));   // 6: c
  s.vertices.push_back(Vec3(std::cos(d), std::sin(d), 0.012));  // 7: d
  s.faces.push_back({1, 6, 7});
  return surface_from_arrays(s);
}

// Height of the plane through the ring's face (a, b, w) over the point (x, y), with a at height z.
double ring_face_height(const SurfaceMesh& m, double z, double x, double y) {
  const Vec3 b = position(m, Index(5));  // the ring vertex before w: the face (a, b, w)
  // (x, y) = alpha (a - w) + beta (b - w), in the plane; the face's height there is alpha z.
  const double beta = y / b.y(), alpha = (x - beta * b.x()) / 10;
  return alpha * z;
}

TEST(MoveGuardPleat, TheInputIsCleanAndTheWholeMoveMakesThePleatCross) {
  SurfaceMesh m = pleat();
  ASSERT_TRUE(self_intersections(m).empty());
  // Raised by 0.5, the face (a, b, w) passes above d (0.012) and stays below c (0.05): the small
  // face crosses it along a segment from w.
  const Vec3 c = position(m, Index(6)), d = position(m, Index(7));
  EXPECT_GT(ring_face_height(m, 0.5, d.x(), d.y()), d.z());
  EXPECT_LT(ring_face_height(m, 0.5, c.x(), c.y()), c.z());
  m.data(VertexId(0)).position.z() = 0.5;
  EXPECT_FALSE(self_intersections(m).empty());
}

// Where the guard leaves a after the move up by 0.5; last: the step is a call's last (normal_smooth's
// one pass) or more follow (smooth_surface's, which keeps fan certificates for the next step).
double settled_height(bool last) {
  SurfaceMesh m = pleat();
  smooth_detail::MoveGuard guard(m);
  const LargeVector<Index> moved{0};
  const LargeVector<Vec3> old{position(m, Index(0))};
  // The move (0.5) is a twentieth of a's distance to the small face (about 9) and a's longest edge
  // is 10: neither the clearance nor the thin-place test asks for an exact test of a's faces.
  m.data(VertexId(0)).position.z() = 0.5;
  smooth_detail::VertexFaces vf;
  vf.build(m);
  guard.settle(m, vf, moved, old, last);
  EXPECT_TRUE(self_intersections(m).empty());
  return position(m, Index(0)).z();
}

TEST(MoveGuardPleat, AMoveWithinItsClearanceThatFoldsANeighboursFanIsShortened) {
  // Halved once, the face passes under d (0.25 x 0.040 < 0.012): the guard keeps half of the move.
  EXPECT_DOUBLE_EQ(settled_height(true), 0.25);
  EXPECT_DOUBLE_EQ(settled_height(false), 0.25);
}

}  // namespace
}  // namespace gamer
