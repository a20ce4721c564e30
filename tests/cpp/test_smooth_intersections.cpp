// The intersection guard of smooth_surface: a surface without self-intersections stays without
// them (single-TT, where unguarded smoothing folds fans of long thin triangles; a thin slab whose
// two sheets unguarded smoothing pushes through each other), and the pieces it is built from
// (Bvh::refit, the bounded nearest search, predicates::faces_intersect).
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "gamer/analysis/bvh.h"
#include "gamer/analysis/intersections.h"
#include "gamer/conditioning/coarsen.h"
#include "gamer/conditioning/smooth.h"
#include "gamer/error.h"
#include "gamer/io/io.h"
#include "gamer/mesh/primitives.h"
#include "test_data.h"

using namespace gamer;

namespace {

using gamer::testing::data_dir;

SmoothStats smoothed(SurfaceMesh& m, int iterations, bool guard) {
  SmoothOptions o;
  o.iterations = iterations;
  o.guard_intersections = guard;
  return smooth_surface(m, o);
}

// Flat box [0,1]^2 x [0,h] (16 x 16 squares a side) whose top and bottom sheets, h = 1/16 of an
// edge apart, are jittered inside (z by 0.2 h, x and y by 0.2 edge), walls and rims left exact, so
// the input is clean. Smoothing rounds the rims and pushes rim vertices across the other sheet.
SurfaceMesh thin_slab(double h) {
  const int n = 16;
  SurfaceArrays a = box(Vec3(0, 0, 0), Vec3(1, 1, h), n);
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (Vec3& p : a.vertices) {
    const bool sheet_interior = p.x() > 0 && p.x() < 1 && p.y() > 0 && p.y() < 1 && (p.z() == 0 || p.z() == h);
    if (!sheet_interior) continue;
    p.z() += 0.2 * h * u(gen);
    p.x() += 0.2 / n * u(gen);
    p.y() += 0.2 / n * u(gen);
  }
  return surface_from_arrays(a);
}

}  // namespace

TEST(SmoothIntersections, SingleTTStaysCleanAfterTwoAndTenIterations) {
  const SurfaceMesh input = surface_from_arrays(read_surface(data_dir() + "/cell_meshes/cru_ttubule/single-TT.off"));
  ASSERT_TRUE(self_intersections(input).empty());
  SurfaceMesh unguarded = input;
  smoothed(unguarded, 2, false);
  EXPECT_GT(self_intersections(unguarded).size(), 20u);  // the defect the guard removes
  for (int iterations : {2, 10}) {
    SurfaceMesh m = input;
    const SmoothStats st = smoothed(m, iterations, true);
    m.validate();
    EXPECT_TRUE(self_intersections(m).empty()) << iterations << " iterations";
    EXPECT_GT(st.moves_put_back, 0u);
    EXPECT_GT(st.vertices_moved, m.size<0>() / 2);  // the guard puts back a few moves, not the smoothing
  }
}

TEST(SmoothIntersections, GuardCostsSingleTTLittleQuality) {
  // The guard shortens a move that makes a new pair before it puts it back: after 10 iterations the
  // smallest angle is about what unguarded smoothing reaches (0.97 degrees; putting whole moves back
  // left 0.31), and the input's 0.21 degrees is raised.
  const SurfaceMesh input = surface_from_arrays(read_surface(data_dir() + "/cell_meshes/cru_ttubule/single-TT.off"));
  SurfaceMesh unguarded = input, guarded = input;
  const SmoothStats su = smoothed(unguarded, 10, false), sg = smoothed(guarded, 10, true);
  EXPECT_FALSE(self_intersections(unguarded).empty());
  EXPECT_TRUE(self_intersections(guarded).empty());
  EXPECT_GT(sg.min_angle_after, 0.9 * su.min_angle_after);
  EXPECT_GT(sg.min_angle_after, 3 * sg.min_angle_before);
}

TEST(SmoothIntersections, ThinSlabSheetsDoNotCross) {
  for (double h : {1.0 / 100, 1.0 / 50}) {
    const SurfaceMesh input = thin_slab(h);
    ASSERT_TRUE(self_intersections(input).empty()) << h;
    SurfaceMesh unguarded = input, guarded = input;
    smoothed(unguarded, 10, false);
    EXPECT_GT(self_intersections(unguarded).size(), 50u) << h;
    const SmoothStats st = smoothed(guarded, 10, true);
    guarded.validate();
    EXPECT_TRUE(self_intersections(guarded).empty()) << h;
    EXPECT_GT(st.moves_put_back, 0u) << h;
  }
}

TEST(SmoothIntersections, GuardedFlipsCreateNoIntersection) {
  // Vertex moves alone (no flips) are guarded by putting them back; with flips on, the slab needs
  // refused flips too: their new faces would cut through the other sheet.
  const SurfaceMesh input = thin_slab(1.0 / 100);
  SurfaceMesh m = input;
  const SmoothStats st = smoothed(m, 10, true);
  EXPECT_GT(st.flips, 0u);
  EXPECT_GT(st.flips_refused, 0u);
  EXPECT_TRUE(self_intersections(m).empty());
}

TEST(SmoothIntersections, GuardKeepsAlreadyCleanSphereUnchangedByItsChecks) {
  // On a well-shaped noisy sphere nothing comes near intersecting: the guard puts nothing back and
  // the result is the unguarded one bit for bit.
  SurfaceArrays a = icosphere(4);
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-0.005, 0.005);
  for (Vec3& p : a.vertices) p += Vec3(u(gen), u(gen), u(gen));
  SurfaceMesh g = surface_from_arrays(a), n = g;
  const SmoothStats st = smoothed(g, 6, true);
  smoothed(n, 6, false);
  EXPECT_EQ(st.moves_put_back, 0u);
  EXPECT_EQ(st.flips_refused, 0u);
  EXPECT_EQ(to_arrays(g).vertices, to_arrays(n).vertices);
}

TEST(BvhRefit, QueriesAfterRefitMatchBruteForce) {
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(0, 10);
  auto random_boxes = [&] {
    LargeVector<Aabb> boxes(200);
    for (Aabb& b : boxes) {
      const Vec3 c(u(gen), u(gen), u(gen));
      b.expand(c);
      b.expand(Vec3(c + Vec3::Constant(0.5)));
    }
    return boxes;
  };
  Bvh bvh(random_boxes());
  const LargeVector<Aabb> moved = random_boxes();  // every box somewhere else: worst case for the tree
  bvh.refit(moved);
  for (int q = 0; q < 50; ++q) {
    Aabb query;
    const Vec3 c(u(gen), u(gen), u(gen));
    query.expand(c);
    query.expand(Vec3(c + Vec3::Constant(1.0)));
    std::vector<Index> found, expected;
    bvh.for_each_overlap(query, [&](Index i) { found.push_back(i); });
    for (Index i = 0; i < moved.size(); ++i)
      if (moved[i].overlaps(query)) expected.push_back(i);
    std::sort(found.begin(), found.end());
    EXPECT_EQ(found, expected);
  }
}

TEST(BvhRefit, WrongNumberOfBoxesThrows) {
  Bvh bvh(LargeVector<Aabb>(3, Aabb{Vec3::Zero(), Vec3::Ones()}));
  try {
    bvh.refit(LargeVector<Aabb>(2));
    FAIL() << "no throw";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("2 boxes for a tree over 3 items"), std::string::npos) << e.what();
  }
}

TEST(BvhNearest, BoundedSearchFindsOnlyNearerItems) {
  // Unit boxes at x = 0, 10, 20: from (4, 0.5, 0.5) the nearest is item 0 at distance 3.
  LargeVector<Aabb> boxes;
  for (int i = 0; i < 3; ++i) boxes.push_back(Aabb{Vec3(10.0 * i, 0, 0), Vec3(10.0 * i + 1, 1, 1)});
  const Bvh bvh(boxes);
  const Vec3 p(4, 0.5, 0.5);
  auto d2 = [&](Index i, double) { return boxes[i].squared_distance(p); };
  const auto all = bvh.nearest(p, d2);
  EXPECT_EQ(all.first, 0u);
  EXPECT_DOUBLE_EQ(all.second, 9.0);
  const auto bounded = bvh.nearest(p, d2, 4.0);  // nothing within distance 2
  EXPECT_EQ(bounded.first, kInvalidIndex);
  EXPECT_DOUBLE_EQ(bounded.second, 4.0);
  EXPECT_EQ(bvh.nearest(p, d2, 10.0).first, 0u);
}

TEST(FacesIntersect, AdjacencyRulesOnNamedCorners) {
  using predicates::faces_intersect;
  const std::array<Vec3, 3> t{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  // Sharing edge (0, 1): bent up, no contact; folded flat onto t, contact.
  EXPECT_FALSE(faces_intersect(t, {0, 1, 2}, {Vec3(1, 0, 0), Vec3(0, 0, 0), Vec3(0.3, -0.5, 0.2)}, {1, 0, 3}));
  EXPECT_TRUE(faces_intersect(t, {0, 1, 2}, {Vec3(1, 0, 0), Vec3(0, 0, 0), Vec3(0.3, 0.3, 0)}, {1, 0, 3}));
  // Sharing vertex 0: a fan face that crosses t, and one that stays outside it.
  EXPECT_TRUE(faces_intersect(t, {0, 1, 2}, {Vec3(0, 0, 0), Vec3(0.5, 0.2, -1), Vec3(0.2, 0.5, 1)}, {0, 4, 5}));
  EXPECT_FALSE(faces_intersect(t, {0, 1, 2}, {Vec3(0, 0, 0), Vec3(-1, -0.2, 0.3), Vec3(-0.2, -1, 0.3)}, {0, 4, 5}));
  // Nothing shared: the same points with fresh names cross; a degenerate face never intersects.
  EXPECT_TRUE(faces_intersect(t, {0, 1, 2}, {Vec3(0.2, 0.2, -1), Vec3(0.2, 0.2, 1), Vec3(0.3, 0.2, 1)}, {6, 7, 8}));
  EXPECT_FALSE(faces_intersect(t, {0, 1, 2}, {Vec3(0.2, 0.2, -1), Vec3(0.2, 0.2, 1), Vec3(0.2, 0.2, 0)}, {6, 7, 8}));
}

TEST(CoarsenIntersections, GuardIsOnByDefaultAndItsReasonIsNamed) {
  EXPECT_TRUE(CoarsenOptions().guard_intersections);
  EXPECT_TRUE(CoarsenDenseOptions().guard_intersections);
  EXPECT_TRUE(CoarsenFlatOptions().guard_intersections);
  EXPECT_STREQ(to_string(KeepReason::would_intersect), "would_intersect");
}
