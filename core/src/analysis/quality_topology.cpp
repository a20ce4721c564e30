// Components, Betti numbers and genus on top of the solid check (quality.h).
#include <algorithm>
#include <numeric>
#include <queue>

#include "gamer/analysis/quality.h"

namespace gamer {

namespace {
struct UnionFind {
  std::vector<Index> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), Index(0)); }
  Index find(Index x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(Index a, Index b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// +1 if the face traverses edge (u, w) as u -> w, -1 if as w -> u.
int direction(const Triangle& f, Index u, Index w) {
  for (int k = 0; k < 3; ++k) {
    if (f[k] == u && f[(k + 1) % 3] == w) return 1;
    if (f[k] == w && f[(k + 1) % 3] == u) return -1;
  }
  return 0;
}
}  // namespace

TopologySummary topology_summary(const SurfaceMesh& mesh) {
  TopologySummary s;
  s.solid = topology(mesh);
  const std::size_t nc = mesh.components(&s.component_of_face);
  s.components.resize(nc);

  // Per-component counts. A vertex or edge belongs to the component of any of its faces.
  mesh.for_each<2>([&](FaceId f) { ++s.components[s.component_of_face[f.index]].faces; });
  mesh.for_each<1>([&](EdgeId e) {
    FaceId first;
    mesh.for_each_up(e, [&](FaceId f) {
      if (!first.valid()) first = f;
    });
    if (first.valid()) ++s.components[s.component_of_face[first.index]].edges;
  });
  std::vector<Index> component_of_vertex(mesh.capacity<0>(), kInvalidIndex);
  mesh.for_each<2>([&](FaceId f) {
    for (Index v : mesh.vertices(f)) component_of_vertex[v] = s.component_of_face[f.index];
  });
  mesh.for_each<0>([&](VertexId v) {
    if (component_of_vertex[v.index] != kInvalidIndex) ++s.components[component_of_vertex[v.index]].vertices;
  });

  // Defects per component.
  for (const auto& e : s.solid.boundary_edges) s.components[component_of_vertex[e[0]]].closed = false;
  for (const auto& e : s.solid.nonmanifold_edges) s.components[component_of_vertex[e[0]]].manifold = false;
  for (Index v : s.solid.nonmanifold_vertices)
    if (component_of_vertex[v] != kInvalidIndex) s.components[component_of_vertex[v]].manifold = false;

  // Boundary loops: components of the boundary-edge graph.
  {
    UnionFind uf(mesh.capacity<0>());
    std::vector<Index> touched;
    for (const auto& e : s.solid.boundary_edges) {
      uf.unite(e[0], e[1]);
      touched.push_back(e[0]);
      touched.push_back(e[1]);
    }
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    for (Index v : touched)
      if (uf.find(v) == v) ++s.components[component_of_vertex[v]].boundary_loops;
  }

  // Orientability: propagate a flip flag across manifold edges; a contradiction means the component
  // admits no consistent orientation.
  {
    std::vector<signed char> flag(mesh.capacity<2>(), 0);
    std::queue<FaceId> queue;
    mesh.for_each<2>([&](FaceId seed) {
      if (flag[seed.index] != 0) return;
      flag[seed.index] = 1;
      queue.push(seed);
      while (!queue.empty()) {
        const FaceId f = queue.front();
        queue.pop();
        const Triangle& nf = mesh.vertices(f);
        for (int i = 0; i < 3; ++i) {
          const EdgeId e = mesh.down(f, i);
          if (mesh.up_count(e) != 2) continue;
          const auto& en = mesh.vertices(e);
          mesh.for_each_up(e, [&](FaceId g) {
            if (g == f) return;
            // Consistent neighbours traverse the edge in opposite directions.
            const int df = direction(nf, en[0], en[1]), dg = direction(mesh.vertices(g), en[0], en[1]);
            const signed char want = static_cast<signed char>(df == dg ? -flag[f.index] : flag[f.index]);
            if (flag[g.index] == 0) {
              flag[g.index] = want;
              queue.push(g);
            } else if (flag[g.index] != want) {
              s.components[s.component_of_face[g.index]].orientable = false;
            }
          });
        }
      }
    });
  }

  for (auto& c : s.components) {
    c.euler_characteristic = static_cast<long long>(c.vertices) - static_cast<long long>(c.edges) +
                             static_cast<long long>(c.faces);
    c.betti[0] = 1;
    c.betti[2] = (c.closed && c.orientable) ? 1 : 0;
    c.betti[1] = c.betti[0] + c.betti[2] - c.euler_characteristic;
    if (c.orientable && c.manifold) {
      const long long twice = 2 - c.euler_characteristic - static_cast<long long>(c.boundary_loops);
      c.genus = twice >= 0 && twice % 2 == 0 ? twice / 2 : -1;
    }
    for (int k = 0; k < 3; ++k) s.betti[k] += c.betti[k];
    if (c.genus > 0) s.genus += c.genus;
    s.boundary_loops += c.boundary_loops;
  }
  return s;
}

}  // namespace gamer
