// pygamer._core analysis: quality metrics, topology summary, self-intersections, curvature and
// surface distance. Every index returned is a row of mesh.vertices / mesh.faces (the arrays Python
// sees), never an internal handle. The Python layer (pygamer/report.py) builds the report on these.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "array_convert.h"
#include "bind.h"
#include "fields_dict.h"
#include "gamer/analysis/curvature.h"
#include "gamer/analysis/distance.h"
#include "gamer/analysis/intersections.h"
#include "gamer/analysis/quality.h"
#include "without_gil.h"

namespace py = pybind11;

namespace gamer::bindings {
namespace {

py::array_t<double> double_array(const std::vector<double>& v) {
  py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}
template <class Size>
py::array_t<std::int64_t> count_array(const std::vector<Size>& v) {
  py::array_t<std::int64_t> out(static_cast<py::ssize_t>(v.size()));
  std::int64_t* p = out.mutable_data();
  for (auto x : v) *p++ = static_cast<std::int64_t>(x);
  return out;
}
py::list vec(const Vec3& v) { return py::cast(std::vector<double>{v.x(), v.y(), v.z()}); }

py::dict histogram_dict(const Histogram& h) {
  py::dict d = fields_dict({GAMER_FIELD(h, lo), GAMER_FIELD(h, hi)});
  d["counts"] = count_array(h.counts);
  put_fields(d, {GAMER_FIELD(h, below), GAMER_FIELD(h, above)});
  return d;
}
py::dict summary_dict(const Summary& s) {
  return fields_dict({GAMER_FIELD(s, min), GAMER_FIELD(s, max), GAMER_FIELD(s, mean), GAMER_FIELD(s, count)});
}

// Row of every vertex handle of the mesh (handles have gaps after removals).
std::vector<Index> vertex_rows_of(const SurfaceMesh& m) {
  std::vector<Index> row(m.capacity<0>(), kInvalidIndex);
  Index next = 0;
  m.for_each<0>([&](VertexId v) { row[v.index] = next++; });
  return row;
}

py::dict quality_dict(const QualityReport& q) {
  py::dict d;
  d["n_vertices"] = q.vertices;
  d["n_edges"] = q.edges;
  d["n_faces"] = q.faces;
  py::array_t<double> angles({static_cast<py::ssize_t>(q.angles_deg.size()), py::ssize_t(3)});
  double* p = angles.mutable_data();
  for (const auto& a : q.angles_deg)
    for (double x : a) *p++ = x;
  d["angles_deg"] = angles;
  d["areas"] = double_array(q.areas);
  d["aspect_ratios"] = double_array(q.aspect_ratios);
  d["edges"] = index_rows_array(q.edge_list);
  d["edge_lengths"] = double_array(q.edge_lengths);
  d["angle"] = summary_dict(q.angle);
  d["area"] = summary_dict(q.area);
  d["aspect_ratio"] = summary_dict(q.aspect_ratio);
  d["edge_length"] = summary_dict(q.edge_length);
  d["angle_histogram"] = histogram_dict(q.angle_histogram);
  d["area_histogram"] = histogram_dict(q.area_histogram);
  d["aspect_ratio_histogram"] = histogram_dict(q.aspect_ratio_histogram);
  d["edge_length_histogram"] = histogram_dict(q.edge_length_histogram);
  put_fields(d, {GAMER_FIELD(q, angles_below_min), GAMER_FIELD(q, angles_above_max)});
  d["faces_below_min_angle"] = index_array(q.faces_below_min_angle);
  d["faces_above_max_angle"] = index_array(q.faces_above_max_angle);
  d["valence_counts"] = count_array(q.valence_counts);
  d["wagon_wheels"] = index_array(q.wagon_wheels);
  d["degenerate_faces"] = index_array(q.degenerate_faces);
  d["degenerate_edges"] = index_rows_array(q.degenerate_edges);
  put_fields(d, {GAMER_FIELD(q, degeneracy_length), GAMER_FIELD(q, surface_area), GAMER_FIELD(q, volume)});
  d["area_centroid"] = vec(q.area_centroid);
  d["volume_centroid"] = vec(q.volume_centroid);
  d["bounding_box"] = py::make_tuple(vec(q.bounding_box.lo), vec(q.bounding_box.hi));
  d["bounding_box_diagonal"] = q.faces > 0 ? q.bounding_box.diagonal() : 0.0;
  return d;
}

py::dict topology_summary_dict(const SurfaceMesh& m, const TopologySummary& t) {
  const std::vector<Index> row = vertex_rows_of(m);
  auto edges = [&](const std::vector<std::array<Index, 2>>& v) {
    std::vector<std::array<Index, 2>> out;
    out.reserve(v.size());
    for (const auto& e : v) out.push_back({row[e[0]], row[e[1]]});
    return index_rows_array(out);
  };
  auto verts = [&](const std::vector<Index>& v) {
    std::vector<Index> out;
    out.reserve(v.size());
    for (Index x : v) out.push_back(row[x]);
    return index_array(out);
  };
  py::dict d;
  d["boundary_edges"] = edges(t.solid.boundary_edges);
  d["nonmanifold_edges"] = edges(t.solid.nonmanifold_edges);
  d["inconsistent_edges"] = edges(t.solid.inconsistent_edges);
  d["nonmanifold_vertices"] = verts(t.solid.nonmanifold_vertices);
  d["isolated_vertices"] = verts(t.solid.isolated_vertices);
  d["closed"] = t.solid.closed();
  d["manifold"] = t.solid.manifold();
  d["consistently_oriented"] = t.solid.consistently_oriented();
  d["orientable"] = t.solid.orientable;
  d["solid"] = t.is_solid();
  d["euler_characteristic"] = t.solid.euler_characteristic;
  d["n_components"] = t.components.size();
  d["betti"] = py::cast(std::vector<long long>(t.betti.begin(), t.betti.end()));
  put_fields(d, {GAMER_FIELD(t, genus), GAMER_FIELD(t, boundary_loops)});
  py::list comps;
  for (const auto& c : t.components) {
    py::dict cd;
    cd["n_vertices"] = c.vertices;
    cd["n_edges"] = c.edges;
    cd["n_faces"] = c.faces;
    put_fields(cd, {GAMER_FIELD(c, euler_characteristic), GAMER_FIELD(c, boundary_loops), GAMER_FIELD(c, closed),
        GAMER_FIELD(c, orientable), GAMER_FIELD(c, manifold)});
    cd["betti"] = py::cast(std::vector<long long>(c.betti.begin(), c.betti.end()));
    cd["genus"] = c.genus >= 0 ? py::object(py::int_(c.genus)) : py::object(py::none());
    comps.append(cd);
  }
  d["components"] = comps;
  std::vector<Index> per_face;
  per_face.reserve(m.size<2>());
  m.for_each<2>([&](FaceId f) { per_face.push_back(t.component_of_face[f.index]); });
  d["component_of_face"] = index_array(per_face);
  return d;
}

py::dict curvature_dict(const CurvatureField& c) {
  py::dict d;
  d["mean"] = double_array(c.mean);
  d["gaussian"] = double_array(c.gaussian);
  d["k1"] = double_array(c.k1);
  d["k2"] = double_array(c.k2);
  d["deviatoric"] = double_array(c.deviatoric);
  d["normals"] = vec3_array(c.normals);
  if (!c.direction1.empty()) {
    d["direction1"] = vec3_array(c.direction1);
    d["direction2"] = vec3_array(c.direction2);
  }
  py::array_t<bool> b(static_cast<py::ssize_t>(c.boundary.size()));
  for (std::size_t i = 0; i < c.boundary.size(); ++i) b.mutable_data()[i] = c.boundary[i] != 0;
  d["boundary"] = b;
  put_fields(d, {GAMER_FIELD(c, isolated_vertices), GAMER_FIELD(c, underdetermined_fits)});
  return d;
}

py::dict one_sided_dict(const OneSidedDistance& o) {
  py::dict d = fields_dict({GAMER_FIELD(o, max), GAMER_FIELD(o, mean), GAMER_FIELD(o, rms), GAMER_FIELD(o, samples)});
  d["worst_point"] = vec(o.worst_point);
  return d;
}

}  // namespace

void bind_analysis(py::module_& m) {
  py::class_<QualityOptions>(m, "QualityOptions", "Thresholds of mesh_quality (defaults in C++).")
      .def(py::init<>())
      .def_readwrite("min_angle_deg", &QualityOptions::min_angle_deg, "Angles below are counted (default 15).")
      .def_readwrite("max_angle_deg", &QualityOptions::max_angle_deg, "Angles above are counted (default 150).")
      .def_readwrite("wagon_wheel_valence", &QualityOptions::wagon_wheel_valence,
                     "Vertices with at least this many edges are listed (default 8).")
      .def_readwrite("degeneracy_tolerance", &QualityOptions::degeneracy_tolerance,
                     "x mean edge length: shorter edges and lower faces are degenerate (default 1e-4).")
      .def_readwrite("angle_bin_deg", &QualityOptions::angle_bin_deg, "Angle histogram bin width (default 5).")
      .def_readwrite("histogram_bins", &QualityOptions::histogram_bins, "Bins of the other histograms (default 20).")
      .def_readwrite("aspect_ratio_histogram_max", &QualityOptions::aspect_ratio_histogram_max,
                     "Aspect-ratio histogram spans [1, this] (default 10).");

  py::class_<CurvatureOptions>(m, "CurvatureOptions", "Options of curvature (defaults in C++).")
      .def(py::init<>())
      .def_property(
          "method", [](const CurvatureOptions& o) { return std::string(to_string(o.method)); },
          [](CurvatureOptions& o, const std::string& s) { o.method = curvature_method_from_string(s); },
          "'mdsb' (default) or 'jet'.")
      .def_readwrite("jet_degree", &CurvatureOptions::jet_degree, "2 (default), 3 or 4.")
      .def_readwrite("jet_rings", &CurvatureOptions::jet_rings, "Edge rings of the fit (default 2).")
      .def_readwrite("smoothing_passes", &CurvatureOptions::smoothing_passes,
                     "Averaging passes of k1, k2 over the 1-ring (default 0).");

  py::class_<DistanceOptions>(m, "DistanceOptions", "Sampling of surface_distance.")
      .def(py::init<>())
      .def_readwrite("face_sample_order", &DistanceOptions::face_sample_order,
                     "n^2 points per face besides the vertices (default 2; 0 = vertices only).");

  m.def(
      "mesh_quality",
      [](const SurfaceMesh& mesh, const QualityOptions& o) {
        return quality_dict(without_gil([&] { return mesh_quality(to_arrays(mesh), o); }));
      },
      py::arg("mesh"), py::arg("options") = QualityOptions(),
      "Per-face angles (degrees), areas, aspect ratios, edges and lengths, summaries, histograms, "
      "threshold counts, valence counts, wagon wheels, degenerate faces/edges, area, volume, centroids, "
      "bounding box. Indices are rows of mesh.vertices / mesh.faces.");
  m.def(
      "topology_summary",
      [](const SurfaceMesh& mesh) {
        return topology_summary_dict(mesh, without_gil([&] { return topology_summary(mesh); }));
      },
      py::arg("mesh"), "Solid check, components, Betti numbers, genus, boundary loops.");
  m.def(
      "self_intersections",
      [](const SurfaceMesh& mesh) {
        const auto pairs = without_gil([&] { return self_intersections(to_arrays(mesh)); });
        std::vector<std::array<Index, 2>> rows;
        rows.reserve(pairs.size());
        for (const auto& p : pairs) rows.push_back({p.first, p.second});
        return index_rows_array(rows);
      },
      py::arg("mesh"),
      "Pairs of intersecting non-adjacent faces, (k, 2) int32 face rows with i < j, sorted (exact "
      "predicates; faces sharing a vertex count if they meet elsewhere).");
  m.def(
      "curvature",
      [](const SurfaceMesh& mesh, const CurvatureOptions& o) {
        return curvature_dict(without_gil([&] { return curvature(to_arrays(mesh), o); }));
      },
      py::arg("mesh"), py::arg("options") = CurvatureOptions(),
      "Per-vertex mean, gaussian, k1 >= k2, deviatoric (and principal directions for jets); positive "
      "mean curvature for a sphere with outward normals.");
  m.def(
      "surface_distance",
      [](const SurfaceMesh& a, const SurfaceMesh& b, const DistanceOptions& o) {
        const SurfaceDistance d = without_gil([&] { return surface_distance(to_arrays(a), to_arrays(b), o); });
        py::dict out;
        out["a_to_b"] = one_sided_dict(d.a_to_b);
        out["b_to_a"] = one_sided_dict(d.b_to_a);
        put_fields(out, {GAMER_FIELD(d, hausdorff), GAMER_FIELD(d, rms), GAMER_FIELD(d, diagonal),
            GAMER_FIELD(d, relative_hausdorff), GAMER_FIELD(d, relative_rms)});
        return out;
      },
      py::arg("a"), py::arg("b"), py::arg("options") = DistanceOptions(),
      "One-sided and symmetric Hausdorff and RMS distance between two surfaces, also relative to "
      "the bounding-box diagonal of both.");
}

}  // namespace gamer::bindings
