// pygamer bindings of the tetrahedralization area: tetrahedralize, region points, tet quality, writers.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>

#include "array_convert.h"
#include "bind.h"
#include "fields_dict.h"
#include "gamer/error.h"
#include "gamer/export/tet_export.h"
#include "gamer/mesh/surface_mesh.h"
#include "gamer/tetrahedralization/region_point.h"
#include "gamer/tetrahedralization/tet_bounds.h"
#include "gamer/tetrahedralization/tet_mesh.h"
#include "gamer/tetrahedralization/tet_quality.h"
#include "gamer/tetrahedralization/tetrahedralize.h"

namespace py = pybind11;

namespace gamer::bindings {
namespace {

template <class T>
T get_or(const py::dict& d, const char* key, T fallback) {
  return d.contains(key) && !d[key].is_none() ? d[key].cast<T>() : fallback;
}

std::vector<Domain> to_domains(const py::list& list) {
  std::vector<Domain> ds;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string what = "domains[" + std::to_string(i) + "]";
    if (py::isinstance<SurfaceMesh>(list[i])) {
      // A SurfaceMesh carries its own domain settings: no copy into numpy arrays and back.
      const SurfaceMesh& mesh = list[i].cast<const SurfaceMesh&>();
      const DomainSettings& g = mesh.global();
      ds.push_back(Domain{to_arrays(mesh), g.marker, g.is_hole, g.max_volume, g.region_point});
      continue;
    }
    if (!py::isinstance<py::dict>(list[i]))
      throw py::type_error(what + " must be a SurfaceMesh or a dict with keys V, F, ...");
    py::dict d = list[i].cast<py::dict>();
    for (auto item : d) {
      const std::string key = py::str(item.first);
      if (key != "V" && key != "F" && key != "markers" && key != "marker" && key != "is_hole" &&
          key != "max_volume" && key != "region_point")
        throw py::value_error(what + ": unknown key '" + key +
                              "' (expected V, F, markers, marker, is_hole, max_volume, region_point)");
    }
    if (!d.contains("V") || !d.contains("F")) throw py::value_error(what + " needs 'V' (n,3) and 'F' (m,3)");
    Domain dom;
    dom.surface.vertices = vec3_arg(d["V"], what + "['V']");
    dom.surface.faces = index_rows_arg<3>(d["F"], dom.surface.vertices.size(), what + "['F']");
    if (d.contains("markers"))
      dom.surface.markers = markers_arg(d["markers"], dom.surface.faces.size(), what + "['markers']");
    dom.marker = get_or<int>(d, "marker", dom.marker);
    dom.is_hole = get_or<bool>(d, "is_hole", false);
    if (d.contains("max_volume") && !d["max_volume"].is_none()) dom.max_volume = d["max_volume"].cast<double>();
    if (d.contains("region_point") && !d["region_point"].is_none()) {
      auto p = d["region_point"].cast<std::vector<double>>();
      if (p.size() != 3) throw py::value_error(what + "['region_point'] must have 3 coordinates");
      dom.region_point = Vec3(p[0], p[1], p[2]);
    }
    ds.push_back(std::move(dom));
  }
  return ds;
}

TetArrays to_tet_arrays(const py::handle& V, const py::handle& cells, const py::handle& cell_markers,
                        const py::handle& faces, const py::handle& face_markers, const py::handle& vertex_markers) {
  TetArrays m;
  m.vertices = vec3_arg(V, "vertices");
  m.cells = index_rows_arg<4>(cells, m.vertices.size(), "cells");
  m.cell_markers = markers_arg(cell_markers, m.cells.size(), "cell_markers");
  if (!faces.is_none()) {
    m.faces = index_rows_arg<3>(faces, m.vertices.size(), "faces");
    m.face_markers = face_markers.is_none() ? std::vector<int>(m.faces.size(), kUnmarked)
                                            : markers_arg(face_markers, m.faces.size(), "face_markers");
  }
  m.vertex_markers = markers_arg(vertex_markers, m.vertices.size(), "vertex_markers");
  return m;
}

MarkerNames to_names(const py::object& cell_names, const py::object& face_names) {
  MarkerNames n;
  if (!cell_names.is_none()) n.cells = cell_names.cast<std::map<int, std::string>>();
  if (!face_names.is_none()) n.faces = face_names.cast<std::map<int, std::string>>();
  return n;
}

// TetBoundsReport as a dict (the same field names).
py::dict bounds_dict(const TetBoundsReport& b) {
  py::dict d = fields_dict({GAMER_FIELD(b, met), GAMER_FIELD(b, message), GAMER_FIELD(b, asked_min_dihedral),
      GAMER_FIELD(b, asked_max_radius_edge), GAMER_FIELD(b, min_dihedral), GAMER_FIELD(b, max_radius_edge),
      GAMER_FIELD(b, cells_below_dihedral), GAMER_FIELD(b, cells_above_radius_edge),
      GAMER_FIELD(b, bad_cells_on_surface), GAMER_FIELD(b, bad_cells_all_on_surface), GAMER_FIELD(b, worst_cell)});
  d["worst_centroid"] = py::make_tuple(b.worst_centroid.x(), b.worst_centroid.y(), b.worst_centroid.z());
  return d;
}

py::list vec3_list(const std::vector<Vec3>& v) {
  py::list l;
  for (const auto& p : v) l.append(py::make_tuple(p.x(), p.y(), p.z()));
  return l;
}

// The core's tetrahedralize on Python arguments, the GIL released while it runs: options from a
// TetOptions and/or its fields as keywords (an unknown keyword is a ValueError naming it), progress
// called with the GIL held (a Python exception it raises, or Ctrl-C, cancels and is raised again).
// *used gets the options it ran with.
TetResult run_tetrahedralize(const py::list& domains, const std::optional<TetOptions>& options,
                             const py::object& progress, const py::kwargs& kwargs, TetOptions* used) {
  py::object opt_obj = py::cast(options.value_or(TetOptions()));
  for (auto item : kwargs) {
    const std::string key = py::str(item.first);
    if (!py::hasattr(opt_obj, key.c_str()))
      throw py::value_error("tetrahedralize: unknown option '" + key + "' (see pygamer.TetOptions)");
    opt_obj.attr(key.c_str()) = item.second;
  }
  *used = opt_obj.cast<TetOptions>();
  const std::vector<Domain> ds = to_domains(domains);
  std::optional<py::error_already_set> py_error;
  ProgressCallback cb = [&](double f, const std::string& what) {
    py::gil_scoped_acquire gil;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!progress.is_none()) {
        py::object r = progress(f, what);
        if (!r.is_none() && !r.cast<bool>()) return false;
      }
      return true;
    } catch (py::error_already_set& e) {
      py_error.emplace(std::move(e));
      return false;
    }
  };
  try {
    py::gil_scoped_release release;
    return tetrahedralize(ds, *used, cb);
  } catch (const Cancelled&) {
    if (py_error) throw *py_error;
    throw;
  }
}

py::dict stats_dict(const TetStats& s, bool quality) {
  py::dict st;
  put_fields(st, {GAMER_FIELD(s, num_vertices), GAMER_FIELD(s, num_cells), GAMER_FIELD(s, num_faces),
      GAMER_FIELD(s, num_regions), GAMER_FIELD(s, num_holes), GAMER_FIELD(s, input_vertices),
      GAMER_FIELD(s, input_faces), GAMER_FIELD(s, switches)});
  st["region_points"] = vec3_list(s.region_points);
  st["hole_points"] = vec3_list(s.hole_points);
  put_fields(st, {GAMER_FIELD(s, check_seconds), GAMER_FIELD(s, tetgen_seconds), GAMER_FIELD(s, total_seconds),
      GAMER_FIELD(s, child_max_rss_kb), GAMER_FIELD(s, log)});
  if (quality) st["bounds"] = bounds_dict(s.bounds);
  return st;
}

// What both tetrahedralize bindings return beside the mesh: the mid-edge nodes of 10-node
// tetrahedra (with second_order) and the stats.
void put_edge_nodes_and_stats(py::dict& out, const TetResult& r, const TetOptions& used) {
  if (used.second_order) out["edge_nodes"] = index_rows_array(r.edge_nodes);
  out["stats"] = stats_dict(r.stats, used.quality);
}

// Drops the faces with marker 0 (a TetMesh holds marked faces only) and returns how many there were.
std::size_t keep_marked_faces(TetArrays& m) {
  std::size_t kept = 0;
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    if (m.face_markers[f] != kUnmarked) {
      m.faces[kept] = m.faces[f];
      m.face_markers[kept++] = m.face_markers[f];
    }
  const std::size_t unmarked = m.faces.size() - kept;
  m.faces.resize(kept);
  m.face_markers.resize(kept);
  return unmarked;
}

}  // namespace

void bind_tetrahedralize(py::module_& m) {
  py::class_<SizeField>(m, "SizeField",
                        "Size field of tetrahedralize (TetOptions.size_field): tetrahedron edge lengths that grow with "
                        "the distance from the marked faces; the defaults are those of gamer/tetrahedralization/tetrahedralize.h.")
      .def(py::init<>())
      .def_readwrite("surface_size", &SizeField::surface_size,
                     "Edge length at the marked faces, > 0 (None: each vertex's mean boundary edge length).")
      .def_readwrite("gradation", &SizeField::gradation,
                     "Size ratio of neighbouring tetrahedra (1.3), >= 1: the edge length grows by (gradation - 1) "
                     "times the distance from the marked faces; 1 = the surface size everywhere.")
      .def_readwrite("max_size", &SizeField::max_size,
                     "Largest edge length the field grows to, > 0 and >= surface_size (None = no cap).");

  py::dict bounds;
  for (const TetOptionBounds& b : kTetOptionBounds)
    bounds[b.name] = py::make_tuple(b.lo, std::isinf(b.hi) ? py::object(py::none()) : py::object(py::float_(b.hi)));
  m.attr("TET_OPTION_BOUNDS") = bounds;

  py::class_<TetOptions>(m, "TetOptions", "Options of tetrahedralize; the defaults (in parentheses) are those of gamer/tetrahedralization/tetrahedralize.h.")
      .def(py::init<>())
      .def_readwrite("quality", &TetOptions::quality,
                     "Refine for quality, TetGen q (True); False: only the constrained Delaunay tetrahedralization.")
      .def_readwrite("max_radius_edge_ratio", &TetOptions::max_radius_edge_ratio,
                     "Bound on circumradius / shortest edge, TetGen q<ratio> (1.3), >= 0.")
      .def_readwrite("min_dihedral_angle", &TetOptions::min_dihedral_angle,
                     "Minimum dihedral angle in degrees, TetGen q<ratio>/<angle> (10), in [0, 70.5).")
      .def_readwrite("optimization_level", &TetOptions::optimization_level,
                     "Mesh optimisation level, TetGen O<level> (2), 0..10 (0 = none).")
      .def_readwrite("optimization_max_dihedral", &TetOptions::optimization_max_dihedral,
                     "TetGen o/<angle> (165, TetGen's default), degrees in (90, 180): the optimisation works on "
                     "tets whose largest dihedral angle exceeds it; 150 removes most slivers but may break the "
                     "radius-edge and volume bounds.")
      .def_readwrite("keep_input_surface", &TetOptions::keep_input_surface,
                     "No Steiner points on the input faces, TetGen Y (True).")
      .def_readwrite("max_volume", &TetOptions::max_volume,
                     "Global bound on tetrahedron volume, TetGen a<volume> (None = no bound), > 0.")
      .def_readwrite("second_order", &TetOptions::second_order,
                     "10-node tetrahedra, TetGen o2 (False); the mid-edge vertices come as edge_nodes.")
      .def_readwrite("epsilon", &TetOptions::epsilon,
                     "Relative tolerance of TetGen's coplanarity tests, TetGen T (1e-8), > 0.")
      .def_readwrite("time_limit", &TetOptions::time_limit,
                     "Seconds TetGen may run before its child is killed (0 = no limit).")
      .def_readwrite("quiet", &TetOptions::quiet,
                     "Discard TetGen's log (True); False keeps it in stats['log'].")
      .def_readwrite("isolate", &TetOptions::isolate,
                     "Run TetGen in a forked child so its crashes raise MeshError instead of killing Python (True).")
      .def_readwrite("memory_limit", &TetOptions::memory_limit,
                     "Bytes of address space TetGen may add in the child (0 = no limit).")
      .def_readwrite("check_input", &TetOptions::check_input,
                     "Pre-flight checks: closed, manifold, oriented, not self-intersecting (True).")
      .def_readwrite("coincidence_tolerance", &TetOptions::coincidence_tolerance,
                     "Distance below which vertices count as coincident, relative to the bounding-box diagonal (1e-9).")
      .def_readwrite("extra_switches", &TetOptions::extra_switches,
                     "Appended verbatim to the generated TetGen switches ('').")
      .def_readwrite("unmarked_boundary_vertex_marker", &TetOptions::unmarked_boundary_vertex_marker,
                     "Vertex marker of a boundary vertex whose faces are all unmarked (0); interior vertices get 0.")
      .def_readwrite("size_field", &TetOptions::size_field,
                     "A SizeField: tetrahedra grow with the distance from the marked faces, TetGen m on a background "
                     "mesh (None = no size field; needs quality).");

  m.def("check_tet_options", &check_tet_options, py::arg("options"),
        "The option checks tetrahedralize makes first; raises ValueError naming the option and its value.");

  m.def(
      "tetrahedralize",
      [](const py::list& domains, std::optional<TetOptions> options, const py::object& progress,
         const py::kwargs& kwargs) {
        TetOptions opt;
        TetResult r = run_tetrahedralize(domains, options, progress, kwargs, &opt);
        py::dict out;
        out["vertices"] = vec3_array(r.mesh.vertices);
        out["cells"] = tet_array(r.mesh.cells);
        out["cell_markers"] = int_array(r.mesh.cell_markers);
        out["faces"] = triangle_array(r.mesh.faces);
        out["face_markers"] = int_array(r.mesh.face_markers);
        out["vertex_markers"] = int_array(r.mesh.vertex_markers);
        put_edge_nodes_and_stats(out, r, opt);
        return out;
      },
      py::arg("domains"), py::arg("options") = py::none(), py::arg("progress") = py::none(),
      "Tetrahedralize closed surfaces (list of SurfaceMesh, with their domain settings, or of dicts\n"
      "{V, F, markers, marker, is_hole, max_volume, region_point}).\n"
      "Options: a TetOptions and/or its fields as keywords. progress(fraction, message) -> bool (False cancels).\n"
      "Returns {vertices, cells, cell_markers, faces, face_markers, vertex_markers, [edge_nodes], stats}; with\n"
      "quality, stats['bounds'] says whether the asked bounds were met (met, message, ...).");

  m.def(
      "tetrahedralize_mesh",
      [](const py::list& domains, std::optional<TetOptions> options, const py::object& progress,
         const py::kwargs& kwargs) {
        TetOptions opt;
        TetResult r = run_tetrahedralize(domains, options, progress, kwargs, &opt);
        py::dict out;
        put_edge_nodes_and_stats(out, r, opt);
        std::size_t unmarked = 0;
        TetMesh mesh;
        {
          // Straight from the core's arrays, which TetGen made: none of the numpy copies and checks of
          // TetMesh.from_arrays, whose round trip was about a fifth of the Python layer (issue 21).
          py::gil_scoped_release release;
          unmarked = keep_marked_faces(r.mesh);
          mesh = tet_from_arrays(r.mesh);
        }
        out["unmarked_faces"] = unmarked;
        out["mesh"] = py::cast(std::move(mesh));
        return out;
      },
      py::arg("domains"), py::arg("options") = py::none(), py::arg("progress") = py::none(),
      "tetrahedralize with the result as a TetMesh: {mesh, unmarked_faces, [edge_nodes], stats}. The TetMesh\n"
      "keeps the marked faces only (marker != 0); unmarked_faces counts the boundary and interface faces with\n"
      "marker 0; the vertex markers are computed from all faces.");

  m.def(
      "check_tet_domains",
      [](const py::list& domains, double tol) {
        const auto ds = to_domains(domains);
        py::gil_scoped_release release;
        check_tet_domains(ds, tol);
      },
      py::arg("domains"), py::arg("coincidence_tolerance") = 1e-9,
      "Pre-flight checks of tetrahedralize alone; raises MeshError naming domain and faces.");

  m.def(
      "find_region_points",
      [](const py::list& domains) {
        const auto ds = to_domains(domains);
        std::vector<std::vector<Vec3>> pts;
        {
          py::gil_scoped_release release;
          pts = find_region_points(ds);
        }
        py::list l;
        for (const auto& p : pts) l.append(vec3_array(p));
        return l;
      },
      py::arg("domains"), "Per domain, an (k,3) array of region points (one per surface component).");

  m.def(
      "winding_number",
      [](const py::handle& V, const py::handle& F, const py::handle& points) {
        const auto v = vec3_arg(V, "V");
        const auto f = index_rows_arg<3>(F, v.size(), "F");
        const auto p = vec3_arg(points, "points");
        py::array_t<double> out(py::ssize_t(p.size()));
        double* o = out.mutable_data();
        py::gil_scoped_release release;
        for (std::size_t i = 0; i < p.size(); ++i) o[i] = winding_number(v, f, p[i]);
        return out;
      },
      py::arg("V"), py::arg("F"), py::arg("points"), "Generalized winding number of (V, F) at each point.");

  py::class_<TetQualityOptions>(m, "TetQualityOptions", "Options of tet_quality (defaults in C++).")
      .def(py::init<>())
      .def_readwrite("volume_bins", &TetQualityOptions::volume_bins, "Bins of the volume histogram.")
      .def_readwrite("sliver_min_dihedral", &TetQualityOptions::sliver_min_dihedral,
                     "Degrees: a sliver's minimum dihedral angle is below it ...")
      .def_readwrite("sliver_max_radius_edge", &TetQualityOptions::sliver_max_radius_edge,
                     "... although its radius-edge ratio is at most this.")
      .def_readwrite("per_cell", &TetQualityOptions::per_cell, "Also return the per-cell values.");
  m.def(
      "tet_quality",
      [](const py::handle& V, const py::handle& cells, const TetQualityOptions& o) {
        TetArrays mesh;
        mesh.vertices = vec3_arg(V, "vertices");
        mesh.cells = index_rows_arg<4>(cells, mesh.vertices.size(), "cells");
        TetQualityReport r;
        {
          py::gil_scoped_release release;
          r = tet_quality(mesh, o);
        }
        py::dict d = fields_dict({GAMER_FIELD(r, num_cells), GAMER_FIELD(r, num_inverted), GAMER_FIELD(r, num_slivers),
            GAMER_FIELD(r, min_dihedral), GAMER_FIELD(r, max_dihedral), GAMER_FIELD(r, min_radius_edge),
            GAMER_FIELD(r, max_radius_edge), GAMER_FIELD(r, mean_radius_edge), GAMER_FIELD(r, min_radius_ratio),
            GAMER_FIELD(r, mean_radius_ratio), GAMER_FIELD(r, min_volume), GAMER_FIELD(r, max_volume),
            GAMER_FIELD(r, total_volume)});
        d["volume_bin_edges"] = py::array_t<double>(py::ssize_t(r.volume_bin_edges.size()), r.volume_bin_edges.data());
        d["volume_histogram"] = py::array_t<std::size_t>(py::ssize_t(r.volume_histogram.size()), r.volume_histogram.data());
        d["dihedral_histogram"] =
            py::array_t<std::size_t>(py::ssize_t(r.dihedral_histogram.size()), r.dihedral_histogram.data());
        put_fields(d, {GAMER_FIELD(o, sliver_min_dihedral), GAMER_FIELD(o, sliver_max_radius_edge)});
        if (o.per_cell) {
          const auto arr = [](const std::vector<double>& v) { return py::array_t<double>(py::ssize_t(v.size()), v.data()); };
          d["cell_min_dihedral"] = arr(r.cell_min_dihedral);
          d["cell_max_dihedral"] = arr(r.cell_max_dihedral);
          d["cell_radius_edge"] = arr(r.cell_radius_edge);
          d["cell_radius_ratio"] = arr(r.cell_radius_ratio);
          d["cell_volume"] = arr(r.cell_volume);
        }
        return d;
      },
      py::arg("vertices"), py::arg("cells"), py::arg("options") = TetQualityOptions{},
      "Quality report of a tet mesh (see docs/tetrahedralization.md for the definitions).");

  // Writers: (path, vertices, cells, cell_markers=None, faces=None, face_markers=None, vertex_markers=None)
  // -> list of paths. Gmsh and COMSOL have no place for vertex markers (docs/exports.md): given anyway, they
  // are refused rather than dropped.
  const auto vertex_markers_of = [](const char* name, bool stored, const py::handle& vertex_markers) {
    if (!stored && !vertex_markers.is_none())
      throw py::type_error(std::string(name) + " does not write vertex markers (see docs/exports.md); pass "
                           "vertex_markers=None");
    return vertex_markers;
  };
  using Writer = std::vector<std::string> (*)(const std::string&, const TetArrays&);
  const auto def_writer = [&m, vertex_markers_of](const char* name, Writer w, bool stores_vertex_markers,
                                                  const char* doc) {
    m.def(
        name,
        [=](const std::string& path, const py::handle& V, const py::handle& cells, const py::handle& cell_markers,
            const py::handle& faces, const py::handle& face_markers, const py::handle& vertex_markers) {
          const TetArrays mesh = to_tet_arrays(V, cells, cell_markers, faces, face_markers,
                                               vertex_markers_of(name, stores_vertex_markers, vertex_markers));
          py::gil_scoped_release release;
          return w(path, mesh);
        },
        py::arg("path"), py::arg("vertices"), py::arg("cells"), py::arg("cell_markers") = py::none(),
        py::arg("faces") = py::none(), py::arg("face_markers") = py::none(), py::arg("vertex_markers") = py::none(),
        doc);
  };
  def_writer("write_dolfin_xml", &write_dolfin_xml, true, "Legacy DOLFIN XML with cell, facet and vertex markers.");
  def_writer("write_xdmf", &write_xdmf, true,
             "XDMF + HDF5 (dolfinx layout: mesh, cell_tags, facet_tags, vertex_tags with vertex markers).");
  def_writer("write_vtu", &write_vtu, true,
             "VTU of the cells and <stem>_faces.vtu of the marked faces (point data vertex_markers).");
  def_writer("write_tetgen", &write_tetgen, true,
             "TetGen .node/.ele/.face (.node marker = vertex marker); path is the base name.");
  def_writer("write_comsol_mphtxt", &write_comsol_mphtxt, false, "COMSOL .mphtxt text mesh (no vertex markers).");
  m.def(
      "write_gmsh",
      [vertex_markers_of](const std::string& path, const py::handle& V, const py::handle& cells,
                          const py::handle& cell_markers, const py::handle& faces, const py::handle& face_markers,
                          const py::object& cell_names, const py::object& face_names,
                          const py::handle& vertex_markers) {
        const TetArrays mesh = to_tet_arrays(V, cells, cell_markers, faces, face_markers,
                                             vertex_markers_of("write_gmsh", false, vertex_markers));
        const MarkerNames names = to_names(cell_names, face_names);
        py::gil_scoped_release release;
        return write_gmsh(path, mesh, names);
      },
      py::arg("path"), py::arg("vertices"), py::arg("cells"), py::arg("cell_markers") = py::none(),
      py::arg("faces") = py::none(), py::arg("face_markers") = py::none(), py::arg("cell_names") = py::none(),
      py::arg("face_names") = py::none(), py::arg("vertex_markers") = py::none(),
      "Gmsh MSH 4.1 ASCII with named physical groups from the markers (no vertex markers).");
  m.def(
      "write_mcell_mdl",
      [](const std::string& path, const py::handle& V, const py::handle& F, const py::handle& markers,
         const std::string& object_name, const py::object& face_names) {
        SurfaceArrays s;
        s.vertices = vec3_arg(V, "V");
        s.faces = index_rows_arg<3>(F, s.vertices.size(), "F");
        s.markers = markers_arg(markers, s.faces.size(), "markers");
        const MarkerNames names = to_names(py::none(), face_names);
        py::gil_scoped_release release;
        return write_mcell_mdl(path, s, object_name, names);
      },
      py::arg("path"), py::arg("V"), py::arg("F"), py::arg("markers") = py::none(), py::arg("object_name") = "object",
      py::arg("face_names") = py::none(), "MCell MDL POLYGON_LIST with surface regions from the markers.");

  m.def(
      "_set_tetgen_child_fault",
      [](const std::string& fault) {
        using F = testing::ChildFault;
        static const std::map<std::string, F> kFaults = {
            {"none", F::none},       {"abort", F::abort}, {"segfault", F::segfault}, {"hang", F::hang},
            {"exit", F::exit_nonzero}, {"oom", F::out_of_memory}, {"throw", F::throw_int}};
        auto it = kFaults.find(fault);
        if (it == kFaults.end()) throw py::value_error("unknown fault '" + fault + "'");
        testing::set_tetgen_child_fault(it->second);
      },
      py::arg("fault"), "Test-only: make the next TetGen child misbehave (abort, segfault, hang, exit, oom, throw).");
}

}  // namespace gamer::bindings
