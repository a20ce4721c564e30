// Midpoint subdivision with conforming closure (see gamer/conditioning/refine.h).
#include "gamer/conditioning/refine.h"

#include <algorithm>
#include <array>

#include "conditioning/pass_frame.h"
#include "gamer/mesh/geometry.h"

namespace gamer {
namespace {

double min_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  return std::min({corner_angle(a, b, c), corner_angle(b, c, a), corner_angle(c, a, b)});
}

}  // namespace

RefineStats refine(SurfaceMesh& mesh, const std::vector<bool>* mask) {
  pass_frame::check_mask(mesh, mask, "refine");
  RefineStats st;
  st.vertices_before = mesh.size<0>();
  st.faces_before = mesh.size<2>();
  auto selected = [&](Index v) { return !mask || (*mask)[v]; };

  // Edges to split: every edge of a fully selected face.
  std::vector<char> split_face(mesh.capacity<2>(), 0);
  std::vector<Index> midpoint(mesh.capacity<1>(), kInvalidIndex);
  std::vector<EdgeId> split_edges;
  mesh.for_each<2>([&](FaceId f) {
    const auto& n = mesh.vertices(f);
    if (!(selected(n[0]) && selected(n[1]) && selected(n[2]))) return;
    split_face[f.index] = 1;
    for (int i = 0; i < 3; ++i) {
      const EdgeId e = mesh.down(f, i);
      if (midpoint[e.index] == kInvalidIndex) {
        midpoint[e.index] = 0;  // placeholder until the vertex exists
        split_edges.push_back(e);
      }
    }
  });
  std::sort(split_edges.begin(), split_edges.end());
  for (EdgeId e : split_edges) {
    const auto& n = mesh.vertices(e);
    const Vec3 mid = 0.5 * (position(mesh, n[0]) + position(mesh, n[1]));
    midpoint[e.index] = mesh.add_vertex(SurfaceVertex{mid}).index;
  }

  // Faces touching a split edge, with the midpoints of their edges in oriented order.
  struct Work {
    Triangle v;            // oriented corners a, b, c
    std::array<Index, 3> m;  // midpoint of edge (a,b), (b,c), (c,a), or kInvalidIndex
    int marker;
    bool full;
  };
  std::vector<Work> work;
  std::vector<FaceId> old_faces;
  mesh.for_each<2>([&](FaceId f) {
    Work w{mesh.vertices(f), {kInvalidIndex, kInvalidIndex, kInvalidIndex}, mesh.data(f).marker,
           split_face[f.index] != 0};
    bool any = false;
    for (int i = 0; i < 3; ++i) {
      // Facet i is opposite corner i: edge (i+1, i+2), i.e. slot (i+1) % 3 of the oriented edges.
      const Index mid = midpoint[mesh.down(f, i).index];
      if (mid != kInvalidIndex) {
        w.m[(i + 1) % 3] = mid;
        any = true;
      }
    }
    if (!any) return;
    work.push_back(w);
    old_faces.push_back(f);
  });
  for (FaceId f : old_faces) mesh.remove(f);
  for (EdgeId e : split_edges) mesh.remove(e);

  for (const Work& w : work) {
    const int count = (w.m[0] != kInvalidIndex) + (w.m[1] != kInvalidIndex) + (w.m[2] != kInvalidIndex);
    const SurfaceFace data{w.marker};
    if (count == 3) {
      const Index a = w.v[0], b = w.v[1], c = w.v[2], ab = w.m[0], bc = w.m[1], ca = w.m[2];
      mesh.insert<2>({a, ab, ca}, data);
      mesh.insert<2>({b, bc, ab}, data);
      mesh.insert<2>({c, ca, bc}, data);
      mesh.insert<2>({ab, bc, ca}, data);
      if (w.full) ++st.faces_split;
      else ++st.faces_closed;
      continue;
    }
    ++st.faces_closed;
    // Rotate so that the split edges come first: with one split edge it is (a, b); with two they
    // are (a, b) and (b, c).
    int r = 0;
    if (count == 1) {
      while (w.m[r] == kInvalidIndex) ++r;
    } else {
      while (!(w.m[r] != kInvalidIndex && w.m[(r + 1) % 3] != kInvalidIndex)) ++r;
    }
    const Index a = w.v[r], b = w.v[(r + 1) % 3], c = w.v[(r + 2) % 3];
    const Index ab = w.m[r];
    if (count == 1) {
      mesh.insert<2>({a, ab, c}, data);
      mesh.insert<2>({ab, b, c}, data);
      continue;
    }
    const Index bc = w.m[(r + 1) % 3];
    mesh.insert<2>({ab, b, bc}, data);
    // Quad a, ab, bc, c: the diagonal with the larger minimum angle.
    const Vec3 &pa = position(mesh, a), &pab = position(mesh, ab), &pbc = position(mesh, bc), &pc = position(mesh, c);
    const double via_a = std::min(min_angle(pa, pab, pbc), min_angle(pa, pbc, pc));
    const double via_ab = std::min(min_angle(pab, pbc, pc), min_angle(pab, pc, pa));
    if (via_a >= via_ab) {
      mesh.insert<2>({a, ab, bc}, data);
      mesh.insert<2>({a, bc, c}, data);
    } else {
      mesh.insert<2>({ab, bc, c}, data);
      mesh.insert<2>({ab, c, a}, data);
    }
  }
  st.vertices_after = mesh.size<0>();
  st.faces_after = mesh.size<2>();
  return st;
}

}  // namespace gamer
