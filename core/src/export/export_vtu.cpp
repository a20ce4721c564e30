// VTK XML UnstructuredGrid writer (VTK file formats, "XML File Formats", version 0.1, ASCII data).
#include <vector>

#include "export/export_common.h"
#include "gamer/export/tet_export.h"

namespace gamer {
namespace {

// One piece: the points (with point data "vertex_markers" when given), the cells and their markers.
void write_piece(const std::string& path, const std::vector<Vec3>& V, const std::vector<int>& vertex_markers,
                 const Index* conn, std::size_t ncells, int nodes, int vtk_type, const std::vector<int>& markers,
                 const char* marker_name) {
  detail::TextOut out(path);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"";
  out.integer(V.size()) << "\" NumberOfCells=\"";
  out.integer(ncells) << "\">\n      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const Vec3& p : V) {
    out.real(p.x()) << ' ';
    out.real(p.y()) << ' ';
    out.real(p.z()) << '\n';
  }
  out << "        </DataArray>\n      </Points>\n      <Cells>\n"
      << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < ncells; ++c) {
    for (int k = 0; k < nodes; ++k) {
      out.integer(conn[c * std::size_t(nodes) + std::size_t(k)]) << (k + 1 < nodes ? ' ' : '\n');
    }
  }
  out << "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < ncells; ++c) out.integer((c + 1) * std::size_t(nodes)) << '\n';
  out << "        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < ncells; ++c) out.integer(vtk_type) << '\n';
  out << "        </DataArray>\n      </Cells>\n";
  if (!vertex_markers.empty()) {
    out << "      <PointData Scalars=\"vertex_markers\">\n"
        << "        <DataArray type=\"Int32\" Name=\"vertex_markers\" format=\"ascii\">\n";
    for (int v : vertex_markers) out.integer(v) << '\n';
    out << "        </DataArray>\n      </PointData>\n";
  }
  out << "      <CellData Scalars=\"" << marker_name << "\">\n"
      << "        <DataArray type=\"Int32\" Name=\"" << marker_name << "\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < ncells; ++c) out.integer(markers.empty() ? 0 : markers[c]) << '\n';
  out << "        </DataArray>\n      </CellData>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  out.close();
}

}  // namespace

std::vector<std::string> write_vtu(const std::string& path, const TetArrays& m) {
  detail::check_mesh(path, m);
  write_piece(path, m.vertices, m.vertex_markers, m.cells.empty() ? nullptr : m.cells[0].data(), m.cells.size(), 4,
              10, m.cell_markers, "cell_markers");
  std::vector<Triangle> faces;
  std::vector<int> markers;
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    if (m.face_markers[f] != kUnmarked) {
      faces.push_back(m.faces[f]);
      markers.push_back(m.face_markers[f]);
    }
  const std::string faces_path = detail::stem_of(path) + "_faces.vtu";
  write_piece(faces_path, m.vertices, m.vertex_markers, faces.empty() ? nullptr : faces[0].data(), faces.size(), 3,
              5, markers, "face_markers");
  return {path, faces_path};
}

}  // namespace gamer
