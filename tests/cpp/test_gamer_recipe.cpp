// GAMer 2's protein tutorial recipe (gamer_recipe.h) on our SES of 2JHO at the 1 A grid, held to
// what GAMer 2 reaches with the same recipe on its own molsurf surface (issue 21: 10,963 vertices,
// smallest angle 17.9 degrees, largest 134.8, no face below 15 degrees, volume -0.33 %; the targets
// round them to 18, 135, 0, 11,000 and 0.3 %), with no self-intersection (conditioning must not make
// one: the raw SES has none) and its topology kept. bench_gamer_recipe prints the same at 0.5 A and 1 A.
#include <gtest/gtest.h>

#include <cmath>

#include "gamer/analysis/intersections.h"
#include "gamer/conditioning/smooth.h"
#include "gamer/mesh/geometry.h"
#include "gamer/molecules/molecular_surface.h"
#include "gamer/molecules/molecule.h"
#include "gamer_recipe.h"
#include "mesh_checks.h"
#include "test_data.h"

using namespace gamer;

TEST(GamerRecipe, TwoJhoAtOneAngstromReachesGamersQuality) {
  Molecule mol = read_pdb(gamer::testing::data_dir() + "/proteins/2jho.pdb");
  assign_radii(mol);
  MolecularSurfaceOptions o;
  o.spacing = 1.0;
  SurfaceMesh m = surface_from_arrays(molecular_surface(mol, o));
  ASSERT_TRUE(self_intersections(m).empty());
  const double volume = signed_volume(m);
  const gamer::testing::TopologySnapshot topo = gamer::testing::snapshot(m);
  gamer::testing::run_gamer_recipe(m);
  const AngleRange a = angle_range_degrees(m);
  EXPECT_GE(a.min, 18.0);
  EXPECT_LE(a.max, 135.0);
  EXPECT_EQ(small_angle_faces(m).below, 0u);
  EXPECT_LE(m.size<0>(), 11000u);
  EXPECT_LE(std::abs(signed_volume(m) / volume - 1), 0.003);
  EXPECT_TRUE(self_intersections(m).empty());
  gamer::testing::expect_topology_kept(m, topo);
}
