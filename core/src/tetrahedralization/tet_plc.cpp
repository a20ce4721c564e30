// The welded PLC of all domains and its input checks (see tet_plc.h).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <unordered_map>

#include "gamer/analysis/intersections.h"
#include "gamer/error.h"
#include "tetrahedralization/tet_domain_volume.h"
#include "tetrahedralization/tet_plc.h"

namespace gamer {

std::string round_trip_real(double x) {
  char buf[64];
  for (int prec = 6; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

namespace {

struct CoordHash {
  std::size_t operator()(const Vec3& v) const {
    std::uint64_t h = 1469598103934665603ull;
    for (int i = 0; i < 3; ++i) {
      double x = v[i] == 0.0 ? 0.0 : v[i];  // -0 == 0
      std::uint64_t bits;
      std::memcpy(&bits, &x, 8);
      h = (h ^ bits) * 1099511628211ull;
      h ^= h >> 29;
    }
    return static_cast<std::size_t>(h);
  }
};
struct TriHash {
  std::size_t operator()(const Triangle& t) const {
    return (std::size_t(t[0]) * 73856093u) ^ (std::size_t(t[1]) * 19349663u) ^ (std::size_t(t[2]) * 83492791u);
  }
};
Triangle sorted(Triangle t) {
  std::sort(t.begin(), t.end());
  return t;
}

std::string face_name(const Plc& plc, Index f) {
  return "face " + std::to_string(plc.origin[f].second) + " of domain " + std::to_string(plc.origin[f].first);
}

}  // namespace

Plc build_plc(const std::vector<Domain>& domains) {
  Plc plc;
  std::size_t nv = 0, nf = 0;
  for (const Domain& d : domains) {
    nv += d.surface.vertices.size();
    nf += d.surface.faces.size();
  }
  std::unordered_map<Vec3, Index, CoordHash> vmap;
  vmap.reserve(nv);
  plc.vertices.reserve(nv);
  std::unordered_map<Triangle, Index, TriHash> fmap;
  fmap.reserve(nf);
  plc.faces.reserve(nf);
  plc.markers.reserve(nf);
  plc.origin.reserve(nf);
  plc.domain_faces.resize(domains.size());
  plc.domain_flipped.resize(domains.size());
  std::vector<Index> remap;
  std::vector<Index> last_user, last_face;  // per PLC face: the last domain (and its face) that used it
  last_user.reserve(nf);
  last_face.reserve(nf);
  for (std::size_t d = 0; d < domains.size(); ++d) {
    const SurfaceArrays& s = domains[d].surface;
    if (!s.markers.empty() && s.markers.size() != s.faces.size())
      throw MeshError("domain " + std::to_string(d) + ": " + std::to_string(s.markers.size()) +
                      " face markers for " + std::to_string(s.faces.size()) + " faces");
    if (s.faces.empty()) throw MeshError("domain " + std::to_string(d) + " has no faces");
    detail::check_encloses_volume(s, "domain " + std::to_string(d));
    remap.resize(s.vertices.size());
    for (std::size_t v = 0; v < s.vertices.size(); ++v) {
      const Vec3& p = s.vertices[v];
      if (!p.allFinite())
        throw MeshError("domain " + std::to_string(d) + ": vertex " + std::to_string(v) + " is not finite");
      auto [it, inserted] = vmap.try_emplace(p, static_cast<Index>(plc.vertices.size()));
      if (inserted) plc.vertices.push_back(p);
      remap[v] = it->second;
    }
    plc.domain_faces[d].reserve(s.faces.size());
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
      Triangle t = s.faces[f];
      for (Index& i : t) {
        if (i >= s.vertices.size())
          throw MeshError("domain " + std::to_string(d) + ": face " + std::to_string(f) + " refers to vertex " +
                          std::to_string(i) + " of " + std::to_string(s.vertices.size()));
        i = remap[i];
      }
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
        throw MeshError("domain " + std::to_string(d) + ": face " + std::to_string(f) +
                        " is degenerate (two of its vertices coincide)");
      const Triangle key = sorted(t);
      const int marker = s.markers.empty() ? kUnmarked : s.markers[f];
      auto [it, inserted] = fmap.try_emplace(key, static_cast<Index>(plc.faces.size()));
      if (inserted) {
        plc.faces.push_back(t);
        plc.markers.push_back(marker);
        plc.origin.emplace_back(static_cast<Index>(d), static_cast<Index>(f));
        last_user.push_back(static_cast<Index>(d));
        last_face.push_back(static_cast<Index>(f));
      } else if (last_user[it->second] == d) {
        throw MeshError("domain " + std::to_string(d) + ": faces " + std::to_string(last_face[it->second]) + " and " +
                        std::to_string(f) + " are duplicates (same three vertices)");
      } else if (plc.markers[it->second] == kUnmarked) {
        plc.markers[it->second] = marker;  // a shared interface face: the first non-zero marker wins
      }
      last_user[it->second] = static_cast<Index>(d);
      last_face[it->second] = static_cast<Index>(f);
      plc.domain_faces[d].push_back(it->second);
      // Same orientation iff t is a cyclic rotation of the stored face.
      const Triangle& st = plc.faces[it->second];
      const int k0 = st[0] == t[0] ? 0 : st[1] == t[0] ? 1 : 2;
      plc.domain_flipped[d].push_back(st[(k0 + 1) % 3] != t[1]);
    }
  }
  return plc;
}

// Closed, manifold and consistently oriented, per domain.
void check_plc_topology(const std::vector<Domain>& domains, const Plc& plc) {
  // Closed and manifold, per domain: every edge in exactly two of the domain's faces.
  for (std::size_t d = 0; d < domains.size(); ++d) {
    // (edge key, local face * 2 + direction bit)
    std::vector<std::pair<std::uint64_t, std::uint64_t>> edges;
    const auto& fl = plc.domain_faces[d];
    edges.reserve(fl.size() * 3);
    for (std::size_t f = 0; f < fl.size(); ++f) {
      Triangle t = plc.faces[fl[f]];
      if (plc.domain_flipped[d][f]) std::swap(t[1], t[2]);
      for (int k = 0; k < 3; ++k) {
        const Index u = t[k], w = t[(k + 1) % 3];
        const std::uint64_t a = std::min(u, w), b = std::max(u, w);
        edges.emplace_back((a << 32) | b, std::uint64_t(f) * 2 + (u < w));
      }
    }
    std::sort(edges.begin(), edges.end());
    std::vector<std::string> open, nonmanifold, flipped;
    for (std::size_t s = 0; s < edges.size();) {
      std::size_t e = s;
      while (e < edges.size() && edges[e].first == edges[s].first) ++e;
      const std::size_t count = e - s;
      const Index a = Index(edges[s].first >> 32), b = Index(edges[s].first & 0xffffffffu);
      const std::string edge = "edge (" + std::to_string(a) + ", " + std::to_string(b) + ") of face";
      if (count == 1 && open.size() < 5) open.push_back(edge + " " + std::to_string(edges[s].second / 2));
      if (count > 2 && nonmanifold.size() < 5) {
        std::string faces;
        for (std::size_t k = s; k < e; ++k) faces += (k > s ? ", " : "s ") + std::to_string(edges[k].second / 2);
        nonmanifold.push_back(edge + faces);
      }
      if (count == 2 && (edges[s].second & 1) == (edges[s + 1].second & 1) && flipped.size() < 5)
        flipped.push_back(edge + "s " + std::to_string(edges[s].second / 2) + " and " +
                          std::to_string(edges[s + 1].second / 2));
      s = e;
    }
    const auto join = [](const std::vector<std::string>& v) {
      std::string r;
      for (const auto& s : v) r += (r.empty() ? "" : "; ") + s;
      return r;
    };
    if (!open.empty())
      throw MeshError("domain " + std::to_string(d) + " is not closed: boundary " + join(open) +
                      " (vertex numbers are after welding equal coordinates)");
    if (!nonmanifold.empty())
      throw MeshError("domain " + std::to_string(d) + " is not manifold: " + join(nonmanifold) +
                      " (vertex numbers are after welding equal coordinates)");
    if (!flipped.empty())
      throw MeshError("domain " + std::to_string(d) + " is not consistently oriented: " + join(flipped) +
                      " run the edge in the same direction (orient each component's faces all outward or all "
                      "inward; vertex numbers are after welding equal coordinates)");
  }
}

// Degenerate faces, intersections and near coincidences over all faces of all domains.
void check_plc_geometry(const Plc& plc, double relative_tolerance) {
  for (std::size_t f = 0; f < plc.faces.size(); ++f) {
    const Triangle& t = plc.faces[f];
    if (predicates::triangle_degenerate(plc.vertices[t[0]], plc.vertices[t[1]], plc.vertices[t[2]]))
      throw MeshError(face_name(plc, Index(f)) + " is degenerate (zero area)");
  }
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Vec3& v : plc.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  SelfIntersectionOptions so;
  so.max_pairs = 8;
  so.tolerance = relative_tolerance * (hi - lo).norm();
  const std::vector<FacePair> pairs = intersecting_face_pairs(SurfaceArrays{plc.vertices, plc.faces, {}}, so);
  if (pairs.empty()) return;
  bool any_hit = false;
  for (const FacePair& p : pairs) any_hit |= p.intersect;
  std::string msg;
  int listed = 0;
  for (const FacePair& p : pairs) {
    if (p.intersect != any_hit || listed == 5) continue;
    ++listed;
    const Index df = plc.origin[p.f].first, dg = plc.origin[p.g].first;
    std::string what;
    if (df == dg)
      what = "domain " + std::to_string(df) + (any_hit ? " is self-intersecting" : " has nearly coincident faces") +
             ": faces " + std::to_string(plc.origin[p.f].second) + " and " + std::to_string(plc.origin[p.g].second);
    else
      what = "the surfaces of domains " + std::to_string(df) + " and " + std::to_string(dg) +
             (any_hit ? " cross" : " nearly touch") + ": " + face_name(plc, p.f) +
             (any_hit ? " intersects " : " is within the tolerance of ") + face_name(plc, p.g);
    msg += (msg.empty() ? "" : "; ") + what;
  }
  if (!any_hit) msg += " (closer than " + round_trip_real(so.tolerance) + ", coincidence_tolerance * bbox diagonal)";
  throw MeshError(msg);
}

}  // namespace gamer
