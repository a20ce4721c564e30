// TetGen .node/.ele/.face writer (file formats of the TetGen 1.5 user manual, section 5.2).
#include <vector>

#include "export/export_common.h"
#include "gamer/export/tet_export.h"

namespace gamer {

std::vector<std::string> write_tetgen(const std::string& base, const TetArrays& m) {
  const std::string node = base + ".node", ele = base + ".ele", face = base + ".face";
  detail::check_mesh(node, m);
  {
    detail::TextOut out(node);
    const bool markers = !m.vertex_markers.empty();
    out << "# written by GAMer: <#points> <dimension> <#attributes> <#boundary markers>";
    out << (markers ? "; marker = vertex marker\n" : "\n");
    out.integer(m.vertices.size()) << (markers ? " 3 0 1\n" : " 3 0 0\n");
    for (std::size_t v = 0; v < m.vertices.size(); ++v) {
      out.integer(v) << ' ';
      out.real(m.vertices[v].x()) << ' ';
      out.real(m.vertices[v].y()) << ' ';
      out.real(m.vertices[v].z());
      if (markers) out << ' ', out.integer(m.vertex_markers[v]);
      out << '\n';
    }
    out.close();
  }
  {
    detail::TextOut out(ele);
    out << "# <#tetrahedra> <nodes per tet> <#attributes>; attribute = cell marker\n";
    out.integer(m.cells.size()) << " 4 1\n";
    for (std::size_t c = 0; c < m.cells.size(); ++c) {
      out.integer(c);
      for (Index v : m.cells[c]) out << ' ', out.integer(v);
      out << ' ';
      out.integer(detail::cell_marker(m, c)) << '\n';
    }
    out.close();
  }
  {
    detail::TextOut out(face);
    out << "# <#faces> <boundary marker (0 or 1)>; marker 0 = unmarked\n";
    out.integer(m.faces.size()) << " 1\n";
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
      out.integer(f);
      for (Index v : m.faces[f]) out << ' ', out.integer(v);
      out << ' ';
      out.integer(m.face_markers[f]) << '\n';
    }
    out.close();
  }
  return {node, ele, face};
}

}  // namespace gamer
