// pygamer._core.read_surface_arrays / write_surface_arrays: surface mesh files <-> numpy arrays.
// pygamer.read(path) and SurfaceMesh.write(path) (bindings/pygamer/mesh.py) wrap these.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "array_convert.h"
#include "bind.h"
#include "fields_dict.h"
#include "gamer/io/io.h"

namespace py = pybind11;

namespace gamer::bindings {
namespace {

std::string fs_path(const py::object& path) {
  py::module_ os = py::module_::import("os");
  return os.attr("fsdecode")(os.attr("fspath")(path)).cast<std::string>();
}

std::string shape_of(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

py::dict report_dict(const ReadReport& r, bool has_markers) {
  py::dict d = fields_dict({GAMER_FIELD(r, format), GAMER_FIELD(r, encoding), GAMER_FIELD(r, input_vertices),
      GAMER_FIELD(r, input_faces), GAMER_FIELD(r, polygons_triangulated), GAMER_FIELD(r, degenerate_faces_dropped),
      GAMER_FIELD(r, first_degenerate_line), GAMER_FIELD(r, first_degenerate_face),
      GAMER_FIELD(r, degenerate_triangles_skipped), GAMER_FIELD(r, welded_vertices), GAMER_FIELD(r, group_names),
      GAMER_FIELD(r, group_markers), GAMER_FIELD(r, marker_property), GAMER_FIELD(r, missing_vertex_faces_dropped),
      GAMER_FIELD(r, missing_vertex_ids), GAMER_FIELD(r, first_missing_vertex_line),
      GAMER_FIELD(r, unrecognized_lines_skipped), GAMER_FIELD(r, first_unrecognized_line),
      GAMER_FIELD(r, non_surface_cells_skipped), GAMER_FIELD(r, notes)});
  d["markers_in_file"] = has_markers;
  return d;
}

py::tuple read_surface_arrays(const py::object& path_obj, bool groups_as_markers) {
  const std::string path = fs_path(path_obj);
  SurfaceArrays m;
  ReadReport r;
  {
    py::gil_scoped_release release;
    m = read_surface(path, ReadOptions{groups_as_markers}, &r);
  }
  if (m.vertices.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw FileError(path, 0, "too many vertices for int32 face indices");
  const bool has_markers = !m.markers.empty();
  if (!has_markers) m.markers.assign(m.faces.size(), kUnmarked);
  return py::make_tuple(vec3_array(m.vertices), triangle_array(m.faces), int_array(m.markers), report_dict(r, has_markers));
}

void write_surface_arrays(const py::object& path_obj, const py::object& V_obj, const py::object& F_obj,
                          const py::object& markers_obj, bool binary) {
  const std::string path = fs_path(path_obj);
  py::array V = py::array::ensure(V_obj);
  if (!V) throw py::value_error("V must be an array of shape (n, 3)");
  if (V.ndim() != 2 || V.shape(1) != 3) throw py::value_error("V must have shape (n, 3), got shape " + shape_of(V));
  const char vk = V.dtype().kind();
  if (vk != 'f' && vk != 'i' && vk != 'u') throw py::value_error("V must hold real numbers, got dtype " + py::str(V.dtype()).cast<std::string>());
  auto Vd = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(V);
  py::array F = py::array::ensure(F_obj);
  if (!F) throw py::value_error("F must be an integer array of shape (m, 3)");
  if (F.size() == 0 && F.ndim() == 1) F = F.attr("reshape")(0, 3);
  if (F.ndim() != 2 || F.shape(1) != 3) throw py::value_error("F must have shape (m, 3), got shape " + shape_of(F));
  const char fk = F.dtype().kind();
  if (fk != 'i' && fk != 'u') throw py::value_error("F must be an integer array, got dtype " + py::str(F.dtype()).cast<std::string>());
  auto Fi = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(F);

  SurfaceArrays m;
  const std::size_t nv = static_cast<std::size_t>(Vd.shape(0)), nf = static_cast<std::size_t>(Fi.shape(0));
  m.vertices.resize(nv);
  const double* vp = Vd.data();
  for (std::size_t i = 0; i < nv; ++i, vp += 3) {
    if (!std::isfinite(vp[0]) || !std::isfinite(vp[1]) || !std::isfinite(vp[2]))
      throw py::value_error("V row " + std::to_string(i) + " is not finite");
    m.vertices[i] = Vec3(vp[0], vp[1], vp[2]);
  }
  m.faces.resize(nf);
  const std::int64_t* fp = Fi.data();
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k, ++fp) {
      if (*fp < 0 || static_cast<std::uint64_t>(*fp) >= nv)
        throw py::value_error("F row " + std::to_string(f) + " refers to vertex " + std::to_string(*fp) + ", but there are " +
                              std::to_string(nv) + " vertices");
      m.faces[f][k] = static_cast<Index>(*fp);
    }
  if (!markers_obj.is_none()) {
    py::array mk = py::array::ensure(markers_obj);
    if (!mk || mk.ndim() != 1 || static_cast<std::size_t>(mk.shape(0)) != nf)
      throw py::value_error("markers must have shape (" + std::to_string(nf) + ",) (one per face), got shape " +
                            (mk ? shape_of(mk) : std::string("?")));
    const char mkk = mk.dtype().kind();
    if (mkk != 'i' && mkk != 'u') throw py::value_error("markers must be an integer array, got dtype " + py::str(mk.dtype()).cast<std::string>());
    auto mi = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(mk);
    m.markers.resize(nf);
    for (std::size_t f = 0; f < nf; ++f) {
      const std::int64_t v = mi.data()[f];
      if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
        throw py::value_error("markers must fit in 32-bit integers (markers[" + std::to_string(f) + "] = " + std::to_string(v) + ")");
      m.markers[f] = static_cast<int>(v);
    }
  }
  py::gil_scoped_release release;
  write_surface(path, m, WriteOptions{binary});
}

}  // namespace

void bind_io(py::module_& m) {
  m.def("read_surface_arrays", &read_surface_arrays, py::arg("path"), py::arg("groups_as_markers") = true,
        R"doc(Read a surface mesh file (.off, .obj, .ply, .stl, .mesh, .vtk; format from the extension, any case).

Returns (V, F, markers, report): V (n, 3) float64, F (m, 3) int32 (polygons fan-triangulated,
winding kept), markers (m,) int32 (0 where the file holds none; report["markers_in_file"] says
whether it held any: PLY int face property marker/label, OBJ g/usemtl groups, VTK integer CELL_DATA
marker/label), and a dict of what
the reader did (format, encoding, input_vertices, input_faces, polygons_triangulated,
degenerate_faces_dropped, first_degenerate_line, welded_vertices, group_names, group_markers,
marker_property, missing_vertex_faces_dropped / missing_vertex_ids / first_missing_vertex_line
(.mesh faces naming undefined vertex ids), unrecognized_lines_skipped, non_surface_cells_skipped, notes, ...). OBJ groups become markers 1, 2, ... in order of their first face
(GAMer's own "marker_<m>" groups give m) when groups_as_markers.
Raises FileError "<file>:<line>: expected ..." on malformed input.)doc");
  m.def("write_surface_arrays", &write_surface_arrays, py::arg("path"), py::arg("V"), py::arg("F"),
        py::arg("markers") = py::none(), py::arg("binary") = true,
        R"doc(Write a surface mesh file; the format comes from the extension (.off, .obj, .ply, .stl, .mesh, .vtk).

V (n, 3) float, F (m, 3) integer rows of V, markers (m,) integer or None. Markers are kept by PLY
(int face property "marker"), OBJ ("g marker_<m>") and VTK (CELL_DATA SCALARS marker int); OFF, STL
and .mesh cannot hold them. binary applies to PLY and VTK (float64 coordinates, exact) and STL (float32 by the format; ASCII STL is exact).
Text coordinates use the shortest form that reads back bit-exactly. Raises ValueError for bad
arrays, FileError if the file cannot be written.)doc");
}

}  // namespace gamer::bindings
