// tetrahedralize's check that a closed domain surface encloses a volume (tet_domain_volume.h).
#include "tetrahedralization/tet_domain_volume.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <unordered_map>
#include <vector>

#include "gamer/error.h"
#include "gamer/volumes/contour.h"  // face_components

namespace gamer::detail {

namespace {
// Non-finite vertices and indices out of range are left to the checks that name them.
bool well_formed(const SurfaceArrays& s) {
  for (const Vec3& v : s.vertices)
    if (!v.allFinite()) return false;
  for (const Triangle& t : s.faces)
    for (Index i : t)
      if (i >= s.vertices.size()) return false;
  return !s.vertices.empty();
}

bool closed_by_index(const SurfaceArrays& s) {
  std::unordered_map<std::uint64_t, int> uses;
  uses.reserve(s.faces.size() * 3);
  for (const Triangle& t : s.faces)
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t a = t[k], b = t[(k + 1) % 3];
      ++uses[a < b ? (a << 32) | b : (b << 32) | a];
    }
  for (const auto& [edge, n] : uses)
    if (n != 2) return false;
  return true;
}
}  // namespace

void check_encloses_volume(const SurfaceArrays& s, const std::string& what) {
  if (!well_formed(s) || !closed_by_index(s)) return;
  // Per component (sharing a vertex), so that two components of opposite winding cannot cancel.
  int count = 0;
  const std::vector<int> comp = face_components(s, &count);
  std::vector<double> volume(std::size_t(count), 0.0);
  std::vector<Vec3> lo(std::size_t(count), Vec3::Constant(INFINITY)), hi(std::size_t(count), Vec3::Constant(-INFINITY));
  for (std::size_t f = 0; f < s.faces.size(); ++f) {
    const Vec3 &a = s.vertices[s.faces[f][0]], &b = s.vertices[s.faces[f][1]], &c = s.vertices[s.faces[f][2]];
    const std::size_t k = std::size_t(comp[f]);
    volume[k] += a.dot(b.cross(c)) / 6.0;
    lo[k] = lo[k].cwiseMin(a).cwiseMin(b).cwiseMin(c);
    hi[k] = hi[k].cwiseMax(a).cwiseMax(b).cwiseMax(c);
  }
  for (std::size_t k = 0; k < volume.size(); ++k) {
    const Vec3 size = hi[k] - lo[k];
    const double extent = size.maxCoeff();
    // Relative to the bounding box: rounding leaves about 1e-16 of a flat surface's volume.
    if (extent > 0 && std::abs(volume[k]) > 1e-12 * extent * extent * extent) continue;
    char box[96];
    std::snprintf(box, sizeof box, "%g x %g x %g", size.x(), size.y(), size.z());
    throw MeshError(what + (count > 1 ? " (its component " + std::to_string(k) + ")" : std::string()) +
                    " encloses no volume: its surface is closed but flat or collapsed (bounding box " + box +
                    "), so there is nothing to fill with tetrahedra; check its vertices (in Blender, an object "
                    "scaled to 0 along an axis: see its Scale)");
  }
}

}  // namespace gamer::detail
