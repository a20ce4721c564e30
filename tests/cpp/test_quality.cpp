// Quality metrics and the topology summary on meshes with known answers.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "gamer/analysis/quality.h"
#include "gamer/error.h"
#include "gamer/mesh/primitives.h"

using namespace gamer;

namespace {
const double kPi = std::acos(-1.0);

// A Moebius strip of n quads (2n triangles): chi = 0, one boundary loop, not orientable.
SurfaceArrays moebius(int n) {
  SurfaceArrays a;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * kPi * i / n;
    for (int s = -1; s <= 1; s += 2) {
      const double w = 0.3 * s;
      a.vertices.push_back(Vec3((1 + w * std::cos(t / 2)) * std::cos(t), (1 + w * std::cos(t / 2)) * std::sin(t),
                                w * std::sin(t / 2)));
    }
  }
  for (int i = 0; i < n; ++i) {
    const Index a0 = 2 * i, a1 = 2 * i + 1;
    Index b0 = 2 * ((i + 1) % n), b1 = b0 + 1;
    if (i == n - 1) std::swap(b0, b1);  // the half twist
    a.faces.push_back({a0, b0, b1});
    a.faces.push_back({a0, b1, a1});
  }
  return a;
}

SurfaceArrays concat(const SurfaceArrays& a, const SurfaceArrays& b) {
  SurfaceArrays out = a;
  const Index off = static_cast<Index>(a.vertices.size());
  out.vertices.insert(out.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto f : b.faces) out.faces.push_back({f[0] + off, f[1] + off, f[2] + off});
  out.markers.clear();
  return out;
}
}  // namespace

TEST(Quality, AspectRatioIsOneForEquilateralAndKnownForRightTriangle) {
  SurfaceArrays a;
  a.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, std::sqrt(3.0) / 2, 0), Vec3(0, 0, 1), Vec3(1, 0, 1),
                Vec3(0, 1, 1)};
  a.faces = {{0, 1, 2}, {3, 4, 5}};
  const QualityReport q = mesh_quality(a);
  EXPECT_NEAR(q.aspect_ratios[0], 1.0, 1e-12);
  // Sides 1, 1, sqrt2: lmax * perimeter / (4 sqrt3 area) = (sqrt2 + 1) / sqrt3.
  EXPECT_NEAR(q.aspect_ratios[1], (std::sqrt(2.0) + 1) / std::sqrt(3.0), 1e-12);
  for (double x : q.angles_deg[0]) EXPECT_NEAR(x, 60.0, 1e-9);
  EXPECT_NEAR(q.angles_deg[1][0], 90.0, 1e-9);
  EXPECT_NEAR(q.areas[1], 0.5, 1e-12);
  EXPECT_EQ(q.edges, 6u);
  EXPECT_EQ(q.angles_above_max, 0u);
  EXPECT_EQ(q.faces_below_min_angle.size(), 0u);
}

TEST(Quality, BoxGeometryAndThresholds) {
  const SurfaceArrays b = box(Vec3(1, 2, 3), Vec3(3, 5, 7), 1);
  QualityOptions o;
  o.max_angle_deg = 89.0;  // every face has a right angle
  o.min_angle_deg = 46.0;  // and two 45 degree angles
  const QualityReport q = mesh_quality(b, o);
  EXPECT_EQ(q.faces, 12u);
  EXPECT_EQ(q.edges, 18u);
  EXPECT_NEAR(q.volume, 2.0 * 3.0 * 4.0, 1e-12);
  EXPECT_NEAR(q.surface_area, 2 * (2 * 3 + 2 * 4 + 3 * 4), 1e-12);
  EXPECT_TRUE(q.volume_centroid.isApprox(Vec3(2, 3.5, 5), 1e-12));
  EXPECT_TRUE(q.area_centroid.isApprox(Vec3(2, 3.5, 5), 1e-12));
  EXPECT_EQ(q.bounding_box.lo, Vec3(1, 2, 3));
  EXPECT_EQ(q.bounding_box.hi, Vec3(3, 5, 7));
  EXPECT_EQ(q.angles_above_max, 12u);
  EXPECT_EQ(q.faces_above_max_angle.size(), 12u);
  // A cube's triangles are 45-45-90.
  const QualityReport c = mesh_quality(box(Vec3(0, 0, 0), Vec3(1, 1, 1), 1), o);
  EXPECT_EQ(c.angles_below_min, 24u);
  EXPECT_EQ(c.faces_below_min_angle.size(), 12u);
  std::size_t total = q.angle_histogram.below + q.angle_histogram.above;
  for (auto c : q.angle_histogram.counts) total += c;
  EXPECT_EQ(total, 36u);
  EXPECT_EQ(q.angle_histogram.counts.size(), 36u);
  EXPECT_TRUE(q.degenerate_faces.empty());
  EXPECT_TRUE(q.degenerate_edges.empty());
}

TEST(Quality, IcosphereValenceAndWagonWheels) {
  const SurfaceArrays s = icosphere(3);
  QualityOptions o;
  o.wagon_wheel_valence = 6;
  const QualityReport q = mesh_quality(s, o);
  // Subdivided icosahedron: the 12 original vertices keep valence 5, all others have 6.
  ASSERT_EQ(q.valence_counts.size(), 7u);
  EXPECT_EQ(q.valence_counts[5], 12u);
  EXPECT_EQ(q.valence_counts[6], s.vertices.size() - 12);
  EXPECT_EQ(q.wagon_wheels.size(), s.vertices.size() - 12);
  EXPECT_TRUE(mesh_quality(s).wagon_wheels.empty());  // default N = 8
  // Euler: E = 3F/2 on a closed triangle mesh.
  EXPECT_EQ(q.edges, 3 * s.faces.size() / 2);
  for (const auto& a : q.angles_deg) EXPECT_NEAR(a[0] + a[1] + a[2], 180.0, 1e-9);
}

TEST(Quality, DegenerateFacesAndEdgesRelativeToScale) {
  for (double scale : {1e-6, 1.0, 1e6}) {
    SurfaceArrays a;
    a.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 1e-7, 0), Vec3(0, 1, 0), Vec3(1 + 1e-9, 0, 0)};
    for (auto& v : a.vertices) v *= scale;
    a.faces = {{0, 1, 2}, {0, 1, 3}, {1, 4, 3}};
    const QualityReport q = mesh_quality(a);
    EXPECT_EQ(q.degenerate_faces, (std::vector<Index>{0, 2})) << scale;  // the sliver, and the face on the tiny edge
    ASSERT_EQ(q.degenerate_edges.size(), 1u) << scale;
    EXPECT_EQ(q.degenerate_edges[0], (std::array<Index, 2>{1, 4}));
    QualityOptions strict;
    strict.degeneracy_tolerance = 1e-12;
    EXPECT_TRUE(mesh_quality(a, strict).degenerate_faces.empty());
  }
}

TEST(Quality, MeshOverloadReportsHandles) {
  SurfaceMesh m = surface_from_arrays(box(Vec3(0, 0, 0), Vec3(1, 1, 1), 1));
  m.remove(FaceId(0));
  QualityOptions o;
  o.max_angle_deg = 89;
  const QualityReport q = mesh_quality(m, o);
  EXPECT_EQ(q.faces, 11u);
  EXPECT_EQ(q.faces_above_max_angle.front(), 1u);  // handle 1 is row 0
  EXPECT_EQ(q.face_ids.front(), 1u);
}

TEST(Quality, ErrorsNameTheProblem) {
  SurfaceArrays a;
  a.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  a.faces = {{0, 1, 5}};
  try {
    mesh_quality(a);
    FAIL();
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("face 0 uses vertex 5"), std::string::npos);
  }
  a.faces = {{0, 1, 2}};
  QualityOptions o;
  o.degeneracy_tolerance = -1;
  EXPECT_THROW(mesh_quality(a, o), InvalidArgument);
  o = {};
  o.wagon_wheel_valence = 0;
  EXPECT_THROW(mesh_quality(a, o), InvalidArgument);
  o = {};
  o.angle_bin_deg = 0;
  EXPECT_THROW(mesh_quality(a, o), InvalidArgument);
}

TEST(Histogram, BinsAndOverflow) {
  const Histogram h = make_histogram({0.0, 0.5, 0.99, 1.0, 2.0, -1.0, std::nan("")}, 0.0, 1.0, 2);
  EXPECT_EQ(h.counts, (std::vector<std::size_t>{1, 3}));
  EXPECT_EQ(h.below, 1u);
  EXPECT_EQ(h.above, 1u);
}

TEST(Topology, BettiAndGenusOfKnownSurfaces) {
  {
    const auto t = topology_summary(surface_from_arrays(torus(1.0, 0.3, 24, 12)));
    ASSERT_EQ(t.components.size(), 1u);
    EXPECT_EQ(t.components[0].genus, 1);
    EXPECT_EQ(t.betti, (std::array<long long, 3>{1, 2, 1}));
    EXPECT_TRUE(t.is_solid());
  }
  {
    const auto t = topology_summary(surface_from_arrays(concat(icosphere(1), torus(1.0, 0.3, 12, 8))));
    ASSERT_EQ(t.components.size(), 2u);
    EXPECT_EQ(t.betti, (std::array<long long, 3>{2, 2, 2}));
    EXPECT_EQ(t.genus, 1);
    EXPECT_EQ(t.components[0].genus, 0);
  }
  {
    const auto t = topology_summary(surface_from_arrays(grid(4, 3)));  // a disc
    EXPECT_EQ(t.boundary_loops, 1u);
    EXPECT_EQ(t.components[0].genus, 0);
    EXPECT_EQ(t.betti, (std::array<long long, 3>{1, 0, 0}));
    EXPECT_FALSE(t.is_solid());
    EXPECT_EQ(t.solid.boundary_edges.size(), 2u * (4 + 3));
  }
  {
    const auto t = topology_summary(surface_from_arrays(moebius(12)));
    EXPECT_FALSE(t.components[0].orientable);
    EXPECT_EQ(t.components[0].euler_characteristic, 0);
    EXPECT_EQ(t.components[0].boundary_loops, 1u);
    EXPECT_EQ(t.betti, (std::array<long long, 3>{1, 1, 0}));
    EXPECT_EQ(t.components[0].genus, -1);
  }
}

TEST(Topology, PinchedVertexIsNotManifold) {
  // Two tetrahedra sharing one vertex: one component (vertex-connected), a pinched vertex.
  SurfaceArrays a;
  a.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(-1, 0, 0), Vec3(0, -1, 0),
                Vec3(0, 0, -1)};
  a.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {0, 5, 4}, {0, 4, 6}, {0, 6, 5}, {4, 5, 6}};
  const auto t = topology_summary(surface_from_arrays(a));
  ASSERT_EQ(t.components.size(), 1u);
  EXPECT_FALSE(t.components[0].manifold);
  EXPECT_EQ(t.solid.nonmanifold_vertices, (std::vector<Index>{0}));
  EXPECT_EQ(t.components[0].genus, -1);
  EXPECT_FALSE(t.is_solid());
}

TEST(Quality, IndependentOfThreadCount) {
  const SurfaceArrays t = torus(1.0, 0.35, 300, 120);  // 72,000 faces: several reduction chunks
  omp_set_num_threads(1);
  const QualityReport a = mesh_quality(t);
  omp_set_num_threads(2);
  const QualityReport b = mesh_quality(t);
  EXPECT_EQ(a.volume, b.volume);
  EXPECT_EQ(a.surface_area, b.surface_area);
  EXPECT_EQ(a.volume_centroid, b.volume_centroid);
  EXPECT_EQ(a.edge_lengths, b.edge_lengths);
  EXPECT_EQ(a.angle_histogram.counts, b.angle_histogram.counts);
  // Torus volume 2 pi^2 R r^2 (polygonal approximation slightly smaller).
  EXPECT_NEAR(a.volume, 2 * kPi * kPi * 0.35 * 0.35, 0.01 * a.volume);
}
