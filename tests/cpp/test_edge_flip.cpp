// flip_edge / flip_edges / dihedral_angle_degrees: the flip rules on hand-built quads, and the pass
// invariants (independence, topology, markers, threads) on generated meshes.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <set>

#include "gamer/conditioning/edge_flip.h"
#include "gamer/conditioning/smooth.h"
#include "gamer/mesh/geometry.h"
#include "gamer/mesh/primitives.h"
#include "mesh_checks.h"

using namespace gamer;
using namespace gamer::testing;

namespace {

// Two faces (a, b, p) = (0, 1, 2) and (b, a, n) = (1, 0, 3) sharing edge (0, 1).
SurfaceMesh quad(const Vec3& a, const Vec3& b, const Vec3& p, const Vec3& n, int m1 = 0, int m2 = 0) {
  SurfaceArrays s;
  s.vertices = {a, b, p, n};
  s.faces = {{0, 1, 2}, {1, 0, 3}};
  s.markers = {m1, m2};
  return surface_from_arrays(s);
}

std::set<std::array<Index, 2>> edge_set(const SurfaceMesh& m) {
  std::set<std::array<Index, 2>> s;
  m.for_each<1>([&](EdgeId e) { s.insert(m.vertices(e)); });
  return s;
}

// A noisy sphere with centroid-split faces: many flips are worth doing.
SurfaceMesh irregular_sphere(unsigned seed = 1) {
  return surface_from_arrays(centroid_split(noisy_sphere(3, 0.02, seed), 3));
}

// Sum over vertices of (valence - 6)^2 (closed meshes).
long valence_excess(const SurfaceMesh& m) {
  long e = 0;
  m.for_each<0>([&](VertexId v) {
    const long d = long(m.up_count(v)) - 6;
    e += d * d;
  });
  return e;
}

}  // namespace

TEST(EdgeFlip, FlipEdgeReplacesTheDiagonalKeepingOrientationAndMarker) {
  SurfaceMesh m = quad(Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(1, 0, 0), 5, 5);
  ASSERT_GT(signed_volume(m) * 0 + face_area_vector(m, FaceId(0)).z(), 0);
  const EdgeId e = m.find<1>({0, 1});
  const EdgeId got = flip_edge(m, e);
  ASSERT_TRUE(got.valid());
  EXPECT_EQ(m.vertices(got), (std::array<Index, 2>{2, 3}));
  EXPECT_FALSE(m.find<1>({0, 1}).valid());
  EXPECT_NO_THROW(m.validate());
  EXPECT_EQ(m.size<2>(), 2u);
  m.for_each<2>([&](FaceId f) {
    EXPECT_EQ(m.data(f).marker, 5);
    EXPECT_GT(face_area_vector(m, f).z(), 0) << "face " << f.index << " lost its orientation";
  });
  EXPECT_EQ(m.orientation().inconsistent_facets, 0u);
}

TEST(EdgeFlip, FlipEdgeRefusesWhatWouldBreakTopologyOrMarkers) {
  // Different markers: an interface is never crossed.
  SurfaceMesh m = quad(Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(1, 0, 0), 1, 2);
  const SurfaceMesh before = m;
  EXPECT_FALSE(flip_edge(m, m.find<1>({0, 1})).valid());
  EXPECT_TRUE(same_arrays(m, before));
  // A boundary edge has one face.
  EXPECT_FALSE(flip_edge(m, m.find<1>({0, 2})).valid());
  // Tetrahedron: the other diagonal of every quad already exists.
  SurfaceArrays t;
  t.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  t.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  SurfaceMesh tet = surface_from_arrays(t);
  const SurfaceMesh tet0 = tet;
  tet.for_each<1>([&](EdgeId e) { EXPECT_FALSE(flip_edge(tet, e).valid()); });
  EXPECT_TRUE(same_arrays(tet, tet0));
  // Inconsistently oriented faces.
  SurfaceArrays bad;
  bad.vertices = {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(1, 0, 0)};
  bad.faces = {{0, 1, 2}, {0, 1, 3}};
  SurfaceMesh b = surface_from_arrays(bad);
  EXPECT_FALSE(flip_edge(b, b.find<1>({0, 1})).valid());
  // An edge that does not exist is an error.
  EXPECT_THROW(flip_edge(b, EdgeId(999)), MeshError);
}

TEST(EdgeFlip, DihedralAngleIsInDegrees) {
  // Roof: faces with normals (0, 1, 1) and (0, -1, 1): 90 degrees apart.
  const SurfaceMesh roof = quad(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, 0.5, -0.5), Vec3(0, -0.5, -0.5));
  EXPECT_NEAR(dihedral_angle_degrees(roof, roof.find<1>({0, 1})), 90.0, 1e-12);
  const SurfaceMesh flat = quad(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, 0.5, 0), Vec3(0, -0.5, 0));
  EXPECT_NEAR(dihedral_angle_degrees(flat, flat.find<1>({0, 1})), 0.0, 1e-12);
  try {
    dihedral_angle_degrees(flat, flat.find<1>({0, 2}));
    ADD_FAILURE() << "no error for a boundary edge";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("has 1 faces"), std::string::npos) << e.what();
  }
}

TEST(EdgeFlip, PassRaisesTheMinimumAngleOfAThinQuad) {
  // Long diagonal (0,1) of a rhombus: the short one is better (26.6 -> 53.1 degrees).
  SurfaceMesh m = quad(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, 0.5, 0), Vec3(0, -0.5, 0));
  const AngleRange before = angle_range_degrees(m);
  const EdgeFlipStats st = flip_edges(m);
  EXPECT_EQ(st.flipped, 1u);
  EXPECT_TRUE(m.find<1>({2, 3}).valid());
  EXPECT_NEAR(before.min, std::atan(0.5) * 180 / M_PI, 1e-9);
  EXPECT_NEAR(angle_range_degrees(m).min, 2 * std::atan(0.5) * 180 / M_PI, 1e-9);
  // A second pass finds nothing to do: the reverse flip has the opposite score.
  EXPECT_EQ(flip_edges(m).flipped, 0u);
}

TEST(EdgeFlip, NeverFoldsANonConvexQuad) {
  // The quad a-n-b-p is reflex at a: the other diagonal lies outside and would fold a face.
  SurfaceMesh m = quad(Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(-1, 1, 0), Vec3(-1, -1, 0));
  const SurfaceMesh before = m;
  EXPECT_EQ(flip_edges(m).flipped, 0u);
  EXPECT_TRUE(same_arrays(m, before));
}

TEST(EdgeFlip, PreserveRidgesComparesDegrees) {
  // The roof flip is favourable (35.3 -> 48.2 degrees and a smaller area), but its edge is a 90 degree ridge.
  const SurfaceMesh roof = quad(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, 0.5, -0.5), Vec3(0, -0.5, -0.5));
  auto flips = [&](bool preserve, double angle) {
    SurfaceMesh m = roof;
    EdgeFlipOptions o;
    o.preserve_ridges = preserve;
    o.ridge_angle = angle;
    const EdgeFlipStats st = flip_edges(m, o);
    EXPECT_EQ(st.rejected_ridge, st.flipped ? 0u : (preserve ? 1u : 0u));
    return st.flipped;
  };
  EXPECT_EQ(flips(false, 60), 1u);
  EXPECT_EQ(flips(true, 60), 0u);
  EXPECT_EQ(flips(true, 89), 0u);
  EXPECT_EQ(flips(true, 91), 1u);
}

TEST(EdgeFlip, MaskLimitsFlipsToSelectedQuads) {
  SurfaceMesh m = quad(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, 0.5, 0), Vec3(0, -0.5, 0));
  std::vector<bool> mask = {true, true, true, false};
  EXPECT_EQ(flip_edges(m, {}, &mask).flipped, 0u);
  mask[3] = true;
  EXPECT_EQ(flip_edges(m, {}, &mask).flipped, 1u);
  std::vector<bool> small = {true};
  EXPECT_THROW(flip_edges(m, {}, &small), InvalidArgument);
}

TEST(EdgeFlip, InvalidOptionsThrow) {
  SurfaceMesh m = quad(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, 0.5, 0), Vec3(0, -0.5, 0));
  const SurfaceMesh before = m;
  for (auto change : std::vector<std::function<void(EdgeFlipOptions&)>>{
           [](EdgeFlipOptions& o) { o.ridge_angle = -5; }, [](EdgeFlipOptions& o) { o.ridge_angle = 200; },
           [](EdgeFlipOptions& o) { o.valence_weight = -1; },
           [](EdgeFlipOptions& o) { o.valence_weight = INFINITY; },
           [](EdgeFlipOptions& o) { o.keep_min_angle = -1; }, [](EdgeFlipOptions& o) { o.max_area_growth = NAN; }}) {
    EdgeFlipOptions o;
    change(o);
    EXPECT_THROW(flip_edges(m, o), InvalidArgument);
    EXPECT_TRUE(same_arrays(m, before));
  }
}

TEST(EdgeFlip, PassIsIndependentTopologySafeAndThreadIndependent) {
  SurfaceMesh m = irregular_sphere();
  m.for_each<2>([&](FaceId f) { m.data(f).marker = corners(m, f)[0].x() > 0.3 ? 4 : 9; });
  const TopologySnapshot topo = snapshot(m);
  const auto counts = marker_counts(m);
  const auto before_edges = edge_set(m);
  const AngleRange a0 = angle_range_degrees(m);
  const long excess0 = valence_excess(m);
  SurfaceMesh other = m;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const EdgeFlipStats st = flip_edges(m);
  omp_set_num_threads(2);
  const EdgeFlipStats st2 = flip_edges(other);
  omp_set_num_threads(saved);
  EXPECT_TRUE(same_arrays(m, other));
  EXPECT_EQ(st.flipped, st2.flipped);
  ASSERT_GT(st.flipped, 20u);
  EXPECT_LE(st.flipped, st.candidates);
  expect_topology_kept(m, topo);
  EXPECT_EQ(marker_counts(m), counts);
  // A flip may lower a local minimum angle only down to keep_min_angle (20), and only to balance valence.
  EXPECT_GE(angle_range_degrees(m).min, std::min(a0.min, 20.0));
  EXPECT_LT(valence_excess(m), excess0);
  // Every new edge (p, n) replaced an old edge (a, b) between two of its common neighbours; the
  // four-vertex sets of the flips are disjoint.
  const auto after_edges = edge_set(m);
  std::vector<std::array<Index, 2>> added;
  for (const auto& e : after_edges)
    if (!before_edges.count(e)) added.push_back(e);
  std::size_t removed = 0;
  for (const auto& e : before_edges) removed += !after_edges.count(e);
  EXPECT_EQ(added.size(), st.flipped);
  EXPECT_EQ(removed, st.flipped);
  std::set<Index> used;
  for (const auto& e : added) {
    for (Index v : e) EXPECT_TRUE(used.insert(v).second) << "vertex " << v << " in two flips";
    // Its two faces give the old diagonal's ends.
    const auto faces = m.up(m.find<1>(e));
    ASSERT_EQ(faces.size(), 2u);
    for (FaceId f : faces)
      for (Index v : m.vertices(f))
        if (v != e[0] && v != e[1]) {
          EXPECT_TRUE(used.insert(v).second) << "vertex " << v << " in two flips";
        }
  }
}

TEST(EdgeFlip, SmoothingWithFlipsIsThreadIndependent) {
  const SurfaceMesh input = irregular_sphere(3);
  SurfaceMesh a = input, b = input;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const SmoothStats sa = smooth_surface(a);
  omp_set_num_threads(2);
  const SmoothStats sb = smooth_surface(b);
  omp_set_num_threads(saved);
  EXPECT_GT(sa.flips, 20u);
  EXPECT_EQ(sa.flips, sb.flips);
  EXPECT_TRUE(same_arrays(a, b));
  EXPECT_GT(sa.min_angle_after, sa.min_angle_before);
}

TEST(EdgeFlip, RescueFlipOfASliverIsNotBlockedByValence) {
  // Thin rhombus a-b-p-n (long diagonal a-b, smallest angle atan(0.2) = 11.3 degrees) whose p and n
  // already have valence 7 (a fan of five triangles each) and a, b valence 5 on the border: the flip
  // to p-n (smallest angle 2 atan(0.2) = 22.6) raises the valence excess by 4 units, which at
  // valence_weight 5 costs 20 degrees, more than it gains. Slivers go first: it is flipped anyway.
  SurfaceArrays s;
  s.vertices = {Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, 0.2, 0), Vec3(0, -0.2, 0)};
  for (int i = 1; i <= 5; ++i) s.vertices.push_back(Vec3(std::cos(i * M_PI / 6), 0.2 + std::sin(i * M_PI / 6), 0));
  for (int i = 1; i <= 5; ++i) s.vertices.push_back(Vec3(-std::cos(i * M_PI / 6), -0.2 - std::sin(i * M_PI / 6), 0));
  s.faces = {{0, 1, 2}, {1, 0, 3}, {2, 1, 4}, {2, 8, 0}, {3, 0, 9}, {3, 13, 1}};
  for (Index i = 4; i < 8; ++i) s.faces.push_back({2, i, i + 1});
  for (Index i = 9; i < 13; ++i) s.faces.push_back({3, i, i + 1});
  SurfaceMesh m = surface_from_arrays(s);
  ASSERT_EQ(m.up_count(VertexId(2)), 7u);
  ASSERT_EQ(m.orientation().inconsistent_facets, 0u);
  EdgeFlipOptions o;
  o.valence_weight = 5;
  const EdgeFlipStats st = flip_edges(m, o);
  EXPECT_EQ(st.flipped, 1u);
  EXPECT_TRUE(m.find<1>({2, 3}).valid());
  EXPECT_NEAR(angle_range_degrees(m).min, 2 * std::atan(0.2) * 180 / M_PI, 1e-9);
  // Above keep_min_angle the valence term still counts: at 10 degrees nothing is rescued.
  SurfaceMesh kept = surface_from_arrays(s);
  o.keep_min_angle = 10;
  EXPECT_EQ(flip_edges(kept, o).flipped, 0u);
}
