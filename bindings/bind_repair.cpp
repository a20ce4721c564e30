// pygamer._core: repair_self_intersections. The Python wrapper in pygamer/repair.py takes keyword
// options and fills RepairIntersectionsOptions, whose defaults live here in C++ only.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "array_convert.h"
#include "bind.h"
#include "fields_dict.h"
#include "gamer/repair/repair_intersections.h"
#include "python_progress.h"
#include "without_gil.h"

namespace py = pybind11;

namespace gamer::bindings {
namespace {

py::dict repair_dict(const SurfaceMesh& m, const RepairIntersectionsStats& s) {
  // Face handles -> rows of mesh.faces (live faces in handle order).
  std::vector<Index> row(m.capacity<2>(), kInvalidIndex);
  Index next = 0;
  m.for_each<2>([&](FaceId f) { row[f.index] = next++; });
  std::vector<Index> left(s.faces_left.size());
  for (std::size_t i = 0; i < left.size(); ++i) left[i] = row[s.faces_left[i]];
  py::dict d = fields_dict({GAMER_FIELD(s, pairs_before), GAMER_FIELD(s, pairs_after),
      GAMER_FIELD(s, pleat_faces_before), GAMER_FIELD(s, pleat_faces_after), GAMER_FIELD(s, faces_before),
      GAMER_FIELD(s, faces_after), GAMER_FIELD(s, faces_removed), GAMER_FIELD(s, faces_added),
      GAMER_FIELD(s, vertices_removed), GAMER_FIELD(s, vertices_added), GAMER_FIELD(s, holes_filled),
      GAMER_FIELD(s, specks_dropped), GAMER_FIELD(s, pleat_regions_kept), GAMER_FIELD(s, iterations),
      GAMER_FIELD(s, volume_before), GAMER_FIELD(s, volume_after), GAMER_FIELD(s, euler_before),
      GAMER_FIELD(s, euler_after)});
  d["faces_left"] = index_array(left);
  return d;
}

}  // namespace

void bind_repair(py::module_& m) {
  py::class_<RepairIntersectionsOptions>(m, "RepairIntersectionsOptions",
                                         "Options of repair_self_intersections (defaults in C++).")
      .def(py::init<>())
      .def_readwrite("rings", &RepairIntersectionsOptions::rings,
                     "Vertex rings cut around each intersecting face (1), 0..10; one more in each later iteration.")
      .def_readwrite("pleat_angle", &RepairIntersectionsOptions::pleat_angle,
                     "Degrees, 0..180 (120): also cut the faces of edges whose two normals differ by more; 0 = "
                     "intersections only.")
      .def_readwrite("max_iterations", &RepairIntersectionsOptions::max_iterations,
                     "Find-cut-fill rounds (8), >= 1; what is left after them is reported.")
      .def_readwrite("max_growth", &RepairIntersectionsOptions::max_growth,
                     "Extra rings tried when a hole cannot be filled (4), >= 0.")
      .def_readwrite("max_speck_faces", &RepairIntersectionsOptions::max_speck_faces,
                     "Pieces cut off with at most this many faces are dropped (50); 0 = none.")
      .def_readwrite("max_hole_edges", &RepairIntersectionsOptions::max_hole_edges,
                     "Largest hole fill_holes may fill (100000); a larger one makes the repair fail.");
  m.def("_repair_self_intersections", [](SurfaceMesh& mesh, RepairIntersectionsOptions o, const ProgressArg& progress) {
    o.progress = python_progress(progress);
    return repair_dict(mesh, without_gil([&] { return repair_self_intersections(mesh, o); }));
  }, py::arg("mesh"), py::arg("options"), py::arg("progress") = py::none());
}

}  // namespace gamer::bindings
