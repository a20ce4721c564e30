// Legacy DOLFIN XML writer (format of DOLFIN 1.x-2019 XMLMesh / XMLMeshValueCollection).
#include <array>
#include <limits>
#include <vector>

#include "export_common.h"
#include "gamer/tet_export.h"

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
    out << "        <value cell_index=\"";
    out.integer(where[f].first) << "\" local_entity=\"";
    out.integer(where[f].second) << "\" value=\"";
    out.integer(m.face_markers[f]) << "\" />\n";
  }
  out << "      </mesh_value_collection>\n";
  out << "      <mesh_value_collection name=\"m\" type=\"" << type << "\" dim=\"3\" size=\"";
  out.integer(m.cell_markers.empty() ? 0 : m.cells.size()) << "\">\n";
  for (std::size_t c = 0; c < m.cell_markers.size(); ++c) {
    out << "        <value cell_index=\"";
    out.integer(c) << "\" local_entity=\"0\" value=\"";
    out.integer(m.cell_markers[c]) << "\" />\n";
  }
  out << "      </mesh_value_collection>\n    </domains>\n  </mesh>\n</dolfin>\n";
  out.close();
  return {path};
}

}  // namespace gamer
