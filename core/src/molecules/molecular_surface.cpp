// Molecular surfaces: grid set-up, field, cavities, contouring and statistics.
#include "gamer/molecules/molecular_surface.h"

#include <chrono>
#include <cmath>

#include "gamer/error.h"
#include "gamer/volumes/contour.h"
#include "molecules/molecule_common.h"
#include "molecules/molecule_fields.h"
#include "volumes/grid_tools.h"

namespace gamer {

SurfaceMethod parse_surface_method(const std::string& name) {
  const std::string n = detail::upper(name);
  if (n == "GAUSSIAN" || n == "GAUSS") return SurfaceMethod::kGaussian;
  if (n == "SAS") return SurfaceMethod::kSAS;
  if (n == "SES") return SurfaceMethod::kSES;
  throw MeshError("unknown molecular surface method '" + name + "' (expected gaussian, sas or ses)");
}

SurfaceArrays molecular_surface(const std::vector<Vec3>& c, const std::vector<double>& r,
                                const MolecularSurfaceOptions& o, MolecularSurfaceStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  auto report = [&](double f, const char* msg) {
    if (o.progress && !o.progress(f, msg)) throw Cancelled();
  };
  if (c.empty()) throw MeshError("molecular_surface: no atoms");
  if (c.size() != r.size())
    throw MeshError("molecular_surface: " + std::to_string(c.size()) + " centres but " + std::to_string(r.size()) +
                    " radii");
  if (!(o.spacing > 0) || !std::isfinite(o.spacing))
    throw InvalidArgument("molecular_surface: spacing must be positive (Angstrom), got " + std::to_string(o.spacing));
  if (!(o.probe_radius >= 0) || !std::isfinite(o.probe_radius))
    throw InvalidArgument("molecular_surface: probe_radius must be >= 0, got " + std::to_string(o.probe_radius));
  if (!(o.edge_margin >= 0 && o.edge_margin < 0.5))
    throw InvalidArgument("molecular_surface: edge_margin must be in [0, 0.5), got " + std::to_string(o.edge_margin));
  if (o.method == SurfaceMethod::kGaussian) {
    if (!(o.blobbyness < 0)) throw InvalidArgument("molecular_surface: blobbyness must be negative, got " + std::to_string(o.blobbyness));
    if (!(o.isovalue > 0)) throw InvalidArgument("molecular_surface: isovalue must be positive, got " + std::to_string(o.isovalue));
  }
  for (std::size_t a = 0; a < c.size(); ++a) {
    if (!(r[a] > 0) || !std::isfinite(r[a]))
      throw MeshError("molecular_surface: atom " + std::to_string(a) + " has radius " + std::to_string(r[a]) +
                      " (must be positive; assign radii first)");
    if (!c[a].allFinite()) throw MeshError("molecular_surface: atom " + std::to_string(a) + " has a non-finite position");
  }
  const double h = o.spacing;
  const double cutoff = 1e-4 * o.isovalue;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t a = 0; a < c.size(); ++a) {
    double reach = o.method == SurfaceMethod::kGaussian ? detail::gaussian_reach(r[a], o.blobbyness, cutoff)
                                                        : r[a] + o.probe_radius;
    lo = lo.cwiseMin(c[a] - Vec3::Constant(reach));
    hi = hi.cwiseMax(c[a] + Vec3::Constant(reach));
  }
  const double margin = 3 * h;
  ScalarGrid g;
  g.spacing = Vec3::Constant(h);
  g.origin = lo - Vec3::Constant(margin);
  double total = 1;
  for (int q = 0; q < 3; ++q) {
    const double n = std::ceil((hi[q] - lo[q] + 2 * margin) / h) + 1;
    total *= n;
    if (n > 2e9) total = 1e30;
    g.dims[q] = int(std::min(n, 2e9));
  }
  if (total > 2147483647.0)
    throw MeshError("molecular_surface: grid of " + std::to_string(g.dims[0]) + " x " + std::to_string(g.dims[1]) +
                    " x " + std::to_string(g.dims[2]) + " samples is too large; use a coarser spacing than " +
                    std::to_string(h));
  report(0.0, "density");
  double iso = 0.0;
  switch (o.method) {
    case SurfaceMethod::kGaussian:
      detail::gaussian_density(g, c, r, o.blobbyness, cutoff);
      // Contour log(density): for one atom it is B (d^2 - r^2), nearly linear in d at the surface, so
      // linear interpolation along edges places vertices far better than on the exponential itself.
      {
        const float floor_value = float(std::log(cutoff) - 10.0);
#pragma omp parallel for schedule(static)
        for (std::int64_t i = 0; i < std::int64_t(g.values.size()); ++i)
          g.values[i] = g.values[i] > 0 ? std::max(floor_value, std::log(g.values[i])) : floor_value;
      }
      iso = std::log(o.isovalue);
      break;
    case SurfaceMethod::kSAS:
      detail::sas_field(g, c, r, o.probe_radius);
      iso = 0.0;
      break;
    case SurfaceMethod::kSES:
      {
        std::vector<std::int32_t> owner;
        detail::sas_field(g, c, r, o.probe_radius, &owner);
        report(0.3, "distance transform");
        detail::ses_from_sas(g, o.probe_radius, c, r, owner);
      }
      iso = 0.0;
      break;
  }
  report(0.6, "cavities");
  const float fiso = float(iso);
  std::vector<std::size_t> counts;
  if (!o.keep_cavities) {
    std::vector<std::uint8_t> inside(g.size());
    for (std::size_t i = 0; i < g.size(); ++i) inside[i] = g.values[i] >= fiso;
    std::vector<std::uint8_t> cavity;
    counts = detail::find_cavities(g.dims, inside, false, &cavity);
    for (std::size_t i = 0; i < g.size(); ++i)
      if (cavity[i]) g.values[i] = fiso;  // == isovalue counts as inside
  }
  report(0.7, "contouring");
  ContourOptions co;
  co.isovalue = iso;
  co.edge_margin = o.edge_margin;
  ContourStats cs;
  SurfaceArrays s = contour_grid(g, co, &cs);
  if (o.marker != kUnmarked) s.markers.assign(s.faces.size(), o.marker);
  if (stats) {
    stats->grid_dims = g.dims;
    stats->spacing = h;
    stats->grid_origin = g.origin;
    stats->atoms = c.size();
    stats->vertices = s.vertices.size();
    stats->faces = s.faces.size();
    stats->components = cs.components;
    stats->cavity_volumes.clear();
    if (o.keep_cavities) {
      stats->cavity_volumes = detail::inward_component_volumes(s);  // exact, from the cavity surfaces
    } else {
      for (auto n : counts) stats->cavity_volumes.push_back(double(n) * h * h * h);
    }
    stats->cavities_kept = o.keep_cavities;
    stats->volume = signed_volume(s);
    stats->area = detail::surface_area(s);
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  report(1.0, "done");
  return s;
}

SurfaceArrays molecular_surface(const Molecule& m, const MolecularSurfaceOptions& o, MolecularSurfaceStats* stats) {
  std::vector<Vec3> c;
  std::vector<double> r;
  for (const auto& a : m.atoms) {
    c.push_back(a.position);
    r.push_back(a.radius);
  }
  return molecular_surface(c, r, o, stats);
}

}  // namespace gamer
