// Vertex markers of a tetrahedralization from its boundary and interface face markers (see
// boundary_vertex_markers in gamer/tetrahedralization/tetrahedralize.h and docs/tetrahedralization.md).
#include <algorithm>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "gamer/error.h"
#include "gamer/tetrahedralization/tetrahedralize.h"

namespace gamer {
namespace {

std::uint64_t edge_key(Index a, Index b) {
  return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
}

}  // namespace

std::vector<int> boundary_vertex_markers(std::size_t num_vertices, const std::vector<Triangle>& faces,
                                         const std::vector<int>& face_markers, int unmarked_boundary,
                                         const std::vector<Tetrahedron>& cells,
                                         const std::vector<std::array<Index, 6>>& edge_nodes) {
  if (face_markers.size() != faces.size())
    throw MeshError("boundary_vertex_markers: " + std::to_string(face_markers.size()) + " face markers for " +
                    std::to_string(faces.size()) + " faces");
  if (!edge_nodes.empty() && edge_nodes.size() != cells.size())
    throw MeshError("boundary_vertex_markers: edge nodes of " + std::to_string(edge_nodes.size()) + " cells for " +
                    std::to_string(cells.size()) + " cells");
  std::vector<int> markers(num_vertices, kUnmarked);
  // A vertex keeps the largest marker of its marked faces; until one is seen, unmarked faces give it
  // `unmarked_boundary`.
  std::vector<bool> on_marked(num_vertices, false);
  const auto add = [&](Index v, int marker) {
    if (marker != kUnmarked) {
      markers[v] = on_marked[v] ? std::max(markers[v], marker) : marker;
      on_marked[v] = true;
    } else if (!on_marked[v]) {
      markers[v] = unmarked_boundary;
    }
  };
  const auto out_of_range = [&](const std::string& what, Index v) {
    return MeshError("boundary_vertex_markers: " + what + " refers to vertex " + std::to_string(v) + " of " +
                     std::to_string(num_vertices));
  };
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (Index v : faces[f]) {
      if (v >= num_vertices) throw out_of_range("face " + std::to_string(f), v);
      add(v, face_markers[f]);
    }
  if (edge_nodes.empty()) return markers;

  // Midside nodes of the face edges: the edges of the faces first, then the cells say which node is on each.
  std::unordered_map<std::uint64_t, Index> midside;
  midside.reserve(faces.size() * 2);
  for (const Triangle& t : faces)
    for (int k = 0; k < 3; ++k) midside.emplace(edge_key(t[k], t[(k + 1) % 3]), kInvalidIndex);
  for (std::size_t c = 0; c < cells.size(); ++c)
    for (int e = 0; e < 6; ++e) {
      if (edge_nodes[c][e] >= num_vertices)
        throw out_of_range("edge node " + std::to_string(e) + " of cell " + std::to_string(c), edge_nodes[c][e]);
      auto it = midside.find(edge_key(cells[c][kEdgeNodeOrder[e][0]], cells[c][kEdgeNodeOrder[e][1]]));
      if (it != midside.end()) it->second = edge_nodes[c][e];
    }
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Index node = midside.at(edge_key(faces[f][k], faces[f][(k + 1) % 3]));
      if (node != kInvalidIndex) add(node, face_markers[f]);
    }
  return markers;
}

}  // namespace gamer
