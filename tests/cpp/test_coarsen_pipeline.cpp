// The GAMer-style conditioning pipeline of issue 3 on the real cell meshes:
// smooth 10; coarsen_dense x3; smooth 10; normal_smooth -> valid storage, no new non-manifold
// simplex, orientation and marker regions kept, volume within 1 % of the input, and no angle below
// 15 degrees except at pleats.
// A pleat is an edge whose two faces' normals differ by more than 120 degrees: the surface folds
// back on itself (bouton has 49 such faces in the input, all of its 23 faces below 15 degrees at
// them; they come with the self-intersections of these segmentations). Smoothing that keeps the shape keeps such folds, and
// coarsening refuses to re-triangulate across them (a new face would fold), so their few faces can
// stay below 15 degrees. The test asserts that every face below 15 degrees touches a pleat, that
// there are few of them (d001 18 of 31,850 faces, bouton 23 of 19,852), that such meshes have
// pleats in the input, and that the others (spines, the T-tubule network) end with no angle below
// 15 degrees. So does single-TT (230 faces at pleats in the input): its last three faces below 15
// degrees (12.8) were two caps at one crease, which smoothing's cap flips now remove (20.7 degrees).
// A mesh that does not intersect itself at the start does not at the end either (the intersection
// guards of smoothing, coarsening and normal smoothing).
// GAMER_PIPELINE_LOG=1 prints the statistics (bench_pipeline prints the table of the docs).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <ostream>

#include "cell_pipeline.h"
#include "gamer/analysis/intersections.h"
#include "gamer/conditioning/coarsen.h"
#include "gamer/io/io.h"
#include "gamer/mesh/geometry.h"
#include "mesh_checks.h"
#include "test_data.h"

namespace gamer {
namespace {

using gamer::testing::data_path;

struct Case {
  const char* path;
  bool all_15;  // no angle below 15 degrees at the end, pleats or not (measured: see the docs)
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.path; }

class Pipeline : public ::testing::TestWithParam<Case> {};

TEST_P(Pipeline, SmoothCoarsenSmoothNormalSmoothKeepsVolumeAndRaisesAnglesTo15) {
  const Case c = GetParam();
  const std::string path = data_path(c.path);
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  SurfaceMesh m = surface_from_arrays(read_surface(path));
  const testing::TopologySnapshot topo = testing::snapshot(m);
  ASSERT_EQ(topo.inconsistent, 0u);
  const double vol0 = signed_volume(m);
  ASSERT_GT(vol0, 0);
  const std::size_t v0 = m.size<0>();
  const double angle0 = min_face_angle_deg(m);
  // The exception is for pleats of the input (an angle bound of 180 counts every face).
  if (!c.all_15) {
    EXPECT_GT(small_angle_faces(m, 180.0).at_pleat, 0u) << "no pleat in the input";
  }

  const bool clean = self_intersections(m).empty();

  const CoarsenStats cs = testing::run_cell_pipeline(m);
  EXPECT_GE(cs.min_angle_after_deg + 1e-9, std::min(15.0, cs.min_angle_before_deg));

  testing::expect_topology_kept(m, topo);
  const double vol1 = signed_volume(m);
  EXPECT_NEAR(vol1 / vol0, 1.0, 0.01);
  const SmallAngleFaces small = small_angle_faces(m);
  EXPECT_EQ(small.below, small.at_pleat) << "faces below 15 degrees away from every pleat";
  EXPECT_LE(small.below, m.size<2>() / 500) << "more than 0.2 % of the faces below 15 degrees";
  const double angle1 = min_face_angle_deg(m);
  if (c.all_15) {
    EXPECT_GE(angle1, 15.0);
  }
  EXPECT_LT(m.size<0>(), v0);
  if (clean) {
    EXPECT_TRUE(self_intersections(m).empty());
  }
  if (std::getenv("GAMER_PIPELINE_LOG"))
    std::printf("PIPELINE %s: V %zu -> %zu (coarsen removed %zu, %zu of them at slivers), min angle %.2f -> %.2f "
                "deg, %zu faces below 15 deg (all at pleats), volume %+.3f %%\n",
                c.path, v0, m.size<0>(), cs.vertices_before - cs.vertices_after, cs.sliver_vertices_removed, angle0,
                angle1, small.below, 100 * (vol1 / vol0 - 1));
}

INSTANTIATE_TEST_SUITE_P(CellMeshes, Pipeline,
                         ::testing::Values(Case{"cell_meshes/d001_dendrite.obj", false},
                                           Case{"cell_meshes/bouton_1_scholl.obj", false},
                                           Case{"cell_meshes/spines/mushroom_spine.stl", true},
                                           Case{"cell_meshes/spines/mushroom_spine_apparatus.stl", true},
                                           Case{"cell_meshes/cru_ttubule/tt-sr-mit.gamer_proc_1.T-Tub_1.obj", true},
                                           Case{"cell_meshes/cru_ttubule/single-TT.off", true}),
                         gamer::testing::FileTestName());

}  // namespace
}  // namespace gamer
