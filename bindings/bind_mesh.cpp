// pygamer._core.SurfaceMesh and TetMesh: arrays in and out, topology queries. Shapes and dtypes are
// checked by the Python layer (pygamer/_validate.py) before these run; here arrays arrive as
// C-contiguous float64 / int64 / int32.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>

#include "array_convert.h"
#include "bind.h"
#include "fields_dict.h"
#include "gamer/mesh/surface_mesh.h"
#include "gamer/tetrahedralization/tet_mesh.h"

namespace py = pybind11;

namespace gamer::bindings {
namespace {

py::dict build_report_dict(const BuildReport& r) {
  py::dict d;
  d["duplicate_faces_dropped"] = r.duplicate_simplices_dropped;
  d["dropped_faces"] = index_array(r.dropped_inputs);
  d["duplicate_of"] = index_array(r.duplicate_of);
  return d;
}

// Row of every vertex handle in the extracted arrays (handles have gaps after removals).
std::vector<Index> rows_of_handles(const SurfaceMesh& m) {
  std::vector<Index> row(m.capacity<0>(), kInvalidIndex);
  Index next = 0;
  m.for_each<0>([&](VertexId v) { row[v.index] = next++; });
  return row;
}

py::array_t<std::int32_t> edge_rows(const std::vector<std::array<Index, 2>>& edges, const std::vector<Index>& row) {
  py::array_t<std::int32_t> out({static_cast<py::ssize_t>(edges.size()), py::ssize_t(2)});
  auto w = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < edges.size(); ++i)
    for (int j = 0; j < 2; ++j) w(i, j) = static_cast<std::int32_t>(row[edges[i][j]]);
  return out;
}

py::array_t<std::int32_t> vertex_rows(const std::vector<Index>& vs, const std::vector<Index>& row) {
  std::vector<Index> mapped(vs.size());
  for (std::size_t i = 0; i < vs.size(); ++i) mapped[i] = row[vs[i]];
  return index_array(mapped);
}

py::dict orientation_dict(const OrientationReport& r) {
  py::dict d = fields_dict({GAMER_FIELD(r, components), GAMER_FIELD(r, orientable), GAMER_FIELD(r, pseudo_manifold)});
  d["inconsistent_edges"] = r.inconsistent_facets;
  d["flipped"] = r.flipped;
  return d;
}

py::dict topology_dict(const SurfaceMesh& m) {
  TopologyReport t;
  {
    py::gil_scoped_release release;
    t = topology(m);
  }
  const std::vector<Index> row = rows_of_handles(m);
  py::dict d;
  d["n_vertices"] = t.vertices;
  d["n_edges"] = t.edges;
  d["n_faces"] = t.faces;
  d["components"] = t.components;
  d["boundary_edges"] = edge_rows(t.boundary_edges, row);
  d["nonmanifold_edges"] = edge_rows(t.nonmanifold_edges, row);
  d["inconsistent_edges"] = edge_rows(t.inconsistent_edges, row);
  d["nonmanifold_vertices"] = vertex_rows(t.nonmanifold_vertices, row);
  d["isolated_vertices"] = vertex_rows(t.isolated_vertices, row);
  d["orientable"] = t.orientable;
  d["consistently_oriented"] = t.consistently_oriented();
  d["euler_characteristic"] = t.euler_characteristic;
  d["closed"] = t.closed();
  d["manifold"] = t.manifold();
  return d;
}

void bind_surface_mesh(py::module_& m) {
  py::class_<SurfaceMesh>(m, "SurfaceMesh", R"doc(
A triangulated surface in R^3 stored as a colored abstract simplicial complex: vertices with
positions, edges, faces with integer markers (0 = unmarked). Build one with
SurfaceMesh.from_arrays(V, F, markers) or pygamer.read(path).)doc")
      .def_static(
          "_from_arrays",
          [](const py::array_t<double, py::array::c_style>& V, const py::array_t<std::int64_t, py::array::c_style>& F,
             const std::optional<py::array_t<std::int32_t, py::array::c_style>>& markers) {
            SurfaceArrays a;
            a.vertices = vec3_vector(V);
            a.faces = triangle_vector(F);
            if (markers) a.markers.assign(markers->data(), markers->data() + markers->size());
            BuildReport report;
            SurfaceMesh mesh;
            {
              py::gil_scoped_release release;
              mesh = surface_from_arrays(a, &report);
            }
            return py::make_tuple(std::move(mesh), build_report_dict(report));
          },
          py::arg("V"), py::arg("F"), py::arg("markers") = py::none())
      .def_property_readonly(
          "vertices", [](const SurfaceMesh& s) { return vec3_array(to_arrays(s).vertices); },
          "Vertex positions, (n, 3) float64 (a copy), rows in handle order.")
      .def_property_readonly(
          "faces", [](const SurfaceMesh& s) { return triangle_array(to_arrays(s).faces); },
          "Faces as rows of the vertices array, (m, 3) int32, counter-clockwise seen from outside.")
      .def_property_readonly(
          "markers", [](const SurfaceMesh& s) { return int_array(to_arrays(s).markers); },
          "Face markers, (m,) int32; 0 means unmarked.")
      .def("_set_vertices",
           [](SurfaceMesh& s, const py::array_t<double, py::array::c_style>& V) {
             const auto pts = vec3_vector(V);
             if (pts.size() != s.size<0>())
               throw MeshError("set_vertices: " + std::to_string(pts.size()) + " positions for " +
                               std::to_string(s.size<0>()) + " vertices");
             std::size_t i = 0;
             s.for_each<0>([&](VertexId v) { s.data(v).position = pts[i++]; });
           })
      .def("_set_markers",
           [](SurfaceMesh& s, const py::array_t<std::int32_t, py::array::c_style>& markers) {
             if (static_cast<std::size_t>(markers.size()) != s.size<2>())
               throw MeshError("set_markers: " + std::to_string(markers.size()) + " markers for " +
                               std::to_string(s.size<2>()) + " faces");
             const std::int32_t* p = markers.data();
             s.for_each<2>([&](FaceId f) { s.data(f).marker = *p++; });
           })
      .def_property_readonly("n_vertices", [](const SurfaceMesh& s) { return s.size<0>(); }, "Number of vertices.")
      .def_property_readonly("n_edges", [](const SurfaceMesh& s) { return s.size<1>(); }, "Number of edges.")
      .def_property_readonly("n_faces", [](const SurfaceMesh& s) { return s.size<2>(); }, "Number of faces.")
      .def_property_readonly("euler_characteristic", &SurfaceMesh::euler_characteristic,
                             "V - E + F (2 for a closed surface of genus 0).")
      .def("topology", &topology_dict, R"doc(
Everything Check Topology shows, as a dict: n_vertices, n_edges, n_faces, components,
boundary_edges (k,2) int32, nonmanifold_edges (k,2), inconsistent_edges (k,2) (the two faces of the
edge disagree on orientation), nonmanifold_vertices (k,), isolated_vertices (k,), orientable,
consistently_oriented, euler_characteristic, closed, manifold. Indices are rows of `vertices`.)doc")
      .def(
          "components",
          [](const SurfaceMesh& s) {
            std::vector<Index> comp;
            const std::size_t n = s.components(&comp);
            std::vector<Index> per_face;
            per_face.reserve(s.size<2>());
            s.for_each<2>([&](FaceId f) { per_face.push_back(comp[f.index]); });
            return py::make_tuple(n, index_array(per_face));
          },
          "(count, label per face (m,) int32): faces are connected when they share a vertex.")
      .def("orientation", [](const SurfaceMesh& s) { return orientation_dict(s.orientation()); },
           "Report on face orientation without changing anything.")
      .def(
          "orient", [](SurfaceMesh& s) { return orientation_dict(s.orient()); },
          "Flips faces so every orientable component is consistent; returns the report (flipped = count).")
      .def("validate", &SurfaceMesh::validate, "Checks every internal invariant; raises MeshError if one fails.")
      .def("copy", [](const SurfaceMesh& s) { return SurfaceMesh(s); },
           "An independent copy (positions, faces, markers and domain settings).")
      .def("__copy__", [](const SurfaceMesh& s) { return SurfaceMesh(s); })
      .def("__deepcopy__", [](const SurfaceMesh& s, py::dict) { return SurfaceMesh(s); })
      .def_property(
          "domain_marker", [](const SurfaceMesh& s) { return s.global().marker; },
          [](SurfaceMesh& s, int v) { s.global().marker = v; }, "Region marker of the tetrahedra inside.")
      .def_property(
          "is_hole", [](const SurfaceMesh& s) { return s.global().is_hole; },
          [](SurfaceMesh& s, bool v) { s.global().is_hole = v; }, "The inside is a hole (gets no tetrahedra).")
      .def_property(
          "max_volume", [](const SurfaceMesh& s) { return s.global().max_volume; },
          [](SurfaceMesh& s, std::optional<double> v) { s.global().max_volume = v; },
          "Volume constraint of the tetrahedra inside, or None.")
      .def_property(
          "region_point",
          [](const SurfaceMesh& s) -> std::optional<std::array<double, 3>> {
            if (!s.global().region_point) return std::nullopt;
            const Vec3& p = *s.global().region_point;
            return std::array<double, 3>{p.x(), p.y(), p.z()};
          },
          [](SurfaceMesh& s, std::optional<std::array<double, 3>> p) {
            s.global().region_point = p ? std::optional<Vec3>(Vec3((*p)[0], (*p)[1], (*p)[2])) : std::nullopt;
          },
          "A point strictly inside the domain, or None to find one automatically.")
      .def("__repr__", [](const SurfaceMesh& s) {
        return "<pygamer.SurfaceMesh: " + std::to_string(s.size<0>()) + " vertices, " +
               std::to_string(s.size<1>()) + " edges, " + std::to_string(s.size<2>()) + " faces>";
      });
}

void bind_tet_mesh(py::module_& m) {
  py::class_<TetMesh>(m, "TetMesh", R"doc(
A tetrahedral mesh in R^3 with the same simplicial-complex API as SurfaceMesh: vertices, edges,
triangles (with boundary/interface markers), tetrahedra (with region markers).)doc")
      .def_static(
          "_from_arrays",
          [](const py::array_t<double, py::array::c_style>& V, const py::array_t<std::int64_t, py::array::c_style>& T,
             const std::optional<py::array_t<std::int32_t, py::array::c_style>>& cell_markers,
             const std::optional<py::array_t<std::int64_t, py::array::c_style>>& faces,
             const std::optional<py::array_t<std::int32_t, py::array::c_style>>& face_markers,
             const std::optional<py::array_t<std::int32_t, py::array::c_style>>& vertex_markers) {
            TetArrays a;
            a.vertices = vec3_vector(V);
            a.cells = tet_vector(T);
            if (cell_markers) a.cell_markers.assign(cell_markers->data(), cell_markers->data() + cell_markers->size());
            if (faces) a.faces = triangle_vector(*faces);
            if (face_markers) a.face_markers.assign(face_markers->data(), face_markers->data() + face_markers->size());
            if (vertex_markers)
              a.vertex_markers.assign(vertex_markers->data(), vertex_markers->data() + vertex_markers->size());
            BuildReport report;
            TetMesh mesh;
            {
              py::gil_scoped_release release;
              mesh = tet_from_arrays(a, &report);
            }
            return py::make_tuple(std::move(mesh), report.duplicate_simplices_dropped);
          },
          py::arg("V"), py::arg("T"), py::arg("cell_markers") = py::none(), py::arg("faces") = py::none(),
          py::arg("face_markers") = py::none(), py::arg("vertex_markers") = py::none())
      .def_property_readonly("vertices", [](const TetMesh& t) { return vec3_array(to_arrays(t).vertices); },
                             "Vertex positions, (n, 3) float64.")
      .def_property_readonly("cells", [](const TetMesh& t) { return tet_array(to_arrays(t).cells); },
                             "Tetrahedra as rows of vertices, (c, 4) int32, positively oriented.")
      .def_property_readonly("cell_markers", [](const TetMesh& t) { return int_array(to_arrays(t).cell_markers); },
                             "Region marker per tetrahedron, (c,) int32.")
      .def_property_readonly("faces", [](const TetMesh& t) { return triangle_array(to_arrays(t).faces); },
                             "Marked triangles (boundary and interfaces), (k, 3) int32.")
      .def_property_readonly("face_markers", [](const TetMesh& t) { return int_array(to_arrays(t).face_markers); },
                             "Marker of each row of faces, (k,) int32 (never 0).")
      .def_property_readonly(
          "vertex_markers", [](const TetMesh& t) { return int_array(to_arrays(t).vertex_markers); },
          "Marker of each vertex, (n,) int32 (0 = unmarked; see docs/tetrahedralization.md).")
      .def_property_readonly("n_vertices", [](const TetMesh& t) { return t.size<0>(); }, "Number of vertices.")
      .def_property_readonly("n_edges", [](const TetMesh& t) { return t.size<1>(); }, "Number of edges.")
      .def_property_readonly("n_faces", [](const TetMesh& t) { return t.size<2>(); },
                             "Number of triangles of the complex (all of them, marked or not).")
      .def_property_readonly("n_cells", [](const TetMesh& t) { return t.size<3>(); }, "Number of tetrahedra.")
      .def_property_readonly("euler_characteristic", &TetMesh::euler_characteristic,
                             "V - E + F - C (1 for a tetrahedralized ball).")
      .def_property_readonly("n_boundary_faces", [](const TetMesh& t) { return t.boundary_facets().size(); },
                             "Number of triangles with exactly one tetrahedron.")
      .def("orientation", [](const TetMesh& t) { return orientation_dict(t.orientation()); },
           "Report on tetrahedron orientation without changing anything (as SurfaceMesh.orientation).")
      .def("orient", [](TetMesh& t) { return orientation_dict(t.orient()); },
           "Reorders tetrahedra so every component is consistent; returns the report (flipped = count).")
      .def("validate", &TetMesh::validate, "Checks every internal invariant; raises MeshError if one fails.")
      .def("__repr__", [](const TetMesh& t) {
        return "<pygamer.TetMesh: " + std::to_string(t.size<0>()) + " vertices, " + std::to_string(t.size<3>()) +
               " tetrahedra>";
      });
}

}  // namespace

void bind_mesh(py::module_& m) {
  bind_surface_mesh(m);
  bind_tet_mesh(m);
}

}  // namespace gamer::bindings
