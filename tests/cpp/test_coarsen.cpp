// coarsen / coarsen_dense / coarsen_flat: what is removed, what is kept and why, invariants.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <set>

#include "gamer/conditioning/coarsen.h"
#include "gamer/mesh/geometry.h"
#include "gamer/mesh/primitives.h"
#include "mesh_checks.h"

namespace gamer {
namespace {

using testing::marker_region_counts;
using testing::SurfaceInvariants;

SurfaceArrays join(const SurfaceArrays& a, const SurfaceArrays& b) {
  SurfaceArrays out = a;
  const Index off = static_cast<Index>(a.vertices.size());
  out.vertices.insert(out.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (Triangle t : b.faces) out.faces.push_back({t[0] + off, t[1] + off, t[2] + off});
  if (!a.markers.empty() || !b.markers.empty()) {
    out.markers = a.markers.empty() ? std::vector<int>(a.faces.size(), 0) : a.markers;
    auto mb = b.markers.empty() ? std::vector<int>(b.faces.size(), 0) : b.markers;
    out.markers.insert(out.markers.end(), mb.begin(), mb.end());
  }
  return out;
}

SurfaceArrays jittered_sphere(int level, double amount, unsigned seed) {
  SurfaceArrays s = icosphere(level);
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  for (Vec3& p : s.vertices) p *= 1.0 + amount * g(rng);
  return s;
}

KeepReason reason_of(const CoarsenStats& s, Index v) {
  for (std::size_t i = 0; i < s.kept.size(); ++i)
    if (s.kept[i] == v) return s.kept_reasons[i];
  ADD_FAILURE() << "vertex " << v << " not reported as kept";
  return KeepReason::masked;
}

TEST(CoarsenDense, RemovesTheDenseSphereAndNotTheSparseOne) {
  // A fine sphere (edges ~0.08) and a coarse one (edges ~0.3) in one mesh: the mean edge length
  // is near the fine one's, so only fine vertices satisfy (longest/mean)^10 < 1.6.
  const SurfaceArrays fine = icosphere(4), coarse = icosphere(2, 1.0, Vec3(5, 0, 0));
  SurfaceMesh mesh = surface_from_arrays(join(fine, coarse));
  const SurfaceInvariants inv(mesh);
  const double v_fine = 4.0 / 3 * M_PI;  // both approximate the unit sphere volume
  (void)v_fine;
  const CoarsenStats s = coarsen_dense(mesh);
  inv.expect_kept_by(mesh);
  const TopologyReport t = topology(mesh);
  EXPECT_TRUE(t.closed());
  EXPECT_TRUE(t.manifold());
  EXPECT_EQ(t.euler_characteristic, 4);  // two spheres
  std::size_t fine_left = 0;
  for (Index v = 0; v < fine.vertices.size(); ++v) fine_left += mesh.alive(VertexId(v));
  EXPECT_LT(fine_left, fine.vertices.size() * 8 / 10) << "the dense sphere lost less than 20 %";
  for (Index v = 0; v < coarse.vertices.size(); ++v) {
    const VertexId h(v + static_cast<Index>(fine.vertices.size()));
    ASSERT_TRUE(mesh.alive(h));
    EXPECT_EQ(position(mesh, h), coarse.vertices[v]);  // untouched, bit for bit
  }
  EXPECT_EQ(s.vertices_before, fine.vertices.size() + coarse.vertices.size());
  EXPECT_EQ(s.vertices_after, mesh.size<0>());
  ASSERT_EQ(s.removed_per_pass.size(), 1u);
  EXPECT_EQ(s.removed_per_pass[0], s.vertices_before - s.vertices_after);
  EXPECT_EQ(s.faces_before - s.faces_after, 2 * s.removed_per_pass[0]);  // closed: F = 2V - 2chi
  EXPECT_NEAR(s.min_angle_after_deg, testing::min_angle_deg_independent(mesh), 1e-6);
  EXPECT_GT(signed_volume(mesh), 0);
}

TEST(CoarsenDense, PassesAreIndependentSetsAndIterationsContinue) {
  SurfaceMesh mesh = surface_from_arrays(jittered_sphere(4, 0.002, 3));
  const SurfaceInvariants inv(mesh);
  const double vol0 = signed_volume(mesh);
  CoarsenDenseOptions o;
  o.rate = 1e6;  // every removable vertex qualifies
  o.iterations = 3;
  const CoarsenStats s = coarsen_dense(mesh, o);
  inv.expect_kept_by(mesh);
  ASSERT_EQ(s.removed_per_pass.size(), 3u);
  // An independent set of a closed triangulation has fewer than half the vertices (each removed
  // vertex has >= 3 kept neighbours), and each pass still finds some.
  std::size_t before = s.vertices_before;
  for (std::size_t r : s.removed_per_pass) {
    EXPECT_GT(r, 0u);
    EXPECT_LT(r, before / 2);
    before -= r;
  }
  EXPECT_EQ(before, mesh.size<0>());
  EXPECT_EQ(topology(mesh).euler_characteristic, 2);
  EXPECT_NEAR(signed_volume(mesh) / vol0, 1.0, 0.02);
  EXPECT_GT(s.min_angle_after_deg, 5.0);
}

TEST(CoarsenDense, VolumeOfAJitteredSphereStaysWithinOnePercent) {
  SurfaceMesh mesh = surface_from_arrays(jittered_sphere(5, 0.001, 11));
  const double vol0 = signed_volume(mesh);
  CoarsenDenseOptions o;
  o.iterations = 3;
  const CoarsenStats s = coarsen_dense(mesh, o);
  EXPECT_LT(s.vertices_after, s.vertices_before * 3 / 4);
  EXPECT_NEAR(signed_volume(mesh) / vol0, 1.0, 0.01);
  EXPECT_NO_THROW(mesh.validate());
}

TEST(CoarsenFlat, RemovesBoxSidesAndKeepsEdgesCornersAndTheSphere) {
  const SurfaceArrays b = box(Vec3(0, 0, 0), Vec3(1, 1, 1), 10), s = icosphere(3, 0.5, Vec3(3, 0, 0));
  SurfaceMesh mesh = surface_from_arrays(join(b, s));
  const SurfaceInvariants inv(mesh);
  const double vol_box = 1.0;
  CoarsenFlatOptions o;
  o.iterations = 3;
  const CoarsenStats st = coarsen_flat(mesh, o);
  inv.expect_kept_by(mesh);
  std::size_t box_left = 0;
  for (Index v = 0; v < b.vertices.size(); ++v) {
    const Vec3& p = b.vertices[v];
    int on = 0;
    for (int k = 0; k < 3; ++k) on += (p[k] == 0.0 || p[k] == 1.0);
    if (on >= 2) {  // box edge or corner: kept, not moved
      ASSERT_TRUE(mesh.alive(VertexId(v))) << v;
      EXPECT_EQ(position(mesh, VertexId(v)), p);
    }
    if (mesh.alive(VertexId(v))) {
      ++box_left;
      // Whatever moved stayed on its side.
      const Vec3& q = position(mesh, VertexId(v));
      int on_now = 0;
      for (int k = 0; k < 3; ++k) on_now += (std::abs(q[k]) < 1e-12 || std::abs(q[k] - 1.0) < 1e-12);
      EXPECT_GE(on_now, 1);
    }
  }
  // 6 x 81 side-interior vertices; those whose LST rings reach another side are not flat.
  EXPECT_LT(box_left, b.vertices.size() - 486 / 3);
  for (Index v = 0; v < s.vertices.size(); ++v) {
    const VertexId h(v + static_cast<Index>(b.vertices.size()));
    ASSERT_TRUE(mesh.alive(h));
    EXPECT_EQ(position(mesh, h), s.vertices[v]);
  }
  // The box part is still the unit cube.
  SurfaceMesh box_only = surface_from_arrays(b);
  double vol = 0;
  mesh.for_each<2>([&](FaceId f) {
    if (mesh.vertices(f)[0] < b.vertices.size()) {
      const auto p = corners(mesh, f);
      vol += p[0].dot(p[1].cross(p[2])) / 6;
    }
  });
  EXPECT_NEAR(vol, vol_box, 1e-12);
  EXPECT_EQ(st.vertices_before - st.vertices_after, b.vertices.size() - box_left);
}

TEST(Coarsen, MarkerRegionsStayOneRegionEachAndInterfacesAreKept) {
  SurfaceMesh mesh = surface_from_arrays(icosphere(4));
  // Three regions: z > 0.3, z < -0.3, the band between.
  mesh.for_each<2>([&](FaceId f) {
    const auto p = corners(mesh, f);
    const double z = (p[0] + p[1] + p[2]).z() / 3;
    mesh.data(f).marker = z > 0.3 ? 1 : (z < -0.3 ? 2 : 3);
  });
  const auto regions0 = marker_region_counts(mesh);
  ASSERT_EQ(regions0.size(), 3u);
  std::vector<Index> interface;
  std::vector<Vec3> interface_pos;
  mesh.for_each<0>([&](VertexId v) {
    std::set<int> ms;
    for (FaceId f : incident_faces(mesh, v)) ms.insert(mesh.data(f).marker);
    if (ms.size() > 1) {
      interface.push_back(v.index);
      interface_pos.push_back(position(mesh, v));
    }
  });
  const SurfaceInvariants inv(mesh);
  CoarsenDenseOptions o;
  o.rate = 1e6;
  o.iterations = 4;
  const CoarsenStats s = coarsen_dense(mesh, o);
  inv.expect_kept_by(mesh);
  EXPECT_EQ(marker_region_counts(mesh), regions0);  // each marker still exactly one region
  for (std::size_t i = 0; i < interface.size(); ++i) {
    ASSERT_TRUE(mesh.alive(VertexId(interface[i])));
    EXPECT_EQ(position(mesh, VertexId(interface[i])), interface_pos[i]);
    EXPECT_EQ(reason_of(s, interface[i]), KeepReason::marker_interface);
  }
  EXPECT_LT(s.vertices_after, s.vertices_before / 2);
}

TEST(Coarsen, MaskedVerticesAreUnchangedBitForBit) {
  SurfaceMesh mesh = surface_from_arrays(jittered_sphere(4, 0.003, 5));
  std::vector<bool> mask(mesh.capacity<0>());
  std::mt19937 rng(1);
  for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = (rng() % 2) == 0;
  std::vector<Vec3> before(mask.size());
  for (Index i = 0; i < mask.size(); ++i) before[i] = position(mesh, VertexId(i));
  CoarsenDenseOptions o;
  o.rate = 1e6;
  o.iterations = 2;
  const CoarsenStats s = coarsen_dense(mesh, o, &mask);
  EXPECT_GT(s.vertices_before, s.vertices_after);
  std::size_t masked_reported = 0;
  for (Index i = 0; i < mask.size(); ++i)
    if (!mask[i]) {
      ASSERT_TRUE(mesh.alive(VertexId(i)));
      EXPECT_EQ(std::memcmp(&before[i], &position(mesh, VertexId(i)), sizeof(Vec3)), 0);
      masked_reported += reason_of(s, i) == KeepReason::masked;
    }
  EXPECT_GT(masked_reported, 0u);
  EXPECT_NO_THROW(mesh.validate());
}

TEST(Coarsen, BoundaryAndNonManifoldVerticesAreKeptWithTheirReason) {
  // An open grid with a fin glued on one interior edge (3 faces on it).
  SurfaceArrays g = grid(8, 8);
  const Index a = 4 * 9 + 4, b = 4 * 9 + 5;  // interior edge (4,4)-(5,4)
  g.vertices.emplace_back(0.55, 0.5, 0.3);
  g.faces.push_back({a, b, static_cast<Index>(g.vertices.size() - 1)});
  SurfaceMesh mesh = surface_from_arrays(g);
  const SurfaceInvariants inv(mesh);
  CoarsenDenseOptions o;
  o.rate = 1e6;
  const CoarsenStats s = coarsen_dense(mesh, o);
  inv.expect_kept_by(mesh);
  EXPECT_EQ(topology(mesh).nonmanifold_edges.size(), 1u);
  EXPECT_EQ(reason_of(s, a), KeepReason::nonmanifold);
  EXPECT_EQ(reason_of(s, b), KeepReason::nonmanifold);
  for (Index corner : {0u, 8u, 80u, 72u}) EXPECT_EQ(reason_of(s, corner), KeepReason::boundary);
  for (int i = 0; i <= 8; ++i) EXPECT_TRUE(mesh.alive(VertexId(static_cast<Index>(i))));  // bottom row
  EXPECT_GT(s.vertices_before, s.vertices_after);
}

TEST(Coarsen, TetrahedronHasNoValidTriangulationAndStaysIntact) {
  SurfaceArrays t;
  t.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  t.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  SurfaceMesh mesh = surface_from_arrays(t);
  CoarsenDenseOptions o;
  o.rate = 1e6;
  const CoarsenStats s = coarsen_dense(mesh, o);
  EXPECT_EQ(mesh.size<0>(), 4u);
  EXPECT_EQ(mesh.size<2>(), 4u);
  ASSERT_EQ(s.kept.size(), 4u);
  for (KeepReason r : s.kept_reasons) EXPECT_EQ(r, KeepReason::no_valid_triangulation);
  EXPECT_NO_THROW(mesh.validate());
}

TEST(Coarsen, InconsistentOrientationIsReportedNotBroken) {
  SurfaceArrays s = icosphere(2);
  std::swap(s.faces[0][1], s.faces[0][2]);  // one flipped face
  SurfaceMesh mesh = surface_from_arrays(s);
  CoarsenDenseOptions o;
  o.rate = 1e6;
  const CoarsenStats st = coarsen_dense(mesh, o);
  for (Index v : s.faces[0]) {
    ASSERT_TRUE(mesh.alive(VertexId(v)));
    EXPECT_EQ(reason_of(st, v), KeepReason::inconsistent_orientation);
  }
  EXPECT_NO_THROW(mesh.validate());
  EXPECT_LE(topology(mesh).inconsistent_edges.size(), 3u);
}

TEST(Coarsen, SameInputSameOutput) {
  const SurfaceArrays in = jittered_sphere(4, 0.01, 9);
  SurfaceMesh a = surface_from_arrays(in), b = surface_from_arrays(in);
  CoarsenOptions o;
  o.iterations = 2;
  coarsen(a, o);
  coarsen(b, o);
  const SurfaceArrays ra = to_arrays(a), rb = to_arrays(b);
  EXPECT_EQ(ra.faces, rb.faces);
  EXPECT_EQ(ra.vertices, rb.vertices);
}

TEST(Coarsen, CancelLeavesTheMeshUnchanged) {
  SurfaceMesh mesh = surface_from_arrays(jittered_sphere(3, 0.01, 2));
  const SurfaceArrays before = to_arrays(mesh);
  CoarsenDenseOptions o;
  o.rate = 1e6;
  o.iterations = 3;
  int calls = 0;
  o.progress = [&](double, const std::string&) { return ++calls < 2; };  // cancel at pass 2
  EXPECT_THROW(coarsen_dense(mesh, o), Cancelled);
  const SurfaceArrays after = to_arrays(mesh);
  EXPECT_EQ(after.faces, before.faces);
  EXPECT_EQ(after.vertices, before.vertices);
}

TEST(Coarsen, BadOptionsThrowWithTheirName) {
  SurfaceMesh mesh = surface_from_arrays(icosphere(1));
  auto message = [&](auto f) {
    try {
      f();
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  CoarsenOptions o;
  o.rate = 0;
  EXPECT_NE(message([&] { coarsen(mesh, o); }).find("rate"), std::string::npos);
  o = CoarsenOptions();
  o.dense_weight = -1;
  EXPECT_NE(message([&] { coarsen(mesh, o); }).find("dense weight"), std::string::npos);
  o = CoarsenOptions();
  o.dense_weight = 0;
  o.flat_weight = 0;
  EXPECT_NE(message([&] { coarsen(mesh, o); }).find("at least one"), std::string::npos);
  o = CoarsenOptions();
  o.rings = 6;
  EXPECT_NE(message([&] { coarsen(mesh, o); }).find("rings"), std::string::npos);
  o = CoarsenOptions();
  o.iterations = -1;
  EXPECT_NE(message([&] { coarsen(mesh, o); }).find("iterations"), std::string::npos);
  std::vector<bool> short_mask(3, true);
  EXPECT_NE(message([&] { coarsen(mesh, CoarsenOptions(), &short_mask); }).find("mask has 3 entries"), std::string::npos);
  CoarsenDenseOptions d;
  d.weight = 0;
  EXPECT_NE(message([&] { coarsen_dense(mesh, d); }).find("coarsen_dense: weight"), std::string::npos);
  CoarsenFlatOptions f;
  f.weight = 0;
  EXPECT_NE(message([&] { coarsen_flat(mesh, f); }).find("coarsen_flat: weight"), std::string::npos);
  EXPECT_EQ(mesh.size<0>(), 42u);
}

TEST(Coarsen, ReasonNamesAreStable) {
  EXPECT_STREQ(to_string(KeepReason::boundary), "boundary");
  EXPECT_STREQ(to_string(KeepReason::marker_interface), "marker_interface");
  EXPECT_STREQ(to_string(KeepReason::no_valid_triangulation), "no_valid_triangulation");
}

// A flat fan: centre 0 and a ring of n points on the unit circle (boundary: the ring stays).
SurfaceMesh flat_fan(int n, const Vec3& centre) {
  SurfaceArrays a;
  a.vertices.push_back(centre);
  for (int i = 0; i < n; ++i) a.vertices.emplace_back(std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n), 0.0);
  for (int i = 0; i < n; ++i) a.faces.push_back({0, Index(1 + i), Index(1 + (i + 1) % n)});
  return surface_from_arrays(a);
}

// Removing the centre of a flat regular n-gon fan re-triangulates the n-gon, whose best
// triangulation has a smallest angle of 180/n degrees (every triangle of a convex regular polygon
// has an inscribed angle that is a multiple of 180/n). The fan's own angles are 360/n and
// 90 - 180/n, all at least 22.5 degrees for n <= 16, so the floor min(18, the fan's smallest) is 18:
// n = 16 (11.25) and n = 11 (16.36, which a floor of 15 let through) must be refused, n = 9 (20)
// and n = 6 (30) go ahead.
TEST(CoarsenDense, RefusesARemovalThatWouldLowerTheMinimumAngle) {
  for (int n : {16, 11, 9, 6}) {
    SurfaceMesh m = flat_fan(n, Vec3::Zero());
    CoarsenDenseOptions o;
    o.rate = 1e30;  // every vertex is a candidate; the ring is boundary and stays anyway
    const CoarsenStats s = coarsen_dense(m, o);
    m.validate();
    if (180.0 / n < 18.0) {
      EXPECT_TRUE(m.alive(VertexId(0))) << n;
      EXPECT_EQ(reason_of(s, 0), KeepReason::would_lower_min_angle) << n;
      EXPECT_STREQ(to_string(KeepReason::would_lower_min_angle), "would_lower_min_angle");
    } else {
      EXPECT_FALSE(m.alive(VertexId(0))) << n;
      EXPECT_NEAR(s.min_angle_after_deg, 180.0 / n, 1e-9) << n;
    }
  }
}

// The sliver rounds' default reaches faces between 15 and 18 degrees: a regular hexagon fan whose
// centre is moved 0.7 towards a ring point has a smallest angle of 17.0 degrees (below 18, above
// the old default of 15). No vertex meets the criterion (rate 1e-30); the sliver round removes the
// centre because every triangulation of the regular hexagon has 30 degrees as its smallest angle
// (inscribed angles are multiples of 180/6), more than the fan had.
TEST(CoarsenDense, SliverRoundsByDefaultTakeFacesBelowEighteenDegrees) {
  SurfaceMesh m = flat_fan(6, Vec3(0.7, 0, 0));
  ASSERT_GT(min_face_angle_deg(m), 15.0);
  ASSERT_LT(min_face_angle_deg(m), 18.0);
  CoarsenDenseOptions o;
  o.rate = 1e-30;
  const CoarsenStats s = coarsen_dense(m, o);
  m.validate();
  EXPECT_FALSE(m.alive(VertexId(0)));
  EXPECT_EQ(s.sliver_vertices_removed, 1u);
  EXPECT_NEAR(s.min_angle_after_deg, 30.0, 1e-9);
}

// Icosphere level 3 with vertex 0 moved to 5 % of the way to a neighbour: its faces become
// needles (angles of a few degrees) although no edge there is short enough for coarsen_dense.
SurfaceMesh sphere_with_needle(Index& moved) {
  SurfaceMesh m = surface_from_arrays(icosphere(3));
  moved = 0;
  const Index u = m.other_vertex(m.up(VertexId(0)).front(), VertexId(0)).index;
  m.data(VertexId(0)).position = position(m, VertexId(u)) + 0.05 * (position(m, VertexId(0)) - position(m, VertexId(u)));
  return m;
}

TEST(Coarsen, SliverCornersAreRemovedWhenThatRaisesTheAngle) {
  Index moved;
  SurfaceMesh m = sphere_with_needle(moved);
  const testing::TopologySnapshot topo = testing::snapshot(m);
  const double before = min_face_angle_deg(m);
  ASSERT_LT(before, 5.0);
  CoarsenDenseOptions o;
  o.rate = 1e-9;  // no vertex meets the density criterion: only the sliver rounds remove
  o.smooth_iterations = 0;
  SurfaceMesh off = m;
  o.sliver_angle = 0;
  const CoarsenStats none = coarsen_dense(off, o);
  EXPECT_EQ(none.vertices_after, none.vertices_before);
  EXPECT_EQ(none.sliver_vertices_removed, 0u);
  o.sliver_angle = 15;
  const CoarsenStats st = coarsen_dense(m, o);
  EXPECT_GE(st.sliver_vertices_removed, 1u);
  EXPECT_EQ(st.vertices_before - st.vertices_after, st.sliver_vertices_removed);
  testing::expect_topology_kept(m, topo);
  // Removing one end of the needle's short edge leaves the regular icosphere's angles (> 50 deg).
  EXPECT_GT(min_face_angle_deg(m), 15.0);
  EXPECT_GT(st.min_angle_after_deg, before);
}

TEST(Coarsen, KeepVolumeGivesTheCutCapsBackToTheirRims) {
  // Every removal on a convex surface cuts off a cap, so plain coarsening loses volume; with
  // keep_volume the rims move out by the cap's volume (first order) and the loss mostly vanishes.
  const SurfaceMesh sphere = surface_from_arrays(jittered_sphere(4, 0.002, 5));
  const double vol0 = signed_volume(sphere);
  CoarsenDenseOptions o;
  o.iterations = 3;
  SurfaceMesh plain = sphere, kept = sphere;
  o.keep_volume = false;
  const CoarsenStats a = coarsen_dense(plain, o);
  o.keep_volume = true;
  const CoarsenStats b = coarsen_dense(kept, o);
  ASSERT_GT(a.vertices_before - a.vertices_after, 500u);
  ASSERT_GT(b.vertices_before - b.vertices_after, 500u);
  const double loss_plain = vol0 - signed_volume(plain), loss_kept = std::abs(vol0 - signed_volume(kept));
  EXPECT_GT(loss_plain, 0);
  EXPECT_LT(loss_kept, 0.25 * loss_plain);
  EXPECT_NO_THROW(kept.validate());
  EXPECT_GE(b.min_angle_after_deg + 1e-9, std::min(15.0, b.min_angle_before_deg));
}

TEST(Coarsen, SliverAngleOutOfRangeThrows) {
  SurfaceMesh m = surface_from_arrays(icosphere(2));
  CoarsenDenseOptions o;
  for (double bad : {-1.0, 60.0, std::nan("")}) {
    o.sliver_angle = bad;
    try {
      coarsen_dense(m, o);
      ADD_FAILURE() << "no error for sliver_angle " << bad;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("sliver_angle must be in [0, 60)"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(m.size<0>(), 162u);
}

}  // namespace
}  // namespace gamer
