// coarsen at a pleat: a hole's fill is held to the face outside the hole where the removed face is
// folded back onto it (normals more than 120 degrees apart), and to the removed face elsewhere.
#include <gtest/gtest.h>

#include <cmath>

#include "gamer/conditioning/coarsen.h"
#include "gamer/mesh/geometry.h"

namespace gamer {
namespace {

// Degrees between the normals of the two faces of edge (a, b).
double normal_turn_deg(const SurfaceMesh& m, Index a, Index b) {
  std::vector<Vec3> n;
  m.for_each_up(m.find<1>({a, b}), [&](FaceId f) { n.push_back(face_normal(m, f)); });
  EXPECT_EQ(n.size(), 2u);
  return std::acos(std::clamp(n[0].dot(n[1]), -1.0, 1.0)) * 180.0 / M_PI;
}

// An open patch: the triangle a b c in the plane z = 0 (rows 0, 1, 2) split at v (row 4) into
// (v, a, b), (v, b, c), (v, c, a), and the face (b, a, w) across edge a b (w = row 3). Only v is
// inside the patch, so it is the only vertex coarsening may remove, and its hole is the triangle
// a b c: the one fill there is. Every normal named below lies in the plane x = 0 (a b is along x).
SurfaceMesh patch(const Vec3& v, const Vec3& w) {
  SurfaceArrays p;
  p.vertices = {{0, 0, 0}, {1, 0, 0}, {0.5, 0.9, 0}, w, v};
  p.faces = {{1, 0, 3}, {4, 0, 1}, {4, 1, 2}, {4, 2, 0}};
  return surface_from_arrays(p);
}
// v beyond edge a b, `out` from it and `height` above the plane, over (b, a, w) with w in the plane:
// the face (v, a, b) has the normal (0, -height, -out) up to length, against (0, 0, 1) for (b, a, w).
SurfaceMesh folded_patch(double out, double height) { return patch({0.5, -out, height}, {0.5, -0.9, 0}); }

// The reason coarsening gives for keeping vertex v (fails the test if it gives none).
KeepReason reason_kept(const CoarsenStats& s, Index v) {
  for (std::size_t i = 0; i < s.kept.size(); ++i)
    if (s.kept[i] == v) return s.kept_reasons[i];
  ADD_FAILURE() << "vertex " << v << " not reported as kept";
  return KeepReason::masked;
}

CoarsenStats coarsen_everything(SurfaceMesh& m) {
  CoarsenDenseOptions o;
  o.rate = 1e30;  // every vertex is a candidate; all but v are on the border and stay
  return coarsen_dense(m, o);
}

TEST(CoarsenPleat, AFaceFoldedBackOntoItsNeighbourIsTakenOutWithItsVertex) {
  SurfaceMesh m = folded_patch(0.1, 0.05);
  // The turn across a b is 180 - atan(0.05 / 0.1) = 153.4 degrees: a pleat.
  ASSERT_NEAR(normal_turn_deg(m, 0, 1), 180.0 - std::atan(0.5) * 180.0 / M_PI, 1e-9);
  const CoarsenStats s = coarsen_everything(m);
  m.validate();
  // Before pleats were held to the outside face, v was kept as no_valid_triangulation: the fill
  // a b c faces up, the folded face down.
  EXPECT_FALSE(m.alive(VertexId(4)));
  EXPECT_EQ(s.vertices_after, 4u);
  EXPECT_TRUE(m.find<2>({0, 1, 2}).valid());
  // The fill lies in the plane of (b, a, w): the fold is gone.
  EXPECT_NEAR(normal_turn_deg(m, 0, 1), 0.0, 1e-6);
}

TEST(CoarsenPleat, ACreaseSharperThanARightAngleButNoPleatIsKept) {
  // v nearly above a b: the turn across a b is 180 - atan(0.113 / 0.02) = 100.0 degrees, sharp but
  // not a pleat, so the fill is held to the removed face (v, a, b) and would fold against it.
  SurfaceMesh m = folded_patch(0.02, 0.113);
  ASSERT_NEAR(normal_turn_deg(m, 0, 1), 100.0, 0.05);
  const CoarsenStats s = coarsen_everything(m);
  m.validate();
  EXPECT_TRUE(m.alive(VertexId(4)));
  EXPECT_EQ(s.vertices_after, 5u);
  EXPECT_EQ(reason_kept(s, 4), KeepReason::no_valid_triangulation);
}

TEST(CoarsenPleat, AFillThatWouldMakeAPleatWithTheOutsideFaceIsRefused) {
  // v over the triangle, near a b: (v, a, b) has the normal (0, -0.173, 0.1) up to length, 60 degrees
  // from (0, 0, 1); (b, a, w) folds under the patch, its normal (0, -0.5, -0.866), 150 degrees from
  // (0, 0, 1) and 90 from (v, a, b). The fill a b c faces (0, 0, 1): within 90 degrees of the removed
  // face, so a fold test against it alone passes, but 150 degrees from (b, a, w), a new pleat.
  SurfaceMesh m = patch({0.5, 0.1, 0.1 * std::sqrt(3.0)}, {0.5, 0.9 * 0.866, -0.9 * 0.5});
  ASSERT_NEAR(normal_turn_deg(m, 0, 1), 90.0, 0.01);
  const CoarsenStats s = coarsen_everything(m);
  m.validate();
  EXPECT_TRUE(m.alive(VertexId(4)));
  EXPECT_EQ(s.vertices_after, 5u);
  EXPECT_EQ(reason_kept(s, 4), KeepReason::no_valid_triangulation);
  EXPECT_NEAR(normal_turn_deg(m, 0, 1), 90.0, 0.01);  // unchanged: nothing moved
}

}  // namespace
}  // namespace gamer
