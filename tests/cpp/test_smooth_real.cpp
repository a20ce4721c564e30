// Real cell meshes (shared/data/cell_meshes) through smooth 10 + normal smooth: no error, valid
// storage, no new non-manifold simplex, orientation and marker regions kept, and for closed,
// consistently oriented inputs the enclosed volume within 1 %. Prints before/after statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "gamer/conditioning/normal_smooth.h"
#include "gamer/conditioning/smooth.h"
#include "gamer/io/io.h"
#include "gamer/mesh/geometry.h"
#include "mesh_checks.h"
#include "test_data.h"

using namespace gamer;
using namespace gamer::testing;

namespace {

using gamer::testing::data_dir;

class RealMesh : public ::testing::TestWithParam<const char*> {};

}  // namespace

TEST_P(RealMesh, SmoothTenAndNormalSmoothKeepShapeAndTopology) {
  const std::string path = data_dir() + "/cell_meshes/" + GetParam();
  SurfaceMesh m = surface_from_arrays(read_surface(path));
  const TopologySnapshot topo = snapshot(m);
  const bool closed = m.boundary_facets().empty() && topo.nonmanifold_edges == 0 && topo.inconsistent == 0;
  const double v0 = signed_volume(m), area0 = surface_area(m);
  const AngleRange a0 = angle_range_degrees(m);
  SmoothOptions o;
  o.iterations = 10;
  const SmoothStats st = smooth_surface(m, o);
  const NormalSmoothStats ns = normal_smooth(m);
  expect_topology_kept(m, topo);
  const double v1 = signed_volume(m);
  if (closed) {
    EXPECT_LT(std::abs(v1 / v0 - 1), 0.01) << path;
  }
  EXPECT_GT(st.min_angle_after, a0.min) << path;
  std::printf("%s: V %zu F %zu closed %d | min angle %.2f -> %.2f (after normal smooth %.2f), max %.2f -> %.2f, "
              "flips %zu, moved %zu/%zu, volume %.6g -> %.6g (%+.3f%%), area %.6g -> %.6g\n",
              GetParam(), m.size<0>(), m.size<2>(), int(closed), a0.min, st.min_angle_after, ns.min_angle_after,
              a0.max, ns.max_angle_after, st.flips, st.vertices_moved, m.size<0>(), v0, v1, 100 * (v1 / v0 - 1), area0,
              surface_area(m));
}

INSTANTIATE_TEST_SUITE_P(CellMeshes, RealMesh,
                         ::testing::Values("cru_ttubule/single-TT.off", "cru_ttubule/complex-myocardial-surfacemesh.off",
                                           "cru_ttubule/tt-sr-mit.gamer_proc_1.T-Tub_1.obj", "d001_dendrite.obj",
                                           "spines/mushroom_spine.stl", "spines/mushroom_spine_apparatus.stl",
                                           "bouton_1_scholl.obj"),
                         gamer::testing::FileTestName());

TEST(SmoothReal, KeepVolumeKeepsTheVolumeOfTheCellMeshesCloser) {
  // Measured on these meshes: the volume change of smoothing (10 iterations) with keep_volume is
  // smaller than without (the projection takes out the inward pull of the angle move).
  for (const char* name : {"spines/mushroom_spine_apparatus.stl", "cru_ttubule/single-TT.off", "bouton_1_scholl.obj"}) {
    const SurfaceMesh input = surface_from_arrays(read_surface(data_dir() + "/cell_meshes/" + name));
    const double v0 = signed_volume(input);
    SmoothOptions o;
    o.iterations = 10;
    SurfaceMesh kept = input, plain = input;
    smooth_surface(kept, o);
    o.keep_volume = false;
    smooth_surface(plain, o);
    const double change_kept = std::abs(signed_volume(kept) / v0 - 1), change_plain = std::abs(signed_volume(plain) / v0 - 1);
    std::printf("%s: volume change %.4f %% with keep_volume, %.4f %% without\n", name, 100 * change_kept, 100 * change_plain);
    EXPECT_LT(change_kept, change_plain) << name;
  }
}
