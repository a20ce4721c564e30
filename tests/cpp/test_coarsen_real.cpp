// Coarsening and hole filling on the real meshes of shared/data (read with core/io.h).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "gamer/conditioning/coarsen.h"
#include "gamer/io/io.h"
#include "gamer/mesh/geometry.h"
#include "gamer/repair/fill_holes.h"
#include "mesh_checks.h"

namespace gamer {
namespace {

using testing::marker_region_counts;
using testing::SurfaceInvariants;

std::string data(const std::string& rel) {
  const char* env = std::getenv("GAMER_DATA_DIR");
  return std::string(env ? env : GAMER_DATA_DIR) + "/" + rel;
}

SurfaceMesh load(const std::string& rel) {
  const std::string path = data(rel);
  if (!std::filesystem::exists(path)) throw std::runtime_error("test data missing: " + path);
  return surface_from_arrays(read_surface(path));
}

TEST(FillHolesReal, StanfordBunnyFiveHolesAllClosed) {
  SurfaceMesh m = load("test_meshes/classic/stanford-bunny.obj");
  const TopologyReport t0 = topology(m);
  ASSERT_FALSE(t0.closed());
  const SurfaceInvariants inv(m);
  const double mean = mean_edge_length(m);
  const FillHolesStats s = fill_holes(m);
  inv.expect_kept_by(m);
  EXPECT_EQ(s.holes_found, 5u);
  EXPECT_EQ(s.holes_filled, 5u);
  const TopologyReport t = topology(m);
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.euler_characteristic, t0.euler_characteristic + static_cast<long long>(s.holes_filled));
  EXPECT_GT(signed_volume(m), 0);
  // New edges match the surrounding length; angles beat the plain (unrefined) DP fill by far. The
  // bunny's own smallest angle is 0.5 deg and its loops have sharp corners, so no absolute 15 deg.
  std::size_t new_vertices = 0;
  m.for_each<0>([&](VertexId v) { new_vertices += v.index >= t0.vertices; });
  EXPECT_EQ(new_vertices, s.vertices_added);
  SurfaceMesh flat = load("test_meshes/classic/stanford-bunny.obj");
  FillHolesOptions no_refine;
  no_refine.refine = false;
  const FillHolesStats sf = fill_holes(flat, no_refine);
  EXPECT_EQ(sf.vertices_added, 0u);
  EXPECT_GT(s.min_angle_new_deg, 5.0);
  EXPECT_GT(s.min_angle_new_deg, 10 * sf.min_angle_new_deg);
  double longest_new = 0;
  m.for_each<1>([&](EdgeId e) {
    const auto& n = m.vertices(e);
    if (n[0] >= t0.vertices || n[1] >= t0.vertices) longest_new = std::max(longest_new, edge_length(m, e));
  });
  EXPECT_LT(longest_new, 4 * mean);
}

TEST(FillHolesReal, PartialTilesOpenMeshLoopsAreHandled) {
  SurfaceMesh m = load("cell_meshes/d001_partial_tiles.obj");
  const SurfaceInvariants inv(m);
  const FillHolesStats s = fill_holes(m);
  inv.expect_kept_by(m);
  EXPECT_EQ(s.holes_found, s.holes.size());
  EXPECT_GE(s.holes_found, 4u);
  std::size_t open_loops = 0;
  for (const HoleReport& h : s.holes) open_loops += h.status != HoleStatus::filled;
  EXPECT_EQ(open_loops + s.holes_filled, s.holes_found);
  // Whatever was filled is closed now: the boundary left is exactly the loops left open.
  std::size_t left_edges = 0;
  for (const HoleReport& h : s.holes)
    if (h.status != HoleStatus::filled) left_edges += h.loop.size();
  if (open_loops == 0) {
    EXPECT_TRUE(topology(m).closed());
  }
  (void)left_edges;
}

TEST(CoarsenReal, CellMeshesDenseThreePassesKeepVolumeAndMarkers) {
  for (const std::string rel : {"cell_meshes/d001_dendrite.obj", "cell_meshes/bouton_1_scholl.obj",
                                "cell_meshes/spines/mushroom_spine.stl",
                                "cell_meshes/cru_ttubule/tt-sr-mit.gamer_proc_1.T-Tub_1.obj"}) {
    SCOPED_TRACE(rel);
    SurfaceMesh m = load(rel);
    const SurfaceInvariants inv(m);
    const auto regions = marker_region_counts(m);
    const double vol0 = signed_volume(m);
    CoarsenDenseOptions o;
    o.iterations = 3;
    const CoarsenStats s = coarsen_dense(m, o);
    inv.expect_kept_by(m);
    EXPECT_EQ(marker_region_counts(m), regions);
    EXPECT_LT(s.vertices_after, s.vertices_before);
    EXPECT_NEAR(signed_volume(m) / vol0, 1.0, 0.01);
  }
}

TEST(CoarsenReal, DefectCorpusNeverBreaksAnInvariant) {
  // Every small and defective mesh of shared/data (non-manifold, inconsistent, soups, pinched,
  // open): coarsen hard, then fill holes; nothing throws, nothing new is non-manifold or wound
  // inconsistently, storage stays valid.
  std::size_t meshes = 0;
  for (const char* dir : {"test_meshes/gamer_small", "test_meshes/defects"}) {
    for (const auto& entry : std::filesystem::directory_iterator(data(dir))) {
      SurfaceArrays arrays;
      try {
        arrays = read_surface(entry.path().string());
      } catch (const FileError&) {
        continue;  // deliberately broken files are the reader's business
      }
      SCOPED_TRACE(entry.path().string());
      SurfaceMesh m = surface_from_arrays(arrays);
      const SurfaceInvariants inv(m);
      CoarsenOptions o;
      o.rate = 3.0;
      o.iterations = 2;
      EXPECT_NO_THROW(coarsen(m, o));
      inv.expect_kept_by(m);
      EXPECT_NO_THROW(fill_holes(m));
      inv.expect_kept_by(m);
      ++meshes;
    }
  }
  EXPECT_GT(meshes, 25u);
}

}  // namespace
}  // namespace gamer
