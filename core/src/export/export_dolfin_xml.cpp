// Legacy DOLFIN XML writer (format of DOLFIN 1.x-2019 XMLMesh / XMLMeshValueCollection).
#include <array>
#include <limits>
#include <vector>

#include "export/export_common.h"
#include "gamer/export/tet_export.h"

namespace gamer {

std::vector<std::string> write_dolfin_xml(const std::string& path, const TetArrays& m) {
  detail::check_mesh(path, m);
  // Marked faces by their sorted vertices; each is attached to the first cell that has it.
  std::unordered_map<Triangle, std::size_t, detail::SortedTriHash> marked;
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    if (m.face_markers[f] != kUnmarked) marked.emplace(detail::sorted_triangle(m.faces[f]), f);
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  std::vector<std::pair<std::size_t, int>> where(m.faces.size(), {kNone, 0});
  bool negative = false;
  for (int v : m.cell_markers) negative |= v < 0;
  for (int v : m.face_markers) negative |= v < 0;
  for (int v : m.vertex_markers) negative |= v < 0;
  // Marked vertices are attached to the first cell that has them: (cell, local vertex of the ordered cell).
  std::vector<std::pair<std::size_t, int>> vertex_at(m.vertex_markers.size(), {kNone, 0});
  std::size_t marked_vertices = 0;
  for (int v : m.vertex_markers) marked_vertices += v != kUnmarked;

  detail::TextOut out(path);
  out << "<?xml version=\"1.0\"?>\n<dolfin xmlns:dolfin=\"http://fenicsproject.org\">\n"
      << "  <mesh celltype=\"tetrahedron\" dim=\"3\">\n    <vertices size=\"";
  out.integer(m.vertices.size()) << "\">\n";
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    out << "      <vertex index=\"";
    out.integer(v) << "\" x=\"";
    out.real(m.vertices[v].x()) << "\" y=\"";
    out.real(m.vertices[v].y()) << "\" z=\"";
    out.real(m.vertices[v].z()) << "\" />\n";
  }
  out << "    </vertices>\n    <cells size=\"";
  out.integer(m.cells.size()) << "\">\n";
  for (std::size_t c = 0; c < m.cells.size(); ++c) {
    Tetrahedron t = m.cells[c];
    std::sort(t.begin(), t.end());  // DOLFIN's ordered cells
    out << "      <tetrahedron index=\"";
    out.integer(c) << '"';
    for (int k = 0; k < 4; ++k) {
      out << " v" << char('0' + k) << "=\"";
      out.integer(t[k]) << '"';
    }
    out << " />\n";
    if (marked_vertices)
      for (int k = 0; k < 4; ++k)
        if (m.vertex_markers[t[k]] != kUnmarked && vertex_at[t[k]].first == kNone) vertex_at[t[k]] = {c, k};
    if (!marked.empty())
      for (int i = 0; i < 4; ++i) {
        // Local facet i is opposite the i-th vertex of the ordered cell; the others stay sorted.
        Triangle key;
        for (int k = 0, j = 0; k < 4; ++k)
          if (k != i) key[j++] = t[k];
        auto it = marked.find(key);
        if (it != marked.end() && where[it->second].first == kNone) where[it->second] = {c, i};
      }
  }
  out << "    </cells>\n    <domains>\n";
  // One entry of a mesh_value_collection: the entity is the local_entity-th of its dimension in the cell.
  const auto value = [&out](std::size_t cell, int local_entity, int marker) {
    out << "        <value cell_index=\"";
    out.integer(cell) << "\" local_entity=\"";
    out.integer(local_entity) << "\" value=\"";
    out.integer(marker) << "\" />\n";
  };
  const char* type = negative ? "int" : "uint";
  out << "      <mesh_value_collection name=\"m\" type=\"" << type << "\" dim=\"2\" size=\"";
  out.integer(marked.size()) << "\">\n";
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    if (m.face_markers[f] == kUnmarked) continue;
    if (where[f].first == kNone) {
      // A duplicate of another marked face, or a face of no cell.
      if (marked.at(detail::sorted_triangle(m.faces[f])) != f) continue;
      throw FileError(path, 0, "face " + std::to_string(f) + " is not a face of any cell");
    }
    value(where[f].first, where[f].second, m.face_markers[f]);
  }
  out << "      </mesh_value_collection>\n";
  out << "      <mesh_value_collection name=\"m\" type=\"" << type << "\" dim=\"3\" size=\"";
  out.integer(m.cell_markers.empty() ? 0 : m.cells.size()) << "\">\n";
  for (std::size_t c = 0; c < m.cell_markers.size(); ++c) {
    value(c, 0, m.cell_markers[c]);
  }
  out << "      </mesh_value_collection>\n";
  if (!m.vertex_markers.empty()) {
    out << "      <mesh_value_collection name=\"m\" type=\"" << type << "\" dim=\"0\" size=\"";
    out.integer(marked_vertices) << "\">\n";
    for (std::size_t v = 0; v < m.vertex_markers.size(); ++v) {
      if (m.vertex_markers[v] == kUnmarked) continue;
      if (vertex_at[v].first == kNone)
        throw FileError(path, 0, "vertex " + std::to_string(v) + " has marker " + std::to_string(m.vertex_markers[v]) +
                                     " but belongs to no cell");
      value(vertex_at[v].first, vertex_at[v].second, m.vertex_markers[v]);
    }
    out << "      </mesh_value_collection>\n";
  }
  out << "    </domains>\n  </mesh>\n</dolfin>\n";
  out.close();
  return {path};
}

}  // namespace gamer
