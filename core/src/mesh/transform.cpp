// Transforms, centring, outward orientation, component splitting (see gamer/mesh/transform.h).
#include "gamer/mesh/transform.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <numeric>
#include <string>

#include <Eigen/LU>

#include "gamer/error.h"
#include "gamer/mesh/geometry.h"

namespace gamer {
namespace {

void flip_all(SurfaceMesh& mesh) {
  mesh.for_each<2>([&](FaceId f) { mesh.flip(f); });
}

std::string vec_string(const Vec3& v) {
  return "(" + std::to_string(v.x()) + ", " + std::to_string(v.y()) + ", " + std::to_string(v.z()) + ")";
}

}  // namespace

void translate(SurfaceMesh& mesh, const Vec3& offset) {
  if (!offset.allFinite()) throw MeshError("translate: offset " + vec_string(offset) + " is not finite");
  mesh.for_each<0>([&](VertexId v) { mesh.data(v).position += offset; });
}

void scale(SurfaceMesh& mesh, const Vec3& factors, const Vec3& center) {
  if (!factors.allFinite() || !center.allFinite())
    throw InvalidArgument("scale: factors " + vec_string(factors) + " and center must be finite");
  if ((factors.array() == 0).any()) throw MeshError("scale: factors " + vec_string(factors) + " include 0");
  mesh.for_each<0>([&](VertexId v) {
    Vec3& p = mesh.data(v).position;
    p = center + (p - center).cwiseProduct(factors);
  });
  if (factors.prod() < 0) flip_all(mesh);
}

void scale(SurfaceMesh& mesh, double factor, const Vec3& center) { scale(mesh, Vec3::Constant(factor), center); }

void transform(SurfaceMesh& mesh, const Eigen::Matrix4d& m) {
  if (!m.allFinite()) throw MeshError("transform: the matrix has non-finite entries");
  const Eigen::Matrix3d lin = m.topLeftCorner<3, 3>();
  const double det = lin.determinant();
  const double s = lin.cwiseAbs().maxCoeff();
  if (!(std::abs(det) > 1e-12 * s * s * s))
    throw MeshError("transform: the linear part is singular (determinant " + std::to_string(det) + ")");
  const bool projective = m.row(3).head<3>().norm() != 0 || m(3, 3) != 1;
  if (projective) {
    mesh.for_each<0>([&](VertexId v) {
      const double w = m.row(3).head<3>().dot(position(mesh, v)) + m(3, 3);
      if (!(w > 0))
        throw MeshError("transform: vertex " + std::to_string(v.index) + " maps to w = " + std::to_string(w) +
                        " (must be > 0)");
    });
  }
  mesh.for_each<0>([&](VertexId v) {
    Vec3& p = mesh.data(v).position;
    const Eigen::Vector4d h = m * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
    p = h.head<3>() / h[3];
  });
  if (det < 0) flip_all(mesh);
}

CenterRadius center_radius(const SurfaceMesh& mesh) {
  CenterRadius cr;
  if (mesh.size<0>() == 0) return cr;
  Vec3 sum = Vec3::Zero();
  mesh.for_each<0>([&](VertexId v) { sum += position(mesh, v); });
  cr.center = sum / double(mesh.size<0>());
  mesh.for_each<0>([&](VertexId v) { cr.radius = std::max(cr.radius, (position(mesh, v) - cr.center).norm()); });
  return cr;
}

Vec3 centre(SurfaceMesh& mesh) {
  const Vec3 offset = -center_radius(mesh).center;
  translate(mesh, offset);
  return offset;
}

OrientStats orient_outward(SurfaceMesh& mesh) {
  OrientStats st;
  const OrientationReport rep = mesh.orient();
  st.faces_flipped = rep.flipped;
  // Components through edges with exactly two faces; closed when no face has another kind of edge.
  const std::size_t nf = mesh.capacity<2>();
  std::vector<Index> comp(nf, kInvalidIndex);
  std::vector<Index> members;
  std::deque<Index> queue;
  mesh.for_each<2>([&](FaceId seed) {
    if (comp[seed.index] != kInvalidIndex) return;
    const Index id = static_cast<Index>(st.components++);
    members.clear();
    comp[seed.index] = id;
    queue.push_back(seed.index);
    bool closed = true;
    while (!queue.empty()) {
      const FaceId f(queue.front());
      queue.pop_front();
      members.push_back(f.index);
      for (int i = 0; i < 3; ++i) {
        const EdgeId e = mesh.down(f, i);
        if (mesh.up_count(e) != 2) {
          closed = false;
          continue;
        }
        mesh.for_each_up(e, [&](FaceId g) {
          if (comp[g.index] == kInvalidIndex) {
            comp[g.index] = id;
            queue.push_back(g.index);
          }
        });
      }
    }
    // Consistency inside the component (orient() fixed every orientable one).
    bool consistent = true;
    for (Index fi : members)
      for (int i = 0; i < 3 && consistent; ++i) {
        const EdgeId e = mesh.down(FaceId(fi), i);
        if (mesh.up_count(e) != 2) continue;
        const auto& en = mesh.vertices(e);
        int forward = 0;
        mesh.for_each_up(e, [&](FaceId g) {
          const auto& n = mesh.vertices(g);
          for (int k = 0; k < 3; ++k)
            if (n[k] == en[0] && n[(k + 1) % 3] == en[1]) ++forward;
        });
        if (forward != 1) consistent = false;
      }
    if (!consistent) {
      ++st.non_orientable_components;
      return;
    }
    if (!closed) return;
    ++st.closed_components;
    double volume = 0;
    for (Index fi : members) {
      const auto p = corners(mesh, FaceId(fi));
      volume += p[0].dot(p[1].cross(p[2]));
    }
    if (volume < 0) {
      for (Index fi : members) mesh.flip(FaceId(fi));
      st.faces_flipped += members.size();
      ++st.components_turned;
    }
  });
  return st;
}

std::vector<SurfaceMesh> split_components(const SurfaceMesh& mesh, std::vector<std::vector<Index>>* vertex_handles) {
  std::vector<Index> comp;
  const std::size_t n = mesh.components(&comp);
  std::vector<std::size_t> faces_of(n, 0);
  mesh.for_each<2>([&](FaceId f) { ++faces_of[comp[f.index]]; });
  // Components are numbered in order of their first face: a stable sort by size keeps that for ties.
  std::vector<Index> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return faces_of[a] > faces_of[b]; });
  std::vector<Index> rank(n);
  for (Index r = 0; r < n; ++r) rank[order[r]] = r;
  std::vector<SurfaceArrays> arrays(n);
  std::vector<std::vector<Index>> handles(n);
  std::vector<Index> row(mesh.capacity<0>(), kInvalidIndex);
  // Vertices in handle order: a vertex belongs to the component of its faces.
  std::vector<Index> comp_of_vertex(mesh.capacity<0>(), kInvalidIndex);
  mesh.for_each<2>([&](FaceId f) {
    for (Index v : mesh.vertices(f)) comp_of_vertex[v] = rank[comp[f.index]];
  });
  mesh.for_each<0>([&](VertexId v) {
    const Index c = comp_of_vertex[v.index];
    if (c == kInvalidIndex) return;  // isolated
    row[v.index] = static_cast<Index>(arrays[c].vertices.size());
    arrays[c].vertices.push_back(position(mesh, v));
    handles[c].push_back(v.index);
  });
  mesh.for_each<2>([&](FaceId f) {
    const Index c = rank[comp[f.index]];
    const auto& t = mesh.vertices(f);
    arrays[c].faces.push_back({row[t[0]], row[t[1]], row[t[2]]});
    arrays[c].markers.push_back(mesh.data(f).marker);
  });
  std::vector<SurfaceMesh> out;
  out.reserve(n);
  for (std::size_t c = 0; c < n; ++c) {
    out.push_back(surface_from_arrays(arrays[c]));
    out.back().global() = mesh.global();
  }
  if (vertex_handles) *vertex_handles = std::move(handles);
  return out;
}

}  // namespace gamer
