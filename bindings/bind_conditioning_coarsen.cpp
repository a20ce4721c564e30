// pygamer._core: coarsen / coarsen_dense / coarsen_flat and fill_holes. The Python wrappers in
// pygamer/coarsen.py take keyword arguments, validate the mask and fill these option structs, whose
// defaults live here in C++ only. Vertex rows in and out are rows of mesh.vertices (handles in
// handle order, gaps skipped), as everywhere in pygamer.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>

#include "array_convert.h"
#include "bind.h"
#include "fields_dict.h"
#include "gamer/conditioning/coarsen.h"
#include "gamer/repair/fill_holes.h"
#include "python_progress.h"
#include "without_gil.h"

namespace py = pybind11;

namespace gamer::bindings {
namespace {

// Docs of the fields every coarsening options struct has.
constexpr const char* kSliverAngleDoc =
    "Degrees, [0, 60) (18): corners of faces with a smaller angle are removed too where that raises the smallest "
    "angle of their hole; 0 = off.";
constexpr const char* kKeepVolumeDoc = "Give the volume a removal cuts off back to its hole's rim (True).";

std::vector<Index> handle_rows(const SurfaceMesh& m) {
  std::vector<Index> row(m.capacity<0>(), kInvalidIndex);
  Index next = 0;
  m.for_each<0>([&](VertexId v) { row[v.index] = next++; });
  return row;
}

// (n_vertices,) bool by row -> one entry per vertex slot.
std::vector<bool> mask_by_handle(const SurfaceMesh& m, const py::array_t<bool, py::array::c_style>& mask) {
  if (mask.ndim() != 1 || static_cast<std::size_t>(mask.shape(0)) != m.size<0>())
    throw MeshError("mask must have shape (" + std::to_string(m.size<0>()) + ",) (one entry per vertex)");
  std::vector<bool> out(m.capacity<0>(), false);
  const bool* p = mask.data();
  std::size_t r = 0;
  m.for_each<0>([&](VertexId v) { out[v.index] = p[r++]; });
  return out;
}

// row_before: handle_rows of the mesh before the call (coarsening only removes vertices, so every
// surviving handle has a row there).
py::dict coarsen_dict(const SurfaceMesh& m, const CoarsenStats& s, const std::vector<Index>& row_before) {
  const std::vector<Index> row = handle_rows(m);
  std::vector<Index> kept(s.kept.size());
  std::vector<int> codes(s.kept.size());
  py::list names;
  for (std::size_t i = 0; i < s.kept.size(); ++i) {
    kept[i] = row[s.kept[i]];
    codes[i] = static_cast<int>(s.kept_reasons[i]);
    names.append(to_string(s.kept_reasons[i]));
  }
  py::dict d = fields_dict({GAMER_FIELD(s, vertices_before), GAMER_FIELD(s, vertices_after),
      GAMER_FIELD(s, faces_before), GAMER_FIELD(s, faces_after), GAMER_FIELD(s, removed_per_pass),
      GAMER_FIELD(s, sliver_vertices_removed), GAMER_FIELD(s, min_angle_before_deg),
      GAMER_FIELD(s, min_angle_after_deg)});
  d["kept"] = index_array(kept);
  d["kept_reason_codes"] = int_array(codes);
  d["kept_reasons"] = py::module_::import("numpy").attr("array")(names, "U24");
  // The row each output row had before the call. Not the handle itself: after an earlier removal
  // handles have gaps, and rows do not.
  std::vector<Index> source;
  source.reserve(m.size<0>());
  m.for_each<0>([&](VertexId v) { source.push_back(row_before[v.index]); });
  d["vertex_source"] = index_array(source);
  return d;
}

py::dict fill_dict(const SurfaceMesh& m, const FillHolesStats& s) {
  const std::vector<Index> row = handle_rows(m);
  auto rows = [&](const std::vector<Index>& vs) {
    std::vector<Index> out(vs.size());
    for (std::size_t i = 0; i < vs.size(); ++i) out[i] = row[vs[i]];
    return index_array(out);
  };
  py::list holes;
  for (const HoleReport& h : s.holes) {
    py::dict hd;
    hd["status"] = to_string(h.status);
    hd["loop"] = rows(h.loop);
    put_fields(hd, {GAMER_FIELD(h, faces_added), GAMER_FIELD(h, vertices_added)});
    holes.append(hd);
  }
  py::dict d = fields_dict({GAMER_FIELD(s, holes_found), GAMER_FIELD(s, holes_filled), GAMER_FIELD(s, faces_added),
      GAMER_FIELD(s, vertices_added), GAMER_FIELD(s, min_angle_new_deg)});
  d["holes"] = holes;
  d["unfilled_vertices"] = rows(s.unfilled_vertices);
  return d;
}

template <class Options, class Fn>
py::dict run_coarsen(SurfaceMesh& mesh, Options o, const std::optional<py::array_t<bool, py::array::c_style>>& mask,
                     const ProgressArg& progress, Fn fn) {
  std::vector<bool> by_handle;
  if (mask) by_handle = mask_by_handle(mesh, *mask);
  o.progress = python_progress(progress);
  const std::vector<Index> row_before = handle_rows(mesh);
  const CoarsenStats stats = without_gil([&] { return fn(mesh, o, mask ? &by_handle : nullptr); });
  return coarsen_dict(mesh, stats, row_before);
}

}  // namespace

void bind_coarsening(py::module_& m) {
  py::class_<CoarsenOptions>(m, "CoarsenOptions", "Options of coarsen (combined dense x flat criterion).")
      .def(py::init<>())
      .def_readwrite("rate", &CoarsenOptions::rate, "Remove a vertex when its criterion is below this (1.6), > 0.")
      .def_readwrite("dense_weight", &CoarsenOptions::dense_weight,
                     "Exponent of longest incident edge / mean edge length (10), >= 0; 0 = not used.")
      .def_readwrite("flat_weight", &CoarsenOptions::flat_weight,
                     "Exponent of lambda2 / lambda1 of the local structure tensor (0.5), >= 0; 0 = not used.")
      .def_readwrite("rings", &CoarsenOptions::rings, "LST neighbourhood in rings (2), 1..5; flat criterion only.")
      .def_readwrite("iterations", &CoarsenOptions::iterations, "Passes (1), >= 0; each re-evaluates the criterion.")
      .def_readwrite("smooth_iterations", &CoarsenOptions::smooth_iterations,
                     "Local smoothing steps of the vertices around each removal after a pass (1); 0 = none.")
      .def_readwrite("sliver_angle", &CoarsenOptions::sliver_angle,
                     kSliverAngleDoc)
      .def_readwrite("keep_volume", &CoarsenOptions::keep_volume,
                     kKeepVolumeDoc)
      .def_readwrite("guard_intersections", &CoarsenOptions::guard_intersections,
                     "Keep a vertex whose re-triangulated hole would meet another face (True); kept as would_intersect.");
  py::class_<CoarsenDenseOptions>(m, "CoarsenDenseOptions", "Options of coarsen_dense.")
      .def(py::init<>())
      .def_readwrite("rate", &CoarsenDenseOptions::rate, "Remove a vertex when its criterion is below this (1.6), > 0.")
      .def_readwrite("weight", &CoarsenDenseOptions::weight, "Exponent of longest incident edge / mean edge length (10), >= 0.")
      .def_readwrite("iterations", &CoarsenDenseOptions::iterations, "Passes (1), >= 0.")
      .def_readwrite("smooth_iterations", &CoarsenDenseOptions::smooth_iterations,
                     "Local smoothing steps after each pass (1); 0 = none.")
      .def_readwrite("sliver_angle", &CoarsenDenseOptions::sliver_angle,
                     kSliverAngleDoc)
      .def_readwrite("keep_volume", &CoarsenDenseOptions::keep_volume,
                     kKeepVolumeDoc)
      .def_readwrite("guard_intersections", &CoarsenDenseOptions::guard_intersections,
                     "Keep a vertex whose re-triangulated hole would meet another face (True); kept as would_intersect.");
  py::class_<CoarsenFlatOptions>(m, "CoarsenFlatOptions", "Options of coarsen_flat.")
      .def(py::init<>())
      .def_readwrite("rate", &CoarsenFlatOptions::rate, "Remove a vertex when its criterion is below this (0.016), > 0.")
      .def_readwrite("weight", &CoarsenFlatOptions::weight, "Exponent of lambda2 / lambda1 of the local structure tensor (0.5), >= 0.")
      .def_readwrite("rings", &CoarsenFlatOptions::rings, "LST neighbourhood in rings (2), 1..5.")
      .def_readwrite("iterations", &CoarsenFlatOptions::iterations, "Passes (1), >= 0.")
      .def_readwrite("smooth_iterations", &CoarsenFlatOptions::smooth_iterations,
                     "Local smoothing steps after each pass (1); 0 = none.")
      .def_readwrite("sliver_angle", &CoarsenFlatOptions::sliver_angle,
                     kSliverAngleDoc)
      .def_readwrite("keep_volume", &CoarsenFlatOptions::keep_volume,
                     kKeepVolumeDoc)
      .def_readwrite("guard_intersections", &CoarsenFlatOptions::guard_intersections,
                     "Keep a vertex whose re-triangulated hole would meet another face (True); kept as would_intersect.");
  py::class_<FillHolesOptions>(m, "FillHolesOptions", "Options of fill_holes.")
      .def(py::init<>())
      .def_readwrite("max_hole_edges", &FillHolesOptions::max_hole_edges,
                     "Loops with more edges are left open, reported too_large (1000); 0 = none filled.")
      .def_readwrite("marker", &FillHolesOptions::marker, "Marker of every new face (0 = unmarked).")
      .def_readwrite("refine", &FillHolesOptions::refine, "Insert vertices so new edges match the surrounding edge length (True).")
      .def_readwrite("fair", &FillHolesOptions::fair, "Thin-plate fairing of the inserted vertices, with refine (True).")
      .def_readwrite("density", &FillHolesOptions::density, "Liepa's alpha (sqrt(2)), > 0: larger = more, smaller new triangles.");

  using Mask = std::optional<py::array_t<bool, py::array::c_style>>;
  m.def("_coarsen", [](SurfaceMesh& mesh, const CoarsenOptions& o, const Mask& mask, const ProgressArg& progress) {
    return run_coarsen(mesh, o, mask, progress, [](SurfaceMesh& s, const CoarsenOptions& op, const std::vector<bool>* k) {
      return coarsen(s, op, k);
    });
  }, py::arg("mesh"), py::arg("options"), py::arg("mask") = py::none(), py::arg("progress") = py::none());
  m.def("_coarsen_dense", [](SurfaceMesh& mesh, const CoarsenDenseOptions& o, const Mask& mask, const ProgressArg& progress) {
    return run_coarsen(mesh, o, mask, progress, [](SurfaceMesh& s, const CoarsenDenseOptions& op, const std::vector<bool>* k) {
      return coarsen_dense(s, op, k);
    });
  }, py::arg("mesh"), py::arg("options"), py::arg("mask") = py::none(), py::arg("progress") = py::none());
  m.def("_coarsen_flat", [](SurfaceMesh& mesh, const CoarsenFlatOptions& o, const Mask& mask, const ProgressArg& progress) {
    return run_coarsen(mesh, o, mask, progress, [](SurfaceMesh& s, const CoarsenFlatOptions& op, const std::vector<bool>* k) {
      return coarsen_flat(s, op, k);
    });
  }, py::arg("mesh"), py::arg("options"), py::arg("mask") = py::none(), py::arg("progress") = py::none());
  m.def("_fill_holes", [](SurfaceMesh& mesh, FillHolesOptions o, const ProgressArg& progress) {
    o.progress = python_progress(progress);
    return fill_dict(mesh, without_gil([&] { return fill_holes(mesh, o); }));
  }, py::arg("mesh"), py::arg("options"), py::arg("progress") = py::none());
}

}  // namespace gamer::bindings
