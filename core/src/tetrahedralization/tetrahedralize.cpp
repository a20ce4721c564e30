// Tetrahedralization of nested domains with TetGen 1.5 (see gamer/tetrahedralization/tetrahedralize.h):
// the switches, and the entry point that welds the domains (tet_plc.cpp), finds region points, runs
// TetGen in a child process (tetgen_child.cpp) or in process (tetgen_io.cpp) and checks the bounds.
#include <omp.h>

#include <cmath>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "gamer/error.h"
#include "gamer/tetrahedralization/region_point.h"
#include "gamer/tetrahedralization/tetrahedralize.h"
#include "tetrahedralization/size_field.h"
#include "tetrahedralization/tet_plc.h"
#include "tetrahedralization/tetgen_child.h"
#include "tetrahedralization/tetgen_io.h"

namespace gamer {

namespace {

const TetOptionBounds& bounds_of(const std::string& name) {
  for (const TetOptionBounds& b : kTetOptionBounds)
    if (name == b.name) return b;
  throw std::logic_error("no bounds for " + name);
}

// `name` as the message gives it (size_field.gradation); its bounds by the part after the dot.
void check_in_bounds(const std::string& name, double value, const char* unit = "") {
  const TetOptionBounds& b = bounds_of(name.substr(name.rfind('.') + 1));
  if (value >= b.lo && value <= b.hi) return;  // false for NaN
  const std::string range = std::isinf(b.hi) ? "a number >= " + round_trip_real(b.lo)
                                             : "in [" + round_trip_real(b.lo) + ", " + round_trip_real(b.hi) + "]" + unit;
  throw InvalidArgument("tetrahedralize: " + name + " must be " + range + ", got " + round_trip_real(value));
}

void check_positive(const std::string& name, const std::optional<double>& value) {
  if (value && !(*value > 0 && std::isfinite(*value)))
    throw InvalidArgument("tetrahedralize: " + name + " must be > 0, got " + round_trip_real(*value));
}

}  // namespace

void check_tet_options(const TetOptions& o) {
  check_in_bounds("max_radius_edge_ratio", o.max_radius_edge_ratio);
  check_in_bounds("min_dihedral_angle", o.min_dihedral_angle, " degrees");
  check_in_bounds("optimization_level", o.optimization_level);
  check_in_bounds("optimization_max_dihedral", o.optimization_max_dihedral, " degrees");
  check_in_bounds("time_limit", o.time_limit);
  check_positive("max_volume", o.max_volume);
  check_positive("epsilon", o.epsilon);
  if (!o.size_field) return;
  const SizeField& f = *o.size_field;
  if (!o.quality)
    throw InvalidArgument("tetrahedralize: size_field needs quality=True (TetGen refines to the sizes only with q)");
  check_in_bounds("size_field.gradation", f.gradation);
  check_positive("size_field.surface_size", f.surface_size);
  check_positive("size_field.max_size", f.max_size);
  if (f.surface_size && f.max_size && *f.max_size < *f.surface_size)
    throw InvalidArgument("tetrahedralize: size_field.max_size (" + round_trip_real(*f.max_size) +
                          ") must be >= size_field.surface_size (" + round_trip_real(*f.surface_size) + ")");
}

std::string tetgen_switches(const TetOptions& o, bool regions, bool region_volumes) {
  std::string s = "pz";
  if (o.quality) s += "q" + round_trip_real(o.max_radius_edge_ratio) + "/" + round_trip_real(o.min_dihedral_angle);
  s += "O" + std::to_string(o.optimization_level);
  if (o.keep_input_surface) s += "Y";
  if (regions) s += "A";
  if (region_volumes) s += "a";
  if (o.max_volume) s += "a" + round_trip_real(*o.max_volume);
  if (o.second_order) s += "o2";
  if (o.size_field) s += "m";
  s += "T" + round_trip_real(o.epsilon);
  s += "o/" + round_trip_real(o.optimization_max_dihedral);
  if (!o.isolate || o.quiet) s += "Q";
  s += o.extra_switches;
  return s;
}

void check_tet_domains(const std::vector<Domain>& domains, double coincidence_tolerance) {
  if (domains.empty()) throw MeshError("tetrahedralize: no domains given");
  const Plc plc = build_plc(domains);
  check_plc_topology(domains, plc);
  check_plc_geometry(plc, coincidence_tolerance);
}

TetResult tetrahedralize(const std::vector<Domain>& domains, const TetOptions& options,
                         const ProgressCallback& progress) {
  const auto t0 = Clock::now();
  check_tet_options(options);
  if (domains.empty()) throw MeshError("tetrahedralize: no domains given");
  if (progress && !progress(0.0, "checking the input")) throw Cancelled();
  TetResult r;
  Plc plc = build_plc(domains);
  // Topology first (region points need closed, consistently oriented surfaces); the geometric checks run
  // in parallel with the TetGen child when isolated, before it otherwise.
  if (options.check_input) check_plc_topology(domains, plc);
  if (options.check_input && !options.isolate) check_plc_geometry(plc, options.coincidence_tolerance);
  for (std::size_t d = 0; d < domains.size(); ++d)
    if (domains[d].max_volume && !(*domains[d].max_volume > 0))
      throw MeshError("domain " + std::to_string(d) + ": max_volume must be > 0");
  if (progress && !progress(0.05, "finding region points")) throw Cancelled();
  std::vector<std::vector<Vec3>> points;
  try {
    points = find_region_points(domains);
  } catch (const MeshError&) {
    // A region point may be missing because surfaces cross: report that cause first.
    if (options.check_input && options.isolate) check_plc_geometry(plc, options.coincidence_tolerance);
    throw;
  }
  for (std::size_t d = 0; d < domains.size(); ++d)
    for (const Vec3& p : points[d]) {
    if (domains[d].is_hole) {
      plc.holes.insert(plc.holes.end(), {p.x(), p.y(), p.z()});
      r.stats.hole_points.push_back(p);
    } else {
      const double vol = domains[d].max_volume.value_or(-1.0);
      plc.region_volumes |= domains[d].max_volume.has_value();
      plc.regions.insert(plc.regions.end(), {p.x(), p.y(), p.z(), double(domains[d].marker), vol});
      r.stats.region_points.push_back(p);
    }
    }
  for (const Domain& d : domains) (d.is_hole ? r.stats.num_holes : r.stats.num_regions) += 1;
  r.stats.input_vertices = plc.vertices.size();
  r.stats.input_faces = plc.faces.size();
  r.stats.switches = tetgen_switches(options, !plc.regions.empty(), plc.region_volumes);
  r.stats.check_seconds = seconds_since(t0);
  if (progress && !progress(0.1, "starting TetGen")) throw Cancelled();

  if (options.isolate) {
    const double check_so_far = seconds_since(t0);
    std::function<void()> deferred;
    if (options.check_input)
      deferred = [&] {
        const auto tc = Clock::now();
        // One thread: TetGen (one thread) runs in the child meanwhile, so on two cores each gets one; a
        // second checking thread would only take TetGen's core from it.
        const int threads = omp_get_max_threads();
        omp_set_num_threads(1);
        try {
          check_plc_geometry(plc, options.coincidence_tolerance);
        } catch (...) {
          omp_set_num_threads(threads);
          throw;
        }
        omp_set_num_threads(threads);
        r.stats.check_seconds = check_so_far + seconds_since(tc);
      };
    run_isolated(plc, r.stats.switches, options, progress, r, deferred);
  } else {
    tetgenio in, out;
    fill_tetgenio(plc, in);
    const std::vector<double> sources = size_field_sources(plc, options);
    plc = Plc();
    tetgenbehavior b;
    std::vector<char> sw(r.stats.switches.begin(), r.stats.switches.end());
    sw.push_back('\0');
    if (!b.parse_commandline(sw.data())) throw MeshError("TetGen rejected the switches " + r.stats.switches);
    const auto t1 = Clock::now();
    try {
      run_tetgen(b, in, out, options, sources);
    } catch (int code) {
      throw MeshError(tetgen_error_message(code));
    }
    r.stats.tetgen_seconds = seconds_since(t1);
    convert_in_process(out, r);
  }
  if (r.mesh.cells.empty())
    throw MeshError("TetGen produced no tetrahedra (switches " + r.stats.switches +
                    "): the domains may be open, or every region a hole");
  r.mesh.vertex_markers = boundary_vertex_markers(r.mesh.vertices.size(), r.mesh.faces, r.mesh.face_markers,
                                                  options.unmarked_boundary_vertex_marker, r.mesh.cells, r.edge_nodes);
  if (options.quality)
    r.stats.bounds = check_tet_bounds(r.mesh, options.min_dihedral_angle, options.max_radius_edge_ratio,
                                      options.keep_input_surface);
  r.stats.num_vertices = r.mesh.vertices.size();
  r.stats.num_cells = r.mesh.cells.size();
  r.stats.num_faces = r.mesh.faces.size();
  r.stats.total_seconds = seconds_since(t0);
  if (progress && !progress(1.0, "done")) throw Cancelled();
  return r;
}

}  // namespace gamer
