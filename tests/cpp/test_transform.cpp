// translate / scale / transform / centre / center_radius / orient_outward / split_components.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "gamer/mesh/geometry.h"
#include "gamer/mesh/primitives.h"
#include "gamer/mesh/transform.h"
#include "mesh_checks.h"

using namespace gamer;
using namespace gamer::testing;

namespace {
constexpr double kPi = 3.14159265358979323846;
}

TEST(Transform, TranslateAndScale) {
  SurfaceMesh m = surface_from_arrays(box(Vec3(0, 0, 0), Vec3(1, 2, 3), 2));
  const SurfaceMesh before = m;
  translate(m, Vec3(1, -2, 0.5));
  m.for_each<0>([&](VertexId v) { EXPECT_EQ(position(m, v), position(before, v) + Vec3(1, -2, 0.5)); });
  EXPECT_NEAR(signed_volume(m), 6.0, 1e-12);
  scale(m, 2.0, Vec3(1, -2, 0.5));
  EXPECT_NEAR(signed_volume(m), 48.0, 1e-9);
  EXPECT_EQ(bounding_box(m).lo, Vec3(1, -2, 0.5));
  // A mirror keeps the volume positive: faces are flipped.
  scale(m, Vec3(-1, 1, 1));
  EXPECT_NEAR(signed_volume(m), 48.0, 1e-9);
  EXPECT_EQ(m.orientation().inconsistent_facets, 0u);
  EXPECT_NO_THROW(m.validate());
  const SurfaceMesh mid = m;
  EXPECT_THROW(scale(m, Vec3(1, 0, 1)), MeshError);
  EXPECT_THROW(scale(m, std::nan("")), InvalidArgument);
  EXPECT_THROW(translate(m, Vec3(INFINITY, 0, 0)), MeshError);
  EXPECT_TRUE(same_arrays(m, mid));
}

TEST(Transform, MatrixRigidMirrorProjectiveAndErrors) {
  SurfaceMesh m = surface_from_arrays(icosphere(3, 1.0, Vec3(1, 2, 3)));
  const double volume = signed_volume(m);
  Eigen::Matrix4d rigid = Eigen::Matrix4d::Identity();
  rigid.topLeftCorner<3, 3>() = Eigen::AngleAxisd(0.7, Vec3(1, 1, 0).normalized()).toRotationMatrix();
  rigid.topRightCorner<3, 1>() = Vec3(-3, 0, 1);
  SurfaceMesh r = m;
  transform(r, rigid);
  EXPECT_NEAR(signed_volume(r), volume, 1e-10);
  m.for_each<0>([&](VertexId v) {
    const Vec3 expect = rigid.topLeftCorner<3, 3>() * position(m, v) + Vec3(-3, 0, 1);
    EXPECT_LT((position(r, v) - expect).norm(), 1e-14);
  });
  Eigen::Matrix4d mirror = Eigen::Matrix4d::Identity();
  mirror(1, 1) = -3;
  SurfaceMesh mi = m;
  transform(mi, mirror);
  EXPECT_NEAR(signed_volume(mi), 3 * volume, 1e-9);
  EXPECT_EQ(mi.orientation().inconsistent_facets, 0u);
  // Projective: division by w = 2 halves every coordinate.
  Eigen::Matrix4d proj = Eigen::Matrix4d::Identity();
  proj(3, 3) = 2;
  SurfaceMesh p = m;
  transform(p, proj);
  m.for_each<0>([&](VertexId v) { EXPECT_LT((position(p, v) - 0.5 * position(m, v)).norm(), 1e-15); });
  // Errors leave the mesh alone and say why.
  const SurfaceMesh before = m;
  auto expect_error = [&](const Eigen::Matrix4d& x, const char* text) {
    try {
      transform(m, x);
      ADD_FAILURE() << "no error: " << text;
    } catch (const MeshError& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
    EXPECT_TRUE(same_arrays(m, before));
  };
  Eigen::Matrix4d singular = Eigen::Matrix4d::Identity();
  singular(2, 2) = 0;
  expect_error(singular, "singular");
  Eigen::Matrix4d nan = Eigen::Matrix4d::Identity();
  nan(0, 3) = std::nan("");
  expect_error(nan, "non-finite");
  Eigen::Matrix4d behind = Eigen::Matrix4d::Identity();
  behind(3, 0) = -1;  // w = 1 - x: negative for vertices with x > 1
  expect_error(behind, "vertex");
}

TEST(Transform, CenterRadiusAndCentre) {
  SurfaceMesh m = surface_from_arrays(icosphere(2, 2.5, Vec3(4, -1, 2)));
  const CenterRadius cr = center_radius(m);
  EXPECT_LT((cr.center - Vec3(4, -1, 2)).norm(), 1e-12);
  EXPECT_NEAR(cr.radius, 2.5, 1e-12);
  const Vec3 offset = centre(m);
  EXPECT_LT((offset - Vec3(-4, 1, -2)).norm(), 1e-12);
  EXPECT_LT(center_radius(m).center.norm(), 1e-12);
  SurfaceMesh empty;
  EXPECT_EQ(center_radius(empty).radius, 0.0);
  EXPECT_EQ(centre(empty), Vec3::Zero());
}

TEST(Transform, OrientOutwardFixesWindingAndSignPerComponent) {
  // Two spheres: one turned inside out with some faces flipped back, one already outward.
  SurfaceArrays a = icosphere(2, 1.0, Vec3(0, 0, 0));
  for (Triangle& t : a.faces) std::swap(t[1], t[2]);
  for (std::size_t f = 3; f < a.faces.size(); f += 7) std::swap(a.faces[f][1], a.faces[f][2]);
  const SurfaceArrays b = icosphere(1, 0.5, Vec3(3, 0, 0));
  const Index off = static_cast<Index>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (Triangle t : b.faces) a.faces.push_back({t[0] + off, t[1] + off, t[2] + off});
  // And an open grid, flipped everywhere except one face.
  const SurfaceArrays g = grid(2, 2);
  const Index goff = static_cast<Index>(a.vertices.size());
  for (const Vec3& p : g.vertices) a.vertices.push_back(p + Vec3(0, 5, 0));
  for (std::size_t i = 0; i < g.faces.size(); ++i) {
    Triangle t = g.faces[i];
    if (i) std::swap(t[1], t[2]);
    a.faces.push_back({t[0] + goff, t[1] + goff, t[2] + goff});
  }
  SurfaceMesh m = surface_from_arrays(a);
  ASSERT_GT(m.orientation().inconsistent_facets, 0u);
  const OrientStats st = orient_outward(m);
  EXPECT_NO_THROW(m.validate());
  EXPECT_EQ(st.components, 3u);
  EXPECT_EQ(st.closed_components, 2u);
  EXPECT_EQ(st.non_orientable_components, 0u);
  EXPECT_EQ(st.components_turned, 1u);
  EXPECT_EQ(m.orientation().inconsistent_facets, 0u);
  const auto pieces = split_components(m);
  ASSERT_EQ(pieces.size(), 3u);
  EXPECT_GT(signed_volume(pieces[0]), 0);
  EXPECT_GT(signed_volume(pieces[1]), 0);
  // A second call has nothing to do.
  EXPECT_EQ(orient_outward(m).faces_flipped, 0u);
}

TEST(Transform, OrientOutwardLeavesAMoebiusStripAlone) {
  // Moebius strip: 8 quads around, the last one glued with a half twist.
  SurfaceArrays a;
  const int n = 8;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * kPi * i / n;
    const Vec3 c(std::cos(t), std::sin(t), 0), up = std::cos(t / 2) * Vec3(0, 0, 1) + std::sin(t / 2) * c;
    a.vertices.push_back(c + 0.3 * up);
    a.vertices.push_back(c - 0.3 * up);
  }
  for (int i = 0; i < n; ++i) {
    Index p0 = 2 * i, p1 = 2 * i + 1, q0 = (2 * i + 2) % (2 * n), q1 = (2 * i + 3) % (2 * n);
    if (i == n - 1) std::swap(q0, q1);
    a.faces.push_back({p0, p1, q1});
    a.faces.push_back({p0, q1, q0});
  }
  SurfaceMesh m = surface_from_arrays(a);
  ASSERT_FALSE(m.orientation().orientable);
  const SurfaceMesh before = m;
  const OrientStats st = orient_outward(m);
  EXPECT_EQ(st.non_orientable_components, 1u);
  EXPECT_EQ(st.faces_flipped, 0u);
  EXPECT_TRUE(same_arrays(m, before));
}

TEST(Transform, SplitComponentsLargestFirst) {
  // Inserted smallest first: GAMer returned them in insertion order.
  SurfaceArrays a;
  auto add = [&](const SurfaceArrays& s, int marker) {
    const Index off = static_cast<Index>(a.vertices.size());
    a.vertices.insert(a.vertices.end(), s.vertices.begin(), s.vertices.end());
    for (Triangle t : s.faces) {
      a.faces.push_back({t[0] + off, t[1] + off, t[2] + off});
      a.markers.push_back(marker);
    }
  };
  add(icosphere(0, 0.5, Vec3(0, 0, 0)), 1);
  add(icosphere(2, 1.0, Vec3(5, 0, 0)), 2);
  a.vertices.emplace_back(9, 9, 9);  // isolated vertex
  add(icosphere(1, 0.7, Vec3(-5, 0, 0)), 3);
  SurfaceMesh m = surface_from_arrays(a);
  m.global().marker = 42;
  std::vector<std::vector<Index>> handles;
  const auto pieces = split_components(m, &handles);
  ASSERT_EQ(pieces.size(), 3u);
  EXPECT_EQ(pieces[0].size<2>(), 320u);
  EXPECT_EQ(pieces[1].size<2>(), 80u);
  EXPECT_EQ(pieces[2].size<2>(), 20u);
  const int expect_marker[3] = {2, 3, 1};
  std::size_t vertices = 0;
  for (int i = 0; i < 3; ++i) {
    const SurfaceMesh& p = pieces[i];
    EXPECT_NO_THROW(p.validate());
    EXPECT_TRUE(p.boundary_facets().empty());
    EXPECT_GT(signed_volume(p), 0);
    EXPECT_EQ(p.global().marker, 42);
    p.for_each<2>([&](FaceId f) { EXPECT_EQ(p.data(f).marker, expect_marker[i]); });
    ASSERT_EQ(handles[i].size(), p.size<0>());
    for (Index r = 0; r < p.size<0>(); ++r) EXPECT_EQ(position(p, r), position(m, handles[i][r]));
    vertices += p.size<0>();
  }
  EXPECT_EQ(vertices, m.size<0>() - 1);  // the isolated vertex is dropped
  SurfaceMesh empty;
  EXPECT_TRUE(split_components(empty).empty());
}
