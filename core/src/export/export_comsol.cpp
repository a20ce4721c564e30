// COMSOL Multiphysics text mesh writer (.mphtxt; COMSOL Multiphysics Programming Reference Manual,
// "The COMSOL File Format": serialized Mesh object, class version 4).
#include <vector>

#include "export/export_common.h"
#include "gamer/export/tet_export.h"

namespace gamer {

std::vector<std::string> write_comsol_mphtxt(const std::string& path, const TetArrays& m) {
  detail::check_mesh(path, m);
  std::vector<std::size_t> marked;
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    if (m.face_markers[f] != kUnmarked) marked.push_back(f);
  detail::TextOut out(path);
  out << "# Created by GAMer\n\n# Major & minor version\n0 1\n1 # number of tags\n# Tags\n5 mesh1\n"
      << "1 # number of types\n# Types\n3 obj\n\n# --------- Object 0 ----------\n\n0 0 1\n"
      << "4 Mesh # class\n4 # version\n3 # sdim\n";
  out.integer(m.vertices.size()) << " # number of mesh vertices\n0 # lowest mesh vertex index\n\n# Mesh vertex coordinates\n";
  for (const Vec3& p : m.vertices) {
    out.real(p.x()) << ' ';
    out.real(p.y()) << ' ';
    out.real(p.z()) << '\n';
  }
  out << "\n2 # number of element types\n\n# Type #0\n\n3 tet # type name\n\n\n4 # number of vertices per element\n";
  out.integer(m.cells.size()) << " # number of elements\n# Elements\n";
  for (const auto& t : m.cells) {
    out.integer(t[0]) << ' ';
    out.integer(t[1]) << ' ';
    out.integer(t[2]) << ' ';
    out.integer(t[3]) << '\n';
  }
  out << '\n';
  out.integer(m.cells.size()) << " # number of geometric entity indices\n# Geometric entity indices\n";
  for (std::size_t c = 0; c < m.cells.size(); ++c) out.integer(detail::cell_marker(m, c)) << '\n';
  out << "\n# Type #1\n\n3 tri # type name\n\n\n3 # number of vertices per element\n";
  out.integer(marked.size()) << " # number of elements\n# Elements\n";
  for (std::size_t f : marked) {
    out.integer(m.faces[f][0]) << ' ';
    out.integer(m.faces[f][1]) << ' ';
    out.integer(m.faces[f][2]) << '\n';
  }
  out << '\n';
  out.integer(marked.size()) << " # number of geometric entity indices\n# Geometric entity indices\n";
  for (std::size_t f : marked) out.integer(m.face_markers[f]) << '\n';
  out.close();
  return {path};
}

}  // namespace gamer
