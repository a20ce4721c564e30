#include "gamer/mesh/surface_mesh.h"

#include <cmath>
#include <string>

namespace gamer {

template class SimplicialComplex<2, SurfaceColors>;

SurfaceMesh surface_from_arrays(const SurfaceArrays& arrays, BuildReport* report) {
  if (!arrays.markers.empty() && arrays.markers.size() != arrays.faces.size())
    throw MeshError("markers: " + std::to_string(arrays.markers.size()) + " markers for " +
                    std::to_string(arrays.faces.size()) + " faces");
  SurfaceMesh mesh;
  for (std::size_t i = 0; i < arrays.vertices.size(); ++i) {
    const Vec3& p = arrays.vertices[i];
    if (!p.allFinite()) throw MeshError("vertex " + std::to_string(i) + " has a non-finite coordinate");
    mesh.add_vertex(SurfaceVertex{p});
  }
  std::vector<SurfaceFace> face_data;
  face_data.reserve(arrays.markers.size());
  for (int m : arrays.markers) face_data.push_back(SurfaceFace{m});
  BuildReport r = mesh.build(arrays.faces, face_data);
  if (report) *report = std::move(r);
  return mesh;
}

SurfaceArrays to_arrays(const SurfaceMesh& mesh, std::vector<Index>* vertex_of_row) {
  SurfaceArrays out;
  std::vector<Index> row(mesh.capacity<0>(), kInvalidIndex);
  out.vertices.reserve(mesh.size<0>());
  if (vertex_of_row) vertex_of_row->clear();
  mesh.for_each<0>([&](VertexId v) {
    row[v.index] = static_cast<Index>(out.vertices.size());
    out.vertices.push_back(mesh.data(v).position);
    if (vertex_of_row) vertex_of_row->push_back(v.index);
  });
  out.faces.reserve(mesh.size<2>());
  out.markers.reserve(mesh.size<2>());
  mesh.for_each<2>([&](FaceId f) {
    const auto& n = mesh.vertices(f);
    out.faces.push_back({row[n[0]], row[n[1]], row[n[2]]});
    out.markers.push_back(mesh.data(f).marker);
  });
  return out;
}

TopologyReport topology(const SurfaceMesh& mesh) {
  TopologyReport r;
  r.vertices = mesh.size<0>();
  r.edges = mesh.size<1>();
  r.faces = mesh.size<2>();
  r.components = mesh.components();
  r.euler_characteristic = mesh.euler_characteristic();
  mesh.for_each<1>([&](EdgeId e) {
    const auto faces = mesh.up(e);
    const auto& n = mesh.vertices(e);
    if (faces.size() == 1) r.boundary_edges.push_back(n);
    if (faces.size() > 2) r.nonmanifold_edges.push_back(n);
    if (faces.size() == 2) {
      // Consistent faces traverse the shared edge in opposite directions.
      auto direction = [&](FaceId f) {
        const auto& t = mesh.vertices(f);
        for (int i = 0; i < 3; ++i)
          if (t[i] == n[0]) return t[(i + 1) % 3] == n[1] ? 1 : -1;
        return 0;
      };
      if (direction(faces[0]) == direction(faces[1])) r.inconsistent_edges.push_back(n);
    }
  });
  for (VertexId v : mesh.nonmanifold_vertices()) r.nonmanifold_vertices.push_back(v.index);
  for (VertexId v : mesh.isolated_vertices()) r.isolated_vertices.push_back(v.index);
  r.orientable = mesh.orientation().orientable;
  return r;
}

}  // namespace gamer
