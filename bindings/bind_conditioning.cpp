// Surface conditioning in pygamer._core. Each area of conditioning has one bind_* function here;
// bind_conditioning() calls them all. The Python-level functions with keyword options and array
// checks are in pygamer/smoothing.py.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

#include "array_convert.h"
#include "bind.h"
#include "fields_dict.h"
#include "gamer/conditioning/edge_flip.h"
#include "gamer/conditioning/normal_smooth.h"
#include "gamer/conditioning/refine.h"
#include "gamer/conditioning/smooth.h"
#include "gamer/mesh/transform.h"
#include "python_progress.h"
#include "without_gil.h"

namespace py = pybind11;

namespace gamer::bindings {
namespace {

using MaskArg = std::optional<py::array_t<bool, py::array::c_style | py::array::forcecast>>;

// Per-row mask (rows of mesh.vertices) -> per-handle mask. The Python layer checked shape and dtype.
std::optional<std::vector<bool>> handle_mask(const SurfaceMesh& mesh, const MaskArg& rows) {
  if (!rows) return std::nullopt;
  if (rows->ndim() != 1 || static_cast<std::size_t>(rows->shape(0)) != mesh.size<0>())
    throw MeshError("mask must have shape (" + std::to_string(mesh.size<0>()) + ",) (one per vertex)");
  std::vector<bool> mask(mesh.capacity<0>(), false);
  const bool* p = rows->data();
  mesh.for_each<0>([&](VertexId v) { mask[v.index] = *p++; });
  return mask;
}

// The fields SmoothStats and NormalSmoothStats share (same names, same meaning).
template <class Stats>
py::dict smoothing_stats_dict(const Stats& s) {
  return fields_dict({GAMER_FIELD(s, iterations), GAMER_FIELD(s, free_vertices), GAMER_FIELD(s, vertices_moved),
      GAMER_FIELD(s, max_displacement), GAMER_FIELD(s, min_angle_before), GAMER_FIELD(s, max_angle_before),
      GAMER_FIELD(s, min_angle_after), GAMER_FIELD(s, max_angle_after)});
}

py::dict smooth_stats_dict(const SmoothStats& s) {
  py::dict d = smoothing_stats_dict(s);
  put_fields(d, {GAMER_FIELD(s, fixed_vertices), GAMER_FIELD(s, ridge_vertices), GAMER_FIELD(s, ridge_sliding),
      GAMER_FIELD(s, flips), GAMER_FIELD(s, flips_per_iteration), GAMER_FIELD(s, moves_put_back),
      GAMER_FIELD(s, flips_refused), GAMER_FIELD(s, cap_flips)});
  return d;
}

py::dict flip_stats_dict(const EdgeFlipStats& s) {
  return fields_dict({GAMER_FIELD(s, edges_considered), GAMER_FIELD(s, candidates), GAMER_FIELD(s, flipped),
      GAMER_FIELD(s, rejected_ridge), GAMER_FIELD(s, rejected_intersection)});
}

py::dict normal_stats_dict(const NormalSmoothStats& s) {
  py::dict d = smoothing_stats_dict(s);
  d["moves_put_back"] = s.moves_put_back;
  return d;
}

py::dict refine_stats_dict(const RefineStats& s) {
  return fields_dict({GAMER_FIELD(s, vertices_before), GAMER_FIELD(s, vertices_after),
      GAMER_FIELD(s, faces_before), GAMER_FIELD(s, faces_after), GAMER_FIELD(s, faces_split),
      GAMER_FIELD(s, faces_closed)});
}

// What every masked conditioning binding does around its core call: the row mask becomes a handle
// mask and the Python progress callable a ProgressCallback (both need the GIL), then
// run(handle mask or nullptr, callback) runs with the GIL released and its stats become a dict.
template <class ToDict, class Run>
py::dict masked_call(const SurfaceMesh& mesh, const MaskArg& mask, const ProgressArg& progress, ToDict to_dict,
                     Run run) {
  const auto hm = handle_mask(mesh, mask);
  const ProgressCallback cb = python_progress(progress);
  return to_dict(without_gil([&] { return run(hm ? &*hm : nullptr, cb); }));
}

py::array_t<double> vec3_out(const Vec3& v) {
  py::array_t<double> a(3);
  for (int i = 0; i < 3; ++i) a.mutable_data()[i] = v[i];
  return a;
}

void bind_smoothing(py::module_& m) {
  py::class_<EdgeFlipOptions>(m, "EdgeFlipOptions", "Settings of the quality edge-flip pass (defaults in C++).")
      .def(py::init<>())
      .def_readwrite("preserve_ridges", &EdgeFlipOptions::preserve_ridges,
                     "Never flip an edge whose dihedral angle exceeds ridge_angle.")
      .def_readwrite("ridge_angle", &EdgeFlipOptions::ridge_angle, "Degrees between face normals, in (0, 180).")
      .def_readwrite("valence_weight", &EdgeFlipOptions::valence_weight,
                     "Degrees of minimum angle worth one unit of valence excess (>= 0).")
      .def_readwrite("keep_min_angle", &EdgeFlipOptions::keep_min_angle,
                     "A flip may lower the local minimum angle only down to this (degrees, 0..60).")
      .def_readwrite("max_area_growth", &EdgeFlipOptions::max_area_growth,
                     "Relative area growth of the quad a flip may cause (>= 0).");

  py::class_<SmoothOptions>(m, "SmoothOptions", "Settings of smooth_surface (defaults in C++).")
      .def(py::init<>())
      .def_readwrite("iterations", &SmoothOptions::iterations, "Iterations (vertex pass + flip pass), >= 0.")
      .def_readwrite("rings", &SmoothOptions::rings, "LST neighbourhood, 1..5.")
      .def_readwrite("noise_weight", &SmoothOptions::noise_weight,
                     "Weight of the normal-noise term added to the angle target, 0..2 (0 = GAMer's target).")
      .def_readwrite("keep_volume", &SmoothOptions::keep_volume,
                     "Take the volume-changing part out of the angle move (False = GAMer's move, which "
                     "shrinks curved parts).")
      .def_readwrite("flip_edges", &SmoothOptions::flip_edges, "Run the edge-flip pass in every iteration.")
      .def_readwrite("guard_intersections", &SmoothOptions::guard_intersections,
                     "Put back moves and flips that would create a self-intersection.")
      .def_readwrite("cap_flips", &SmoothOptions::cap_flips,
                     "Remove caps at creases: flip their long edge with the apex moved onto it (not with preserve_ridges).")
      .def_readwrite("preserve_ridges", &SmoothOptions::preserve_ridges,
                     "Keep sharp edges: no flips across them, their vertices fixed.")
      .def_readwrite("ridge_angle", &SmoothOptions::ridge_angle,
                     "Degrees between face normals above which an edge is sharp, (0, 180).")
      .def_readwrite("flip", &SmoothOptions::flip, "Remaining flip settings (EdgeFlipOptions).");

  py::class_<NormalSmoothOptions>(m, "NormalSmoothOptions", "Settings of normal_smooth (defaults in C++).")
      .def(py::init<>())
      .def_readwrite("anisotropy", &NormalSmoothOptions::anisotropy, "k in exp(k n_i . n_j), >= 0.")
      .def_readwrite("iterations", &NormalSmoothOptions::iterations, "Passes, >= 0.")
      .def_readwrite("guard", &NormalSmoothOptions::guard,
                     "A move may not shrink the smallest angle around its vertex nor grow its faces' area by over 1 percent (else halved or dropped).")
      .def_readwrite("guard_intersections", &NormalSmoothOptions::guard_intersections,
                     "Put back moves that would create a self-intersection.");

  m.def(
      "_smooth_surface",
      [](SurfaceMesh& mesh, const SmoothOptions& o, const MaskArg& mask, const ProgressArg& progress) {
        return masked_call(mesh, mask, progress, smooth_stats_dict,
                           [&](auto k, const auto& cb) { return smooth_surface(mesh, o, k, cb); });
      },
      py::arg("mesh"), py::arg("options"), py::arg("mask") = py::none(), py::arg("progress") = py::none());

  m.def(
      "_flip_edges",
      [](SurfaceMesh& mesh, const EdgeFlipOptions& o, const MaskArg& mask) {
        return masked_call(mesh, mask, std::nullopt, flip_stats_dict,
                           [&](auto k, const auto&) { return flip_edges(mesh, o, k); });
      },
      py::arg("mesh"), py::arg("options"), py::arg("mask") = py::none());

  m.def(
      "_normal_smooth",
      [](SurfaceMesh& mesh, const NormalSmoothOptions& o, const MaskArg& mask, const ProgressArg& progress) {
        return masked_call(mesh, mask, progress, normal_stats_dict,
                           [&](auto k, const auto& cb) { return normal_smooth(mesh, o, k, cb); });
      },
      py::arg("mesh"), py::arg("options"), py::arg("mask") = py::none(), py::arg("progress") = py::none());

  m.def(
      "_refine",
      [](SurfaceMesh& mesh, const MaskArg& mask) {
        return masked_call(mesh, mask, std::nullopt, refine_stats_dict,
                           [&](auto k, const auto&) { return refine(mesh, k); });
      },
      py::arg("mesh"), py::arg("mask") = py::none());

  m.def(
      "_translate", [](SurfaceMesh& mesh, const std::array<double, 3>& o) { translate(mesh, Vec3(o[0], o[1], o[2])); },
      py::arg("mesh"), py::arg("offset"));
  m.def(
      "_scale",
      [](SurfaceMesh& mesh, const std::array<double, 3>& f, const std::array<double, 3>& c) {
        scale(mesh, Vec3(f[0], f[1], f[2]), Vec3(c[0], c[1], c[2]));
      },
      py::arg("mesh"), py::arg("factors"), py::arg("center"));
  m.def(
      "_transform",
      [](SurfaceMesh& mesh, const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
        if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) throw MeshError("matrix must have shape (4, 4)");
        Eigen::Matrix4d mat;
        for (int i = 0; i < 4; ++i)
          for (int j = 0; j < 4; ++j) mat(i, j) = a.at(i, j);
        transform(mesh, mat);
      },
      py::arg("mesh"), py::arg("matrix"));
  m.def(
      "center_radius",
      [](const SurfaceMesh& mesh) {
        const CenterRadius cr = center_radius(mesh);
        return py::make_tuple(vec3_out(cr.center), cr.radius);
      },
      py::arg("mesh"),
      "(center (3,) float64, radius): mean of the vertex positions and the largest distance of a vertex from it.");
  m.def(
      "centre", [](SurfaceMesh& mesh) { return vec3_out(centre(mesh)); }, py::arg("mesh"),
      "Translates the vertex centroid to the origin; returns the offset applied, (3,) float64.");
  m.def(
      "orient_outward",
      [](SurfaceMesh& mesh) {
        const OrientStats s = without_gil([&] { return orient_outward(mesh); });
        return fields_dict({GAMER_FIELD(s, components), GAMER_FIELD(s, closed_components),
            GAMER_FIELD(s, non_orientable_components), GAMER_FIELD(s, faces_flipped),
            GAMER_FIELD(s, components_turned)});
      },
      py::arg("mesh"), R"doc(
Consistent winding for every orientable component, then closed components with negative volume
are turned over, so closed surfaces have outward normals and positive volume. Returns a dict:
components, closed_components, non_orientable_components (left unchanged), faces_flipped,
components_turned.)doc");
  m.def(
      "split_components",
      [](const SurfaceMesh& mesh) {
        std::vector<SurfaceMesh> pieces = without_gil([&] { return split_components(mesh); });
        py::list out;
        for (auto& p : pieces) out.append(py::cast(std::move(p)));
        return out;
      },
      py::arg("mesh"), R"doc(
Connected components (faces sharing a vertex) as a list of SurfaceMesh, largest (most faces) first.
Markers, winding and domain settings are kept; isolated vertices are dropped.)doc");
}

}  // namespace

void bind_conditioning(py::module_& m) {
  bind_smoothing(m);
  bind_coarsening(m);  // coarsening and hole filling: bind_conditioning_coarsen.cpp
}

}  // namespace gamer::bindings
