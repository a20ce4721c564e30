#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>

#include "gamer/error.h"
#include "gamer/volumes/contour.h"
#include "molecule_mesh_checks.h"

using namespace gamer;
using gamer::testing::is_closed_oriented_manifold;
using gamer::testing::smallest_angle_deg;
using gamer::testing::volume_of;

namespace {
ScalarGrid sphere_field(double r, double h, Vec3 centre) {
  ScalarGrid g;
  const int n = int(std::ceil(2 * (r + 2 * h) / h)) + 1;
  g.dims = {n, n + 1, n + 2};  // not a cube on purpose
  g.spacing = Vec3(h, h, h);
  g.origin = centre - Vec3(r + 2 * h, r + 2 * h, r + 2 * h);
  g.values.resize(g.size());
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) g.values[g.index(i, j, k)] = float(r - (g.position(i, j, k) - centre).norm());
  return g;
}
}  // namespace

TEST(Contour, SphereDistanceVolumeWithinOnePercent) {
  const double r = 5.0;
  ContourStats st;
  auto s = contour_grid(sphere_field(r, 0.5, Vec3(1.3, -2.0, 0.7)), {}, &st);
  EXPECT_TRUE(is_closed_oriented_manifold(s));
  const double exact = 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(volume_of(s), exact, 0.01 * exact);
  EXPECT_EQ(st.components, 1);
  EXPECT_EQ(st.vertices, s.vertices.size());
  // Euler characteristic of a sphere: V - E + F = 2, E = 3F/2.
  EXPECT_EQ(long(s.vertices.size()) - long(s.faces.size()) / 2, 2);
  for (const auto& v : s.vertices) EXPECT_NEAR((v - Vec3(1.3, -2.0, 0.7)).norm(), r, 0.1);
}

TEST(Contour, InsideBelowFlipsClassification) {
  auto g = sphere_field(3.0, 0.5, Vec3::Zero());
  for (auto& v : g.values) v = -v;
  ContourOptions o;
  o.inside_above = false;
  auto s = contour_grid(g, o);
  EXPECT_TRUE(is_closed_oriented_manifold(s));
  EXPECT_NEAR(volume_of(s), 4.0 / 3.0 * M_PI * 27, 0.02 * 4.0 / 3.0 * M_PI * 27);
}

TEST(Contour, TorusGenusOne) {
  ScalarGrid g;
  const double h = 0.25, R = 3, r = 1;
  g.dims = {40, 40, 20};
  g.spacing = Vec3(h, h, h);
  g.origin = Vec3(-5, -5, -2.5);
  g.values.resize(g.size());
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i) {
        Vec3 p = g.position(i, j, k);
        const double q = std::hypot(p.x(), p.y()) - R;
        g.values[g.index(i, j, k)] = float(r - std::hypot(q, p.z()));
      }
  auto s = contour_grid(g);
  EXPECT_TRUE(is_closed_oriented_manifold(s));
  EXPECT_EQ(long(s.vertices.size()) - long(s.faces.size()) / 2, 0);  // chi = 0
  EXPECT_NEAR(volume_of(s), 2 * M_PI * M_PI * R * r * r, 0.02 * 2 * M_PI * M_PI * R * r * r);
}

// Random noise is the worst case for ambiguity: every component must still be closed and manifold.
TEST(Contour, RandomFieldsAreClosedManifoldAndIndependentOfThreads) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    ScalarGrid g;
    g.dims = {13, 9, 11};
    g.values.resize(g.size());
    std::uniform_int_distribution<int> u(0, 4);
    // Small integer values: many samples equal the isovalue 2 exactly.
    for (auto& v : g.values) v = float(u(rng));
    ContourOptions o;
    o.isovalue = 2.0;
    omp_set_num_threads(1);
    auto s1 = contour_grid(g, o);
    omp_set_num_threads(2);
    ContourStats st;
    auto s2 = contour_grid(g, o, &st);
    EXPECT_TRUE(is_closed_oriented_manifold(s2)) << "trial " << trial;
    EXPECT_GT(volume_of(s2), 0);
    ASSERT_EQ(s1.faces, s2.faces);
    ASSERT_EQ(s1.vertices.size(), s2.vertices.size());
    for (std::size_t i = 0; i < s1.vertices.size(); ++i) EXPECT_EQ(s1.vertices[i], s2.vertices[i]);
    std::size_t inside = 0;
    for (auto v : g.values) inside += v >= 2.0f;
    EXPECT_EQ(st.inside_samples, inside);
  }
}

TEST(Contour, SurfaceTouchingTheBorderIsClosed) {
  ScalarGrid g;
  g.dims = {4, 5, 6};
  g.values.assign(g.size(), 1.0f);
  auto s = contour_grid(g, ContourOptions{0.5, true});
  EXPECT_TRUE(is_closed_oriented_manifold(s));
  // Closed half a spacing beyond the samples: inside the box 4 x 5 x 6 (its edges are cut by the
  // tetrahedra), outside the box of the samples themselves 3 x 4 x 5.
  EXPECT_LT(volume_of(s), 4.0 * 5 * 6);
  EXPECT_GT(volume_of(s), 0.9 * 4.0 * 5 * 6);
  for (const auto& v : s.vertices)
    EXPECT_TRUE(v.x() == -0.5 || v.x() == 3.5 || v.y() == -0.5 || v.y() == 4.5 || v.z() == -0.5 || v.z() == 5.5);
  g.values.assign(g.size(), 0.0f);
  EXPECT_TRUE(contour_grid(g, ContourOptions{0.5, true}).faces.empty());
}

TEST(Contour, MaskVolumeMatchesVoxelCount) {
  Grid3<std::uint8_t> m;
  m.dims = {30, 30, 30};
  m.spacing = Vec3(0.5, 0.5, 2.0);
  m.values.assign(m.size(), 0);
  std::size_t count = 0;
  for (int k = 0; k < 30; ++k)
    for (int j = 0; j < 30; ++j)
      for (int i = 0; i < 30; ++i) {
        const double d = std::hypot(i - 14.5, j - 14.5, k - 14.5);
        if (d < 12) {
          m.values[m.index(i, j, k)] = 1;
          ++count;
        }
      }
  ContourStats st;
  auto s = contour_mask(m, &st);
  EXPECT_TRUE(is_closed_oriented_manifold(s));
  const double expected = count * 0.5 * 0.5 * 2.0;
  EXPECT_NEAR(volume_of(s), expected, 0.03 * expected);
  EXPECT_EQ(st.inside_samples, count);
}

TEST(Contour, RejectsMalformedGrids) {
  ScalarGrid g;
  g.dims = {2, 2, 2};
  g.values.resize(7);
  try {
    contour_grid(g);
    FAIL();
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("expected nx*ny*nz = 8"), std::string::npos) << e.what();
  }
  g.values.resize(8);
  g.spacing = Vec3(1, 0, 1);
  EXPECT_THROW(contour_grid(g), MeshError);
  g.spacing = Vec3(1, 1, 1);
  g.dims = {0, 2, 2};
  EXPECT_THROW(contour_grid(g), MeshError);
  g.dims = {2, 2, 2};
  EXPECT_THROW(contour_grid(g, ContourOptions{NAN, true}), InvalidArgument);
  for (double margin : {-0.01, 0.5, double(NAN)}) {
    ContourOptions o;
    o.edge_margin = margin;
    try {
      contour_grid(g, o);
      FAIL() << margin;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("edge_margin must be in [0, 0.5)"), std::string::npos) << e.what();
    }
  }
}

// edge_margin keeps every vertex at least that fraction of the spacing from every sample: on an
// axis edge the distance to its nearer end is t h >= m h, on a face or body diagonal more, and every
// other sample is farther than the edge's ends. It moves a vertex along its edge only, by at most m
// times the longest lattice edge (the body diagonal, sqrt(3) h), so the triangles are the same and
// the volume changes by at most area x that. The exact crossings near samples make slivers.
TEST(Contour, EdgeMarginKeepsVerticesOffTheSamples) {
  const double r = 5.0, h = 0.5;
  const ScalarGrid g = sphere_field(r, h, Vec3(1.3, -2.0, 0.7));
  const SurfaceArrays exact = contour_grid(g);
  ContourOptions o;
  o.edge_margin = 0.25;
  const SurfaceArrays s = contour_grid(g, o);
  EXPECT_TRUE(is_closed_oriented_manifold(s));
  ASSERT_EQ(s.faces, exact.faces);
  ASSERT_EQ(s.vertices.size(), exact.vertices.size());
  double nearest = 1e9, shift = 0;
  for (std::size_t i = 0; i < s.vertices.size(); ++i) {
    const Eigen::Array3d f = ((s.vertices[i] - g.origin) / h).array();
    nearest = std::min(nearest, (f - f.round()).matrix().norm());
    shift = std::max(shift, (s.vertices[i] - exact.vertices[i]).norm());
  }
  EXPECT_GE(nearest, 0.25 - 1e-9);
  EXPECT_LE(shift, 0.25 * std::sqrt(3.0) * h + 1e-12);
  const double area = 4 * M_PI * r * r;
  EXPECT_LE(std::abs(volume_of(s) - volume_of(exact)), 1.05 * area * shift);
  EXPECT_GT(smallest_angle_deg(s), 2 * smallest_angle_deg(exact)) << smallest_angle_deg(exact);
}

// Three labels that touch (two boxes side by side and a third on top of both): each label's surface is
// closed, manifold and outward; the shared interfaces are the same triangles in both labels.
TEST(ContourLabels, TouchingLabelsConform) {
  LabelGrid g;
  g.dims = {12, 10, 10};
  g.spacing = Vec3(1.0, 1.5, 0.5);
  g.values.assign(g.size(), 0);
  std::map<int, std::size_t> count;
  for (int k = 1; k < 9; ++k)
    for (int j = 1; j < 9; ++j)
      for (int i = 1; i < 11; ++i) {
        int l = k >= 6 ? 7 : (i < 6 ? 2 : 5);
        if (k == 8 && i == 10) l = 0;
        g.values[g.index(i, j, k)] = l;
        if (l) count[l]++;
      }
  LabelContourStats st;
  auto all = contour_labels(g, &st);
  EXPECT_EQ(all.labels, (std::vector<int>{2, 5, 7}));
  EXPECT_GT(st.junction_tets, 0u);
  ASSERT_EQ(all.face_labels.size(), all.surface.faces.size());
  for (auto pr : all.face_labels) EXPECT_GT(pr[0], pr[1]);
  std::map<int, SurfaceArrays> per;
  double total = 0;
  for (int l : all.labels) {
    per[l] = label_surface(all, l);
    EXPECT_TRUE(is_closed_oriented_manifold(per[l])) << "label " << l;
    const double vol = volume_of(per[l]);
    total += vol;
    EXPECT_GT(vol, 0) << "label " << l;
  }
  // The label volumes add up to about the volume of the union (they differ only at triple lines with
  // the background, where the label surfaces go through face centroids) and to the voxel count.
  Grid3<std::uint8_t> m;
  m.dims = g.dims;
  m.spacing = g.spacing;
  m.values.resize(g.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < g.size(); ++i) n += (m.values[i] = g.values[i] != 0);
  auto un = contour_mask(m);
  EXPECT_NEAR(total, volume_of(un), 0.01 * total);
  EXPECT_NEAR(total, n * 0.75, 0.1 * n * 0.75);
  // Interface 2|5 seen from both sides: same triangles (positions), opposite orientation.
  auto tris = [](const SurfaceArrays& s, int other, bool flip) {
    std::multiset<std::array<double, 9>> out;
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
      if (s.markers[f] != other) continue;
      auto t = s.faces[f];
      if (flip) std::swap(t[1], t[2]);
      // rotate so the smallest vertex position comes first (orientation kept)
      std::array<std::array<double, 3>, 3> p;
      for (int k = 0; k < 3; ++k) p[k] = {s.vertices[t[k]].x(), s.vertices[t[k]].y(), s.vertices[t[k]].z()};
      int first = int(std::min_element(p.begin(), p.end()) - p.begin());
      std::array<double, 9> key;
      for (int k = 0; k < 3; ++k)
        for (int q = 0; q < 3; ++q) key[3 * k + q] = p[(first + k) % 3][q];
      out.insert(key);
    }
    return out;
  };
  for (auto [a, b] : std::vector<std::pair<int, int>>{{2, 5}, {2, 7}, {5, 7}}) {
    auto ta = tris(per[a], b, false), tb = tris(per[b], a, true);
    EXPECT_FALSE(ta.empty());
    EXPECT_EQ(ta, tb) << a << "|" << b;
  }
}

TEST(ContourLabels, RandomLabelsEveryLabelClosed) {
  std::mt19937 rng(3);
  LabelGrid g;
  g.dims = {9, 8, 7};
  g.values.resize(g.size());
  std::uniform_int_distribution<int> u(0, 3);
  for (auto& v : g.values) v = u(rng);
  auto all = contour_labels(g);
  for (int l : all.labels) EXPECT_TRUE(is_closed_oriented_manifold(label_surface(all, l))) << l;
}
