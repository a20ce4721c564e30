#include "gamer/tetrahedralization/tet_mesh.h"

#include <string>

namespace gamer {

template class SimplicialComplex<3, TetColors>;

TetMesh tet_from_arrays(const TetArrays& arrays, BuildReport* report) {
  if (!arrays.cell_markers.empty() && arrays.cell_markers.size() != arrays.cells.size())
    throw MeshError("cell_markers: " + std::to_string(arrays.cell_markers.size()) + " markers for " +
                    std::to_string(arrays.cells.size()) + " cells");
  if (arrays.face_markers.size() != arrays.faces.size())
    throw MeshError("face_markers: " + std::to_string(arrays.face_markers.size()) + " markers for " +
                    std::to_string(arrays.faces.size()) + " faces");
  if (!arrays.vertex_markers.empty() && arrays.vertex_markers.size() != arrays.vertices.size())
    throw MeshError("vertex_markers: " + std::to_string(arrays.vertex_markers.size()) + " markers for " +
                    std::to_string(arrays.vertices.size()) + " vertices");
  TetMesh mesh;
  mesh.reserve_vertices(arrays.vertices.size());
  for (std::size_t i = 0; i < arrays.vertices.size(); ++i) {
    if (!arrays.vertices[i].allFinite())
      throw MeshError("vertex " + std::to_string(i) + " has a non-finite coordinate");
    const int marker = arrays.vertex_markers.empty() ? kUnmarked : arrays.vertex_markers[i];
    mesh.add_vertex(TetVertex{arrays.vertices[i], marker});
  }
  std::vector<TetCell> cells;
  cells.reserve(arrays.cell_markers.size());
  for (int m : arrays.cell_markers) cells.push_back(TetCell{m});
  BuildReport r = mesh.build(arrays.cells, cells);
  for (std::size_t i = 0; i < arrays.faces.size(); ++i) {
    FaceId f = mesh.find<2>(arrays.faces[i]);
    if (!f.valid())
      throw MeshError("face " + std::to_string(i) + " (" + std::to_string(arrays.faces[i][0]) + ", " +
                      std::to_string(arrays.faces[i][1]) + ", " + std::to_string(arrays.faces[i][2]) +
                      ") is not a face of any tetrahedron");
    mesh.data(f).marker = arrays.face_markers[i];
  }
  if (report) *report = std::move(r);
  return mesh;
}

TetArrays to_arrays(const TetMesh& mesh) {
  TetArrays out;
  std::vector<Index> row(mesh.capacity<0>(), kInvalidIndex);
  mesh.for_each<0>([&](VertexId v) {
    row[v.index] = static_cast<Index>(out.vertices.size());
    out.vertices.push_back(mesh.data(v).position);
    out.vertex_markers.push_back(mesh.data(v).marker);
  });
  mesh.for_each<3>([&](CellId c) {
    const auto& n = mesh.vertices(c);
    out.cells.push_back({row[n[0]], row[n[1]], row[n[2]], row[n[3]]});
    out.cell_markers.push_back(mesh.data(c).marker);
  });
  mesh.for_each<2>([&](FaceId f) {
    if (mesh.data(f).marker == kUnmarked) return;
    const auto& n = mesh.vertices(f);
    out.faces.push_back({row[n[0]], row[n[1]], row[n[2]]});
    out.face_markers.push_back(mesh.data(f).marker);
  });
  return out;
}

double signed_volume(const TetMesh& mesh, CellId c) {
  const auto& n = mesh.vertices(c);
  const Vec3& a = mesh.data(VertexId(n[0])).position;
  return (mesh.data(VertexId(n[1])).position - a)
             .cross(mesh.data(VertexId(n[2])).position - a)
             .dot(mesh.data(VertexId(n[3])).position - a) /
         6.0;
}

}  // namespace gamer
