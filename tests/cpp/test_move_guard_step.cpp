// smooth_surface's intersection guard (core/src/conditioning/move_guard.h) on a step of many moves at
// once: no new pair, and no smaller angle than the mesh had before the step.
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

TEST(MoveGuardStep, ManyNeighboursMovingAtOnceLeaveNoPairAndNoSmallerAngle) {
  // single-TT (clean; long thin triangles, smallest angle 0.21 degrees) with a third of its vertices
  // moved at once, each by a random vector of up to its shortest edge: many moves cross faces and are
  // shortened next to each other, and moves make faces worse (no smoother checked them; the step
  // takes the smallest angle to 0.08 degrees). After settle: no pair, and the smallest angle of the
  // mesh is not smaller than before the step (the guard puts back the moves that lower it; without
  // that, 0.11 degrees), with most moves kept whole or in part.
  SurfaceMesh m = surface_from_arrays(read_surface(gamer::testing::data_dir() + "/cell_meshes/cru_ttubule/single-TT.off"));
  ASSERT_TRUE(self_intersections(m).empty());
  const double before = smallest_angle_deg(m);
  std::mt19937 gen(21);
  std::uniform_real_distribution<double> u(-1, 1);
  LargeVector<Index> moved;
  LargeVector<Vec3> old, full;
  smooth_detail::MoveGuard guard(m);
  m.for_each<0>([&](VertexId v) {
    if (v.index % 3 != 0) return;
    double shortest = 1e300;
    m.for_each_up(v, [&](EdgeId e) { shortest = std::min(shortest, (position(m, m.other_vertex(e, v).index) - position(m, v.index)).norm()); });
    moved.push_back(v.index);
    old.push_back(position(m, v.index));
    full.push_back(old.back() + shortest * Vec3(u(gen), u(gen), u(gen)));
  });
  for (std::size_t i = 0; i < moved.size(); ++i) m.data(VertexId(moved[i])).position = full[i];
  ASSERT_LT(smallest_angle_deg(m), 0.5 * before);  // the unchecked step is as bad as it is meant to be
  guard.settle(m, moved, old);
  EXPECT_TRUE(self_intersections(m).empty());
  EXPECT_GE(smallest_angle_deg(m), before - 1e-9);
  std::size_t whole = 0, partial = 0;
  for (std::size_t i = 0; i < moved.size(); ++i) {
    const Vec3& x = position(m, moved[i]);
    whole += x == full[i];
    partial += x != full[i] && x != old[i];
  }
  EXPECT_GT(whole, moved.size() / 4);  // most of the step is kept, not undone
  EXPECT_GT(partial, moved.size() / 10);  // and shortened moves are among it
}

}  // namespace
}  // namespace gamer
