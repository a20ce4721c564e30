// pygamer bindings of molecules, volumes, contouring and enclosing domains: arrays in, arrays out.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <tuple>

#include "array_convert.h"
#include "bind.h"
#include "fields_dict.h"
#include "python_progress.h"
#include "gamer/error.h"
#include "gamer/molecules/molecular_surface.h"
#include "gamer/molecules/molecule.h"
#include "gamer/tetrahedralization/enclosing_domain.h"
#include "gamer/volumes/contour.h"
#include "gamer/volumes/volume.h"

namespace py = pybind11;

namespace gamer::bindings {
namespace {

Vec3 to_vec3_1(const std::vector<double>& v, const char* what) {
  if (v.size() != 3) throw py::value_error(std::string(what) + " must have 3 values (x, y, z)");
  return Vec3(v[0], v[1], v[2]);
}

// (nz, ny, nx) array -> grid (x fastest).
ScalarGrid to_grid(const py::array_t<float, py::array::c_style | py::array::forcecast>& a, const std::vector<double>& spacing,
                   const std::vector<double>& origin) {
  if (a.ndim() != 3) throw py::value_error("volume must be a 3D array indexed [z, y, x], got ndim " + std::to_string(a.ndim()));
  ScalarGrid g;
  g.dims = {int(a.shape(2)), int(a.shape(1)), int(a.shape(0))};
  g.spacing = to_vec3_1(spacing, "spacing");
  g.origin = to_vec3_1(origin, "origin");
  g.values.resize(g.size());
  std::memcpy(g.values.data(), a.data(), g.size() * sizeof(float));
  return g;
}

// What both surfaces made from a grid (molecular and volume) report of themselves, under the same keys.
template <class Stats>
void put_surface_counts(py::dict& d, const Stats& s) {
  put_fields(d, {GAMER_FIELD(s, vertices), GAMER_FIELD(s, faces), GAMER_FIELD(s, components),
      GAMER_FIELD(s, cavity_volumes)});
}

py::dict molecular_stats(const MolecularSurfaceStats& s) {
  py::dict d;
  d["grid_dims"] = py::make_tuple(s.grid_dims[0], s.grid_dims[1], s.grid_dims[2]);
  d["spacing"] = s.spacing;
  d["grid_origin"] = py::make_tuple(s.grid_origin.x(), s.grid_origin.y(), s.grid_origin.z());
  d["atoms"] = s.atoms;
  put_surface_counts(d, s);
  put_fields(d, {GAMER_FIELD(s, cavities_kept), GAMER_FIELD(s, volume), GAMER_FIELD(s, area), GAMER_FIELD(s, seconds)});
  return d;
}

py::dict volume_stats(const VolumeSurfaceStats& s) {
  py::dict d;
  d["dims"] = py::make_tuple(s.dims[0], s.dims[1], s.dims[2]);
  d["spacing"] = py::make_tuple(s.spacing.x(), s.spacing.y(), s.spacing.z());
  put_fields(d, {GAMER_FIELD(s, inside_voxels), GAMER_FIELD(s, voxel_volume)});
  put_surface_counts(d, s);
  put_fields(d, {GAMER_FIELD(s, volume), GAMER_FIELD(s, seconds)});
  return d;
}

py::dict volume_dict(Volume&& v) {
  py::dict d;
  py::array_t<float> data({py::ssize_t(v.grid.dims[2]), py::ssize_t(v.grid.dims[1]), py::ssize_t(v.grid.dims[0])});
  std::memcpy(data.mutable_data(), v.grid.values.data(), v.grid.size() * sizeof(float));
  d["data"] = data;
  d["spacing"] = py::make_tuple(v.grid.spacing.x(), v.grid.spacing.y(), v.grid.spacing.z());
  d["origin"] = py::make_tuple(v.grid.origin.x(), v.grid.origin.y(), v.grid.origin.z());
  put_fields(d, {GAMER_FIELD(v, unit), GAMER_FIELD(v, format), GAMER_FIELD(v, dtype), GAMER_FIELD(v, path)});
  return d;
}

const char* method_name(SurfaceMethod m) {
  switch (m) {
    case SurfaceMethod::kGaussian: return "gaussian";
    case SurfaceMethod::kSAS: return "sas";
    case SurfaceMethod::kSES: break;
  }
  return "ses";
}

// The modes volume_surface takes (labels have volume_label_surfaces).
VolumeMode parse_volume_mode(const std::string& mode) {
  if (mode == "isovalue") return VolumeMode::kIsovalue;
  if (mode == "mask") return VolumeMode::kMask;
  throw py::value_error("mode must be 'isovalue' or 'mask' (labels: volume_label_surfaces), got '" + mode + "'");
}

// The option structs, bound once: their defaults are the C++ ones (pygamer.molecules builds them).
void bind_options(py::module_& m) {
  py::class_<MoleculeReadOptions>(m, "MoleculeReadOptions", "Options of read_molecule (defaults in C++).")
      .def(py::init<>())
      .def_readwrite("hetatm", &MoleculeReadOptions::hetatm, "Also read HETATM records (ligands, ions, water).")
      .def_readwrite("water", &MoleculeReadOptions::water, "With hetatm: also keep HOH/WAT/DOD/TIP3 waters.")
      .def_readwrite("all_altlocs", &MoleculeReadOptions::all_altlocs,
                     "False: keep the first alternate location of each atom only.")
      .def_readwrite("model", &MoleculeReadOptions::model, "Model number to read (1 = first); 0 = all models.")
      .def_readwrite("chains", &MoleculeReadOptions::chains, "Keep only these chain ids (empty = all).")
      .def_readwrite("hydrogens", &MoleculeReadOptions::hydrogens, "False: drop H (and D) atoms.");
  py::class_<RadiusOptions>(m, "RadiusOptions", "Options of the atomic radii (defaults in C++).")
      .def(py::init<>())
      .def_readwrite("keep_file_radii", &RadiusOptions::keep_file_radii,
                     "Keep radii read from a PQR (> 0); False: always use the table.")
      .def_readwrite("default_radius", &RadiusOptions::default_radius,
                     "Radius (A) of an element not in the table (and without an override).")
      .def_readwrite("overrides", &RadiusOptions::overrides,
                     "Tried first: [(key, radius)], key an element ('FE') or 'RES:NAME' (docs/molecules-and-volumes.md).");
  py::class_<MolecularSurfaceOptions>(m, "MolecularSurfaceOptions", "Options of molecular_surface (defaults in C++).")
      .def(py::init<>())
      .def_property(
          "method", [](const MolecularSurfaceOptions& o) { return std::string(method_name(o.method)); },
          [](MolecularSurfaceOptions& o, const std::string& name) { o.method = parse_surface_method(name); },
          "'ses' (solvent excluded), 'sas' (solvent accessible) or 'gaussian'.")
      .def_readwrite("spacing", &MolecularSurfaceOptions::spacing, "Grid spacing in A, used exactly.")
      .def_readwrite("probe_radius", &MolecularSurfaceOptions::probe_radius, "SAS/SES probe radius in A.")
      .def_readwrite("blobbyness", &MolecularSurfaceOptions::blobbyness, "Gaussian decay B (< 0).")
      .def_readwrite("isovalue", &MolecularSurfaceOptions::isovalue, "Gaussian contour level (> 0).")
      .def_readwrite("keep_cavities", &MolecularSurfaceOptions::keep_cavities,
                     "Keep internal cavity surfaces (False: fill the cavities).")
      .def_readwrite("edge_margin", &MolecularSurfaceOptions::edge_margin,
                     "No vertex nearer than this fraction of the spacing to a grid sample, in [0, 0.5).")
      .def_readwrite("marker", &MolecularSurfaceOptions::marker, "Marker written on every face.");
  py::class_<VolumeSurfaceOptions>(m, "VolumeSurfaceOptions", "Options of volume_surface (defaults in C++).")
      .def(py::init<>())
      .def_property(
          "mode", [](const VolumeSurfaceOptions& o) { return std::string(o.mode == VolumeMode::kMask ? "mask" : "isovalue"); },
          [](VolumeSurfaceOptions& o, const std::string& mode) { o.mode = parse_volume_mode(mode); },
          "'isovalue' (grey level) or 'mask' (inside where the value is not 0).")
      .def_readwrite("isovalue", &VolumeSurfaceOptions::isovalue, "Grey level of the surface (isovalue mode).")
      .def_readwrite("inside_above", &VolumeSurfaceOptions::inside_above,
                     "The inside is at or above the isovalue (False: at or below).")
      .def_readwrite("smooth_sigma", &VolumeSurfaceOptions::smooth_sigma,
                     "Gaussian pre-smoothing, standard deviation in the volume's length unit (0 = none).")
      .def_readwrite("keep_cavities", &VolumeSurfaceOptions::keep_cavities,
                     "Keep internal cavity surfaces (False: fill them).")
      .def_readwrite("marker", &VolumeSurfaceOptions::marker, "Marker written on every face.");
  py::class_<EnclosingDomainOptions>(m, "EnclosingDomainOptions",
                                     "Options of enclosing_box and enclosing_sphere (defaults in C++).")
      .def(py::init<>())
      .def_readwrite("margin", &EnclosingDomainOptions::margin, "Gap between the surfaces and the domain.")
      .def_readwrite("relative", &EnclosingDomainOptions::relative,
                     "The margin is a fraction of the largest bounding-box side (False: a length).")
      .def_readwrite("edge_length", &EnclosingDomainOptions::edge_length,
                     "Target edge length (0 = the mean edge length of the enclosed surfaces).")
      .def_readwrite("marker", &EnclosingDomainOptions::marker, "Marker of every face of the domain.");
}

py::tuple surface_tuple(const SurfaceArrays& s) {
  return py::make_tuple(vec3_array(s.vertices), triangle_array(s.faces), int_array(s.markers));
}

}  // namespace

void bind_molecule(py::module_& m) {
  bind_options(m);
  m.def(
      "read_molecule",
      [](const std::string& path, const MoleculeReadOptions& o, bool assign, const RadiusOptions& ro) {
        Molecule mol;
        std::size_t fallback = 0;
        {
          py::gil_scoped_release release;
          mol = read_molecule(path, o);
          if (assign) fallback = assign_radii(mol, ro);
        }
        const std::size_t n = mol.atoms.size();
        py::array_t<double> xyz({py::ssize_t(n), py::ssize_t(3)}), radius(n), charge(n), occupancy(n);
        py::array_t<std::int32_t> resseq(n), serial(n), line(n);
        py::array_t<bool> het(n);
        py::list element, name, resname, chain;
        for (std::size_t i = 0; i < n; ++i) {
          const Atom& a = mol.atoms[i];
          for (int q = 0; q < 3; ++q) xyz.mutable_at(i, q) = a.position[q];
          radius.mutable_at(i) = a.radius;
          charge.mutable_at(i) = a.charge;
          occupancy.mutable_at(i) = a.occupancy;
          resseq.mutable_at(i) = a.resseq;
          serial.mutable_at(i) = a.serial;
          line.mutable_at(i) = std::int32_t(a.line);
          het.mutable_at(i) = a.hetatm;
          element.append(a.element);
          name.append(a.name);
          resname.append(a.resname);
          chain.append(a.chain);
        }
        py::dict d;
        d["xyz"] = xyz;
        d["radius"] = radius;
        d["charge"] = charge;
        d["occupancy"] = occupancy;
        d["element"] = element;
        d["name"] = name;
        d["resname"] = resname;
        d["chain"] = chain;
        d["resseq"] = resseq;
        d["serial"] = serial;
        d["line"] = line;
        d["hetatm"] = het;
        put_fields(d, {GAMER_FIELD(mol, format), GAMER_FIELD(mol, path), GAMER_FIELD(mol, has_radii)});
        d["default_radius_atoms"] = fallback;
        return d;
      },
      py::arg("path"), py::arg("options") = MoleculeReadOptions{}, py::arg("assign_radii") = true,
      py::arg("radius_options") = RadiusOptions{},
      "Read a PDB/PQR/mmCIF file; with assign_radii, atoms without a radius get one (radius_options). "
      "Returns a dict of arrays: xyz (n,3), radius, charge, occupancy, resseq, serial, line, hetatm, and lists "
      "element, name, resname, chain.");

  m.def("element_radius", &element_radius, py::arg("element"),
        py::arg("default_radius") = RadiusOptions{}.default_radius,
        "van der Waals radius (A) of an element from GAMer's table (Bondi 1964, Mantina 2009).");

  m.def(
      "molecular_surface",
      [](const py::array_t<double, py::array::c_style | py::array::forcecast>& xyz,
         const py::array_t<double, py::array::c_style | py::array::forcecast>& radius, MolecularSurfaceOptions o,
         const ProgressArg& progress) {
        auto c = vec3_arg(xyz, "xyz");
        if (radius.ndim() != 1 || std::size_t(radius.shape(0)) != c.size())
          throw py::value_error("radius must have shape (n,) with n = " + std::to_string(c.size()));
        std::vector<double> r(radius.data(), radius.data() + radius.shape(0));
        o.progress = python_progress(progress);
        MolecularSurfaceStats st;
        SurfaceArrays s;
        {
          py::gil_scoped_release release;
          s = molecular_surface(c, r, o, &st);
        }
        return py::make_tuple(vec3_array(s.vertices), triangle_array(s.faces), molecular_stats(st));
      },
      py::arg("xyz"), py::arg("radius"), py::arg("options") = MolecularSurfaceOptions{},
      py::arg("progress") = py::none(),
      "Closed, oriented molecular surface (options.method 'ses', 'sas' or 'gaussian'). Returns (V, F, stats).");

  m.def(
      "read_volume",
      [](const std::string& path) {
        Volume v;
        {
          py::gil_scoped_release release;
          v = read_volume(path);
        }
        return volume_dict(std::move(v));
      },
      py::arg("path"),
      "Read an MRC/CCP4 map, TIFF stack or .npy file. Returns a dict: data (nz, ny, nx) float32, spacing, "
      "origin (x, y, z), unit, format, dtype.");

  m.def(
      "read_raw",
      [](const std::string& path, std::vector<int> dims, const std::string& dtype, bool big_endian,
         std::uint64_t header_bytes, std::vector<double> spacing, std::vector<double> origin) {
        if (dims.size() != 3) throw py::value_error("dims must be (nx, ny, nz)");
        RawOptions o;
        o.dims = {dims[0], dims[1], dims[2]};
        o.dtype = dtype;
        o.big_endian = big_endian;
        o.header_bytes = header_bytes;
        o.spacing = to_vec3_1(spacing, "spacing");
        o.origin = to_vec3_1(origin, "origin");
        Volume v;
        {
          py::gil_scoped_release release;
          v = read_raw(path, o);
        }
        return volume_dict(std::move(v));
      },
      py::arg("path"), py::arg("dims"), py::arg("dtype") = RawOptions{}.dtype,
      py::arg("big_endian") = RawOptions{}.big_endian, py::arg("header_bytes") = RawOptions{}.header_bytes,
      py::arg("spacing") = std::vector<double>{1, 1, 1}, py::arg("origin") = std::vector<double>{0, 0, 0},
      "Read raw samples; dims = (nx, ny, nz).");

  m.def(
      "volume_surface",
      [](const py::array_t<float, py::array::c_style | py::array::forcecast>& data, std::vector<double> spacing,
         std::vector<double> origin, VolumeSurfaceOptions o, const ProgressArg& progress) {
        ScalarGrid g = to_grid(data, spacing, origin);
        o.progress = python_progress(progress);
        VolumeSurfaceStats st;
        SurfaceArrays s;
        {
          py::gil_scoped_release release;
          s = volume_surface(g, o, &st);
        }
        return py::make_tuple(vec3_array(s.vertices), triangle_array(s.faces), volume_stats(st));
      },
      py::arg("data"), py::arg("spacing") = std::vector<double>{1, 1, 1}, py::arg("origin") = std::vector<double>{0, 0, 0},
      py::arg("options") = VolumeSurfaceOptions{}, py::arg("progress") = py::none(),
      "Closed, oriented surface of a volume indexed [z, y, x]: grey level at isovalue or binary mask. "
      "Returns (V, F, stats).");

  m.def(
      "volume_label_surfaces",
      [](const py::array_t<float, py::array::c_style | py::array::forcecast>& data, std::vector<double> spacing,
         std::vector<double> origin, std::vector<int> labels) {
        ScalarGrid g = to_grid(data, spacing, origin);
        VolumeSurfaceOptions o;
        o.mode = VolumeMode::kLabels;
        o.labels = std::move(labels);
        VolumeSurfaceStats st;
        LabelSurface ls;
        {
          py::gil_scoped_release release;
          ls = volume_label_surfaces(g, o, &st);
        }
        py::array_t<std::int32_t> pairs({py::ssize_t(ls.face_labels.size()), py::ssize_t(2)});
        for (std::size_t f = 0; f < ls.face_labels.size(); ++f) {
          pairs.mutable_at(f, 0) = ls.face_labels[f][0];
          pairs.mutable_at(f, 1) = ls.face_labels[f][1];
        }
        return py::make_tuple(vec3_array(ls.surface.vertices), triangle_array(ls.surface.faces), pairs, ls.labels,
                              volume_stats(st));
      },
      py::arg("data"), py::arg("spacing") = std::vector<double>{1, 1, 1}, py::arg("origin") = std::vector<double>{0, 0, 0},
      py::arg("labels") = std::vector<int>{},
      "Interfaces of a label image: (V, F, face_labels (m,2) with first > second and the normal pointing from "
      "the first label into the second, labels, stats).");

  m.def(
      "label_surface",
      [](const py::array_t<double, py::array::c_style | py::array::forcecast>& V,
         const py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>& F,
         const py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>& face_labels, int label) {
        LabelSurface ls;
        ls.surface.vertices = vec3_arg(V, "V");
        ls.surface.faces = index_rows_arg<3>(F, ls.surface.vertices.size(), "F");
        if (face_labels.ndim() != 2 || face_labels.shape(1) != 2 || std::size_t(face_labels.shape(0)) != ls.surface.faces.size())
          throw py::value_error("face_labels must have shape (m, 2) with m = len(F)");
        for (py::ssize_t f = 0; f < face_labels.shape(0); ++f) ls.face_labels.push_back({face_labels.at(f, 0), face_labels.at(f, 1)});
        return surface_tuple(label_surface(ls, label));
      },
      py::arg("V"), py::arg("F"), py::arg("face_labels"), py::arg("label"),
      "One label's closed outward surface out of volume_label_surfaces: (V, F, markers = label on the other side).");

  m.def(
      "contour_grid",
      [](const py::array_t<float, py::array::c_style | py::array::forcecast>& data, double isovalue,
         std::vector<double> spacing, std::vector<double> origin, bool inside_above) {
        ScalarGrid g = to_grid(data, spacing, origin);
        SurfaceArrays s;
        {
          py::gil_scoped_release release;
          s = contour_grid(g, ContourOptions{isovalue, inside_above});
        }
        return py::make_tuple(vec3_array(s.vertices), triangle_array(s.faces));
      },
      py::arg("data"), py::arg("isovalue") = ContourOptions{}.isovalue, py::arg("spacing") = std::vector<double>{1, 1, 1},
      py::arg("origin") = std::vector<double>{0, 0, 0}, py::arg("inside_above") = ContourOptions{}.inside_above,
      "Marching-tetrahedra isosurface of a [z, y, x] array: (V, F), closed and outward.");

  auto enclosing = [](const py::list& surfaces, EnclosingShape shape, EnclosingDomainOptions o) {
    std::vector<SurfaceArrays> in;
    for (const auto& item : surfaces) {
      auto t = item.cast<py::tuple>();
      if (t.size() < 2) throw py::value_error("each surface must be a (V, F) pair");
      SurfaceArrays s;
      s.vertices = vec3_arg(t[0], "V");
      s.faces = index_rows_arg<3>(t[1], s.vertices.size(), "F");
      in.push_back(std::move(s));
    }
    o.shape = shape;
    EnclosingDomainStats st;
    SurfaceArrays s;
    {
      py::gil_scoped_release release;
      s = enclosing_domain(in, o, &st);
    }
    py::dict d;
    d["lo"] = py::make_tuple(st.lo.x(), st.lo.y(), st.lo.z());
    d["hi"] = py::make_tuple(st.hi.x(), st.hi.y(), st.hi.z());
    d["centre"] = py::make_tuple(st.centre.x(), st.centre.y(), st.centre.z());
    put_fields(d, {GAMER_FIELD(st, radius), GAMER_FIELD(st, margin), GAMER_FIELD(st, edge_length),
        GAMER_FIELD(st, mean_edge)});
    return py::make_tuple(vec3_array(s.vertices), triangle_array(s.faces), int_array(s.markers), d);
  };
  const std::tuple<const char*, EnclosingShape, const char*> shapes[] = {
      {"enclosing_box", EnclosingShape::kBox, "Box around a list of (V, F) surfaces: (V, F, markers, stats)."},
      {"enclosing_sphere", EnclosingShape::kSphere,
       "Geodesic sphere around a list of (V, F) surfaces: (V, F, markers, stats)."}};
  for (const auto& [name, shape, doc] : shapes)
    m.def(
        name,
        [enclosing, shape = shape](const py::list& surfaces, const EnclosingDomainOptions& o) {
          return enclosing(surfaces, shape, o);
        },
        py::arg("surfaces"), py::arg("options") = EnclosingDomainOptions{}, doc);
}

}  // namespace gamer::bindings
