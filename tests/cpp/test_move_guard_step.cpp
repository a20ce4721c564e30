// smooth_surface's intersection guard (core/src/conditioning/move_guard.h) on a step of many moves at
// once: no new pair, no smaller angle than the mesh had before the step, and the same result when
// the step is the last one (normal_smooth's).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "conditioning/move_guard.h"
#include "gamer/analysis/intersections.h"
#include "gamer/io/io.h"
#include "gamer/mesh/geometry.h"
#include "gamer/mesh/mesh_arrays.h"
#include "test_data.h"

namespace gamer {
namespace {

smooth_detail::VertexFaces faces_at(const SurfaceMesh& m) {
  smooth_detail::VertexFaces vf;
  vf.build(m);
  return vf;
}

// Smallest angle of the mesh in degrees, from the corners' cosines (independent of the guard's keys).
double smallest_angle_deg(const SurfaceMesh& m) {
  double smallest = 180;
  m.for_each<2>([&](FaceId f) {
    const auto p = corners(m, f);
    for (int k = 0; k < 3; ++k) {
      const Vec3 a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
      smallest = std::min(smallest, std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / M_PI);
    }
  });
  return smallest;
}

// single-TT (clean; long thin triangles, smallest angle 0.21 degrees) with a third of its vertices
// moved at once, each by a random vector of up to its shortest edge: many moves cross faces and are
// shortened next to each other, and moves make faces worse (no smoother checked them; the step
// takes the smallest angle to 0.08 degrees). The mesh holds the moved positions; old and full are
// the positions before and after the step of the vertices in `moved`.
struct RandomStep {
  SurfaceMesh m;
  LargeVector<Index> moved;
  LargeVector<Vec3> old, full;
};

RandomStep random_step_on_single_tt() {
  RandomStep s;
  s.m = surface_from_arrays(read_surface(gamer::testing::data_dir() + "/cell_meshes/cru_ttubule/single-TT.off"));
  std::mt19937 gen(21);
  std::uniform_real_distribution<double> u(-1, 1);
  SurfaceMesh& m = s.m;
  m.for_each<0>([&](VertexId v) {
    if (v.index % 3 != 0) return;
    double shortest = 1e300;
    m.for_each_up(v, [&](EdgeId e) { shortest = std::min(shortest, (position(m, m.other_vertex(e, v).index) - position(m, v.index)).norm()); });
    s.moved.push_back(v.index);
    s.old.push_back(position(m, v.index));
    s.full.push_back(s.old.back() + shortest * Vec3(u(gen), u(gen), u(gen)));
  });
  return s;
}

TEST(MoveGuardStep, ManyNeighboursMovingAtOnceLeaveNoPairAndNoSmallerAngle) {
  // After settle: no pair, and the smallest angle of the mesh is not smaller than before the step (the
  // guard puts back the moves that lower it; without that, 0.11 degrees), with most moves kept whole
  // or in part.
  RandomStep s = random_step_on_single_tt();
  SurfaceMesh& m = s.m;
  ASSERT_TRUE(self_intersections(m).empty());
  const double before = smallest_angle_deg(m);
  smooth_detail::MoveGuard guard(m);
  for (std::size_t i = 0; i < s.moved.size(); ++i) m.data(VertexId(s.moved[i])).position = s.full[i];
  ASSERT_LT(smallest_angle_deg(m), 0.5 * before);  // the unchecked step is as bad as it is meant to be
  guard.settle(m, faces_at(m), s.moved, s.old);
  EXPECT_TRUE(self_intersections(m).empty());
  EXPECT_GE(smallest_angle_deg(m), before - 1e-9);
  std::size_t whole = 0, partial = 0;
  for (std::size_t i = 0; i < s.moved.size(); ++i) {
    const Vec3& x = position(m, s.moved[i]);
    whole += x == s.full[i];
    partial += x != s.full[i] && x != s.old[i];
  }
  EXPECT_GT(whole, s.moved.size() / 4);  // most of the step is kept, not undone
  EXPECT_GT(partial, s.moved.size() / 10);  // and shortened moves are among it
}

TEST(MoveGuardStep, ALastStepSettlesExactlyAsAStepWithMoreToCome) {
  // settle(..., last = true) measures clearances out to less and skips what only a later step needs;
  // the moves it keeps, shortens and puts back must be the same, bit for bit, as those of a step
  // that is followed by others (the same step on a second copy of the mesh, with a guard of its own).
  RandomStep a = random_step_on_single_tt(), b = random_step_on_single_tt();
  smooth_detail::MoveGuard guard_a(a.m), guard_b(b.m);
  for (RandomStep* s : {&a, &b})
    for (std::size_t i = 0; i < s->moved.size(); ++i) s->m.data(VertexId(s->moved[i])).position = s->full[i];
  const std::size_t changed_a = guard_a.settle(a.m, faces_at(a.m), a.moved, a.old, false);
  const std::size_t changed_b = guard_b.settle(b.m, faces_at(b.m), b.moved, b.old, true);
  EXPECT_GT(changed_a, a.moved.size() / 10);  // the guard had work to do
  EXPECT_EQ(changed_a, changed_b);
  std::size_t differ = 0;
  a.m.for_each<0>([&](VertexId v) { differ += position(a.m, v.index) != position(b.m, v.index); });
  EXPECT_EQ(differ, 0u);
}

}  // namespace
}  // namespace gamer
