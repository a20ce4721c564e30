// Elementary geometry against closed-form values.
#include <gtest/gtest.h>

#include <cmath>

#include "gamer/mesh/geometry.h"
#include "gamer/mesh/primitives.h"

using namespace gamer;

TEST(Geometry, BoxVolumeAreaBoundsAndAngles) {
  SurfaceMesh b = surface_from_arrays(box(Vec3(-1, 0, 0), Vec3(1, 3, 0.5), 2));
  EXPECT_NEAR(signed_volume(b), 3.0, 1e-12);
  EXPECT_NEAR(surface_area(b), 2 * (2 * 3 + 2 * 0.5 + 3 * 0.5), 1e-12);
  BoundingBox bb = bounding_box(b);
  EXPECT_EQ(bb.lo, Vec3(-1, 0, 0));
  EXPECT_EQ(bb.hi, Vec3(1, 3, 0.5));
  b.for_each<2>([&](FaceId f) {
    auto a = face_angles(b, f);
    EXPECT_NEAR(a[0] + a[1] + a[2], M_PI, 1e-12);
  });
}

TEST(Geometry, SphereNormalsPointOutwardAndTensorIsIsotropicAtScale) {
  SurfaceMesh s = surface_from_arrays(icosphere(3));
  s.for_each<0>([&](VertexId v) { EXPECT_GT(vertex_normal(s, v).dot(position(s, v)), 0.99); });
  // On a smooth sphere the 1-ring tensor has one dominant eigenvalue along the normal.
  VertexId v(17);
  SymmetricEigen e = eigen_decreasing(local_structure_tensor(s, v, 1));
  EXPECT_GT(e.values[0], 10 * e.values[1]);
  EXPECT_GT(std::abs(e.vectors.col(0).dot(position(s, v).normalized())), 0.99);
  EXPECT_GE(e.values[1], e.values[2]);
}

TEST(Geometry, FlatGridTensorHasOneNonzeroEigenvalue) {
  SurfaceMesh g = surface_from_arrays(grid(4, 4));
  SymmetricEigen e = eigen_decreasing(local_structure_tensor(g, VertexId(12), 2));
  EXPECT_NEAR(e.values[1], 0.0, 1e-12);
  EXPECT_NEAR(std::abs(e.vectors.col(0).z()), 1.0, 1e-12);
  EXPECT_NEAR(mean_edge_length(g), (0.25 * 2 * 4 * 5 + 0.25 * std::sqrt(2.0) * 16) / (2 * 4 * 5 + 16), 1e-12);
}
