// smooth_surface with noise_weight 0 (GAMer's angle target alone). Regression for a reported
// segfault: a folded star moves to its umbrella vector, and with noise_weight 0 the per-iteration
// umbrella table was never filled, so that move read an empty vector (single-TT has folded stars
// after its first iterations; a script smoothing it repeatedly crashed).
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "gamer/conditioning/smooth.h"
#include "gamer/io/io.h"
#include "gamer/mesh/geometry.h"
#include "gamer/mesh/primitives.h"
#include "mesh_checks.h"
#include "test_data.h"

using namespace gamer;
using namespace gamer::testing;

namespace {

using gamer::testing::data_dir;

// Faces whose area vector points towards the centre of a sphere around the origin.
int inward_faces(const SurfaceMesh& m) {
  int n = 0;
  m.for_each<2>([&](FaceId f) {
    const auto c = corners(m, f);
    n += face_area_vector(m, f).dot(c[0] + c[1] + c[2]) < 0;
  });
  return n;
}

}  // namespace

TEST(SmoothGamerTarget, AFoldedStarIsUnfoldedWithoutTheNoiseTerm) {
  // Vertex 0 of an icosphere pushed sideways past its neighbours folds its star; the umbrella move
  // must undo that with noise_weight 0 as it does with the noise term.
  for (const bool guard : {false, true}) {
    SCOPED_TRACE(guard ? "guarded" : "unguarded");
    SurfaceMesh m = surface_from_arrays(icosphere(2));
    const Vec3 x = position(m, VertexId(0));
    m.data(VertexId(0)).position = x + 1.2 * mean_edge_length(m) * x.unitOrthogonal();
    ASSERT_GT(inward_faces(m), 0);
    const TopologySnapshot topo = snapshot(m);
    SmoothOptions o;
    o.iterations = 3;
    o.noise_weight = 0;
    o.flip_edges = false;
    o.guard_intersections = guard;
    const SmoothStats st = smooth_surface(m, o);
    EXPECT_EQ(inward_faces(m), 0);
    EXPECT_GT(st.vertices_moved, 0u);
    expect_topology_kept(m, topo);
  }
}

TEST(SmoothGamerTarget, RepeatedSmoothingOfSingleTTInOneProcess) {
  // The reported script: read single-TT, smooth it with flips off, again with a fresh mesh, guard
  // on and off. Every run of the same options must give the same positions (nothing carried over
  // between calls), and the topology stays as read.
  const std::string path = data_dir() + "/cell_meshes/cru_ttubule/single-TT.off";
  for (const bool guard : {true, false}) {
    SCOPED_TRACE(guard ? "guarded" : "unguarded");
    SmoothOptions o;
    o.iterations = 2;
    o.noise_weight = 0;
    o.flip_edges = false;
    o.guard_intersections = guard;
    SurfaceMesh first = surface_from_arrays(read_surface(path));
    const TopologySnapshot topo = snapshot(first);
    const SmoothStats s1 = smooth_surface(first, o);
    EXPECT_GT(s1.vertices_moved, 0u);
    expect_topology_kept(first, topo);
    SurfaceMesh second = surface_from_arrays(read_surface(path));
    const SmoothStats s2 = smooth_surface(second, o);
    EXPECT_EQ(s2.vertices_moved, s1.vertices_moved);
    EXPECT_EQ(s2.moves_put_back, s1.moves_put_back);
    first.for_each<0>([&](VertexId v) { EXPECT_EQ(position(second, v), position(first, v)); });
  }
}
