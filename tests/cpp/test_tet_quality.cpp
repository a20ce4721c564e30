// Tet quality report: values on tets with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "gamer/error.h"
#include "gamer/tetrahedralization/tet_quality.h"

using namespace gamer;

namespace {
TetArrays one_tet(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  TetArrays m;
  m.vertices = {a, b, c, d};
  m.cells = {{0, 1, 2, 3}};
  return m;
}
}  // namespace

TEST(TetQuality, RegularTetrahedron) {
  const auto r = tet_quality(one_tet({1, 1, 1}, {-1, 1, -1}, {1, -1, -1}, {-1, -1, 1}));
  const double dihedral = std::acos(1.0 / 3.0) * 180.0 / M_PI;  // 70.53 degrees
  EXPECT_NEAR(r.min_dihedral, dihedral, 1e-9);
  EXPECT_NEAR(r.max_dihedral, dihedral, 1e-9);
  EXPECT_NEAR(r.min_radius_edge, std::sqrt(6.0) / 4.0, 1e-12);
  EXPECT_NEAR(r.min_radius_ratio, 1.0, 1e-12);
  EXPECT_NEAR(r.total_volume, 8.0 / 3.0, 1e-12);  // cube of side 2 minus 4 corners of 4/3
  EXPECT_EQ(r.num_slivers, 0u);
  EXPECT_EQ(r.dihedral_histogram[7], 6u);
}

TEST(TetQuality, CornerTetAndInverted) {
  // Corner of the unit cube: dihedral angles 90 (x3) and acos(1/sqrt(3)) = 54.7 (x3) at the far edges,
  // circumradius sqrt(3)/2, shortest edge 1.
  auto m = one_tet({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});
  auto r = tet_quality(m);
  EXPECT_NEAR(r.max_dihedral, 90.0, 1e-9);
  EXPECT_NEAR(r.min_dihedral, std::acos(1.0 / std::sqrt(3.0)) * 180.0 / M_PI, 1e-9);
  EXPECT_NEAR(r.max_radius_edge, std::sqrt(3.0) / 2.0, 1e-12);
  EXPECT_EQ(r.num_inverted, 0u);
  std::swap(m.cells[0][2], m.cells[0][3]);
  r = tet_quality(m);
  EXPECT_EQ(r.num_inverted, 1u);
  EXPECT_NEAR(r.total_volume, -1.0 / 6.0, 1e-15);
  EXPECT_NEAR(r.max_dihedral, 90.0, 1e-9);  // angles do not depend on orientation
}

TEST(TetQuality, SliverVersusNeedle) {
  // Sliver: four points near a circle, slightly lifted: tiny dihedral angle, small radius-edge ratio.
  auto r = tet_quality(one_tet({1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0.02}));
  EXPECT_LT(r.min_dihedral, 5.0);
  EXPECT_LT(r.max_radius_edge, 2.0);
  EXPECT_EQ(r.num_slivers, 1u);
  // Needle: one very short edge: large radius-edge ratio, not a sliver by the definition.
  r = tet_quality(one_tet({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.001, 0.001, 0.001}));
  EXPECT_GT(r.max_radius_edge, 2.0);
  EXPECT_EQ(r.num_slivers, 0u);
}

TEST(TetQuality, HistogramsAndPerCell) {
  TetArrays m = one_tet({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});
  m.vertices.push_back({0, 0, 2});
  m.cells.push_back({0, 1, 2, 4});  // twice the volume
  TetQualityOptions o;
  o.volume_bins = 4;
  o.per_cell = true;
  const auto r = tet_quality(m, o);
  ASSERT_EQ(r.volume_bin_edges.size(), 5u);
  EXPECT_DOUBLE_EQ(r.volume_bin_edges.front(), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(r.volume_bin_edges.back(), 2.0 / 6.0);
  EXPECT_EQ(r.volume_histogram, (std::vector<std::size_t>{1, 0, 0, 1}));
  ASSERT_EQ(r.cell_volume.size(), 2u);
  EXPECT_NEAR(r.cell_volume[1], 1.0 / 3.0, 1e-15);
  m.cells.push_back({0, 1, 2, 9});
  EXPECT_THROW(tet_quality(m), MeshError);
}
