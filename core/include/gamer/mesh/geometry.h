#pragma once
// Elementary geometry of a SurfaceMesh shared by every algorithm: positions, normals, areas,
// angles, the local structure tensor, scale. Angles are in radians unless a name says degrees.
#include <array>
#include <vector>

#include <Eigen/Eigenvalues>

#include "gamer/mesh/surface_mesh.h"

namespace gamer {

inline const Vec3& position(const SurfaceMesh& m, VertexId v) { return m.data(v).position; }
inline const Vec3& position(const SurfaceMesh& m, Index v) { return m.data(VertexId(v)).position; }

// Corner positions of a face in stored (oriented) order.
inline std::array<Vec3, 3> corners(const SurfaceMesh& m, FaceId f) {
  const auto& n = m.vertices(f);
  return {position(m, n[0]), position(m, n[1]), position(m, n[2])};
}

// Calls visit(f, after, before) once for every face f at vertex w, with its other two corners in
// stored (winding) order: f = (w, after, before) up to rotation. The mesh lists a face under both
// of its edges at w; it is visited through the edge to `after`, whatever the winding of the others.
template <class Visit>
void for_each_face_at(const SurfaceMesh& m, Index w, Visit&& visit) {
  m.for_each_up(VertexId(w), [&](EdgeId e) {
    const Index x = m.other_vertex(e, VertexId(w)).index;
    m.for_each_up(e, [&](FaceId f) {
      const auto& t = m.vertices(f);
      const int i = t[0] == w ? 0 : (t[1] == w ? 1 : 2);
      if (t[(i + 1) % 3] == x) visit(f, x, t[(i + 2) % 3]);
    });
  });
}

// (b - a) x (c - a): twice the area, along the oriented normal.
inline Vec3 area_vector(const Vec3& a, const Vec3& b, const Vec3& c) { return (b - a).cross(c - a); }
inline Vec3 face_area_vector(const SurfaceMesh& m, FaceId f) {
  const auto p = corners(m, f);
  return area_vector(p[0], p[1], p[2]);
}
inline double face_area(const SurfaceMesh& m, FaceId f) { return 0.5 * face_area_vector(m, f).norm(); }
// Unit normal; zero for a degenerate face.
inline Vec3 face_normal(const SurfaceMesh& m, FaceId f) {
  const Vec3 n = face_area_vector(m, f);
  const double len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

// Interior angle at corner a of triangle (a, b, c), robust for small angles (atan2 form).
inline double corner_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 u = b - a, w = c - a;
  return std::atan2(u.cross(w).norm(), u.dot(w));
}
// The three interior angles, in the stored corner order.
inline std::array<double, 3> face_angles(const SurfaceMesh& m, FaceId f) {
  const auto p = corners(m, f);
  return {corner_angle(p[0], p[1], p[2]), corner_angle(p[1], p[2], p[0]), corner_angle(p[2], p[0], p[1])};
}

// Angle-weighted vertex normal (Thürmer & Wüthrich 1998); zero if every incident face is degenerate.
Vec3 vertex_normal(const SurfaceMesh& m, VertexId v);

// Faces around a vertex (each once), in coface-list order.
std::vector<FaceId> incident_faces(const SurfaceMesh& m, VertexId v);

// Local structure tensor at v (GAMer 2 docs; Yu, Holst et al. 2008): sum of n n^T over the unit
// normals of the faces incident to v and to its neighbours up to `rings` edges away.
Eigen::Matrix3d local_structure_tensor(const SurfaceMesh& m, VertexId v, int rings,
                                       SurfaceMesh::VisitMarks* marks = nullptr);

// Eigen-decomposition of a symmetric 3x3 matrix, eigenvalues in decreasing order (columns of
// vectors match).
struct SymmetricEigen {
  Vec3 values;
  Eigen::Matrix3d vectors;
};
SymmetricEigen eigen_decreasing(const Eigen::Matrix3d& a);

double edge_length(const SurfaceMesh& m, EdgeId e);
double mean_edge_length(const SurfaceMesh& m);

struct BoundingBox {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
  double diagonal() const { return (hi - lo).norm(); }
};
BoundingBox bounding_box(const SurfaceMesh& m);

// Signed volume enclosed by the faces (divergence theorem); positive for an outward closed surface.
double signed_volume(const SurfaceMesh& m);
double surface_area(const SurfaceMesh& m);

}  // namespace gamer
