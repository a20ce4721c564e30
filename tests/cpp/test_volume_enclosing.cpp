#include <gtest/gtest.h>

#include <cmath>

#include "gamer/error.h"
#include "gamer/tetrahedralization/enclosing_domain.h"
#include "gamer/volumes/contour.h"
#include "molecule_mesh_checks.h"

using namespace gamer;
using gamer::testing::is_closed_oriented_manifold;
using gamer::testing::volume_of;

namespace {
SurfaceArrays ball(double r, double h, Vec3 c) {
  ScalarGrid g;
  const int n = int(2 * (r + 2 * h) / h) + 1;
  g.dims = {n, n, n};
  g.spacing = Vec3::Constant(h);
  g.origin = c - Vec3::Constant(r + 2 * h);
  g.values.resize(g.size());
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) g.values[g.index(i, j, k)] = float(r - (g.position(i, j, k) - c).norm());
  return contour_grid(g);
}
}  // namespace

TEST(EnclosingDomain, BoxAroundSurfaces) {
  auto a = ball(2.0, 0.4, Vec3(0, 0, 0)), b = ball(1.0, 0.3, Vec3(5, 1, 0));
  EnclosingDomainOptions o;
  o.margin = 2.0;
  o.relative = false;
  o.marker = 7;
  EnclosingDomainStats st;
  auto box = enclosing_domain({a, b}, o, &st);
  EXPECT_TRUE(is_closed_oriented_manifold(box));
  const Vec3 size = st.hi - st.lo;
  EXPECT_NEAR(volume_of(box), size.prod(), 1e-9 * size.prod());
  EXPECT_NEAR(st.lo.x(), -2.0 - 2.0, 0.05);
  EXPECT_NEAR(st.hi.x(), 6.0 + 2.0, 0.05);
  for (int m : box.markers) EXPECT_EQ(m, 7);
  // Edge length matches the enclosed surfaces' mean edge length within 15 %.
  const double target = (mean_edge_length(a) * a.faces.size() + mean_edge_length(b) * b.faces.size()) /
                        double(a.faces.size() + b.faces.size());
  EXPECT_NEAR(st.edge_length, target, 1e-12);
  EXPECT_NEAR(st.mean_edge, target, 0.15 * target);
  // Relative margin: a fraction of the largest side (8 here).
  o.relative = true;
  o.margin = 0.25;
  enclosing_domain({a, b}, o, &st);
  EXPECT_NEAR(st.margin, 0.25 * (st.hi - st.lo - 2 * Vec3::Constant(st.margin)).maxCoeff(), 1e-9);
}

TEST(EnclosingDomain, SphereContainsEverything) {
  auto a = ball(2.0, 0.4, Vec3(1, 2, 3));
  EnclosingDomainOptions o;
  o.shape = EnclosingShape::kSphere;
  o.margin = 1.0;
  o.relative = false;
  EnclosingDomainStats st;
  auto s = enclosing_domain({a}, o, &st);
  EXPECT_TRUE(is_closed_oriented_manifold(s));
  const double R = st.radius;
  EXPECT_NEAR(volume_of(s), 4.0 / 3 * M_PI * R * R * R, 0.03 * 4.0 / 3 * M_PI * R * R * R);
  EXPECT_GT(volume_of(s), 0);
  for (const auto& v : s.vertices) EXPECT_NEAR((v - st.centre).norm(), R, 1e-9);
  EXPECT_NEAR(st.mean_edge, st.edge_length, 0.2 * st.edge_length);
  for (int m : s.markers) EXPECT_EQ(m, 1);
}

TEST(EnclosingDomain, Errors) {
  EXPECT_THROW(enclosing_domain({}), MeshError);
  SurfaceArrays pts;
  pts.vertices = {Vec3(0, 0, 0), Vec3(1, 1, 1)};
  EXPECT_THROW(enclosing_domain({pts}), InvalidArgument);  // no faces, no edge length given
  EnclosingDomainOptions o;
  o.edge_length = 0.5;
  EXPECT_TRUE(is_closed_oriented_manifold(enclosing_domain({pts}, o)));
  o.margin = -1;
  EXPECT_THROW(enclosing_domain({pts}, o), InvalidArgument);
  // A surface collapsed to one point has faces but no size: the message says so.
  SurfaceArrays point;
  point.vertices.assign(4, Vec3(1, 2, 3));
  point.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  try {
    enclosing_domain({point});
    ADD_FAILURE() << "no error";
  } catch (const MeshError& e) {
    EXPECT_EQ(std::string(e.what()),
              "enclosing_domain: the surfaces have no size (all their vertices are at (1.000000, 2.000000, "
              "3.000000)), so there is nothing to enclose; check their vertices (in Blender, an object scaled to "
              "0: see its Scale), or give edge_length > 0 and an absolute margin (relative=False) to box the point");
  }
  o = EnclosingDomainOptions{};
  o.edge_length = 0.5;
  o.relative = false;
  EXPECT_TRUE(is_closed_oriented_manifold(enclosing_domain({point}, o)));  // what the message offers
}
