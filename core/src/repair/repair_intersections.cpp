#include "gamer/repair/repair_intersections.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "gamer/analysis/intersections.h"
#include "gamer/error.h"
#include "gamer/mesh/geometry.h"
#include "gamer/repair/fill_holes.h"

namespace gamer {
namespace {

const char* const kWhere = "repair_self_intersections: ";

std::string point_text(const Vec3& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", p.x(), p.y(), p.z());
  return buf;
}

void check_options(const RepairIntersectionsOptions& o) {
  if (o.rings < 0 || o.rings > 10)
    throw InvalidArgument(std::string(kWhere) + "rings must be in 0..10, got " + std::to_string(o.rings));
  if (o.max_iterations < 1)
    throw InvalidArgument(std::string(kWhere) + "max_iterations must be >= 1, got " + std::to_string(o.max_iterations));
  if (!(o.pleat_angle >= 0 && o.pleat_angle <= 180))
    throw InvalidArgument(std::string(kWhere) + "pleat_angle must be in 0..180 degrees, got " +
                    std::to_string(o.pleat_angle));
  if (o.max_growth < 0)
    throw InvalidArgument(std::string(kWhere) + "max_growth must be >= 0, got " + std::to_string(o.max_growth));
}

// The cut and the fill need a closed, manifold, consistently oriented surface: every vertex is
// then a disc, so a removed region's rim is made of simple loops that fill_holes can close.
void check_input(const SurfaceMesh& m) {
  const TopologyReport t = topology(m);
  auto at = [&](const std::array<Index, 2>& e) {
    return " (e.g. edge " + point_text(position(m, e[0])) + " - " + point_text(position(m, e[1])) + ")";
  };
  if (!t.closed())
    throw MeshError(std::string(kWhere) + "the input is not closed: " + std::to_string(t.boundary_edges.size()) +
                    " boundary edges" + at(t.boundary_edges[0]) + "; fill its holes first");
  if (!t.nonmanifold_edges.empty())
    throw MeshError(std::string(kWhere) + "the input is not manifold: " + std::to_string(t.nonmanifold_edges.size()) +
                    " edges in more than two faces" + at(t.nonmanifold_edges[0]));
  if (!t.nonmanifold_vertices.empty())
    throw MeshError(std::string(kWhere) + "the input is not manifold: " +
                    std::to_string(t.nonmanifold_vertices.size()) + " pinched vertices (e.g. at " +
                    point_text(position(m, t.nonmanifold_vertices[0])) + ")");
  if (!t.consistently_oriented())
    throw MeshError(std::string(kWhere) + "the input is not consistently oriented: " +
                    std::to_string(t.inconsistent_edges.size()) + " edges" + at(t.inconsistent_edges[0]) +
                    "; run orient_outward first");
}

// Faces of the edges whose two faces' normals differ by more than angle_deg (0 = none), sorted.
std::vector<Index> pleat_faces(const SurfaceMesh& m, double angle_deg) {
  std::vector<Index> out;
  if (angle_deg <= 0) return out;
  const double c = std::cos(angle_deg * M_PI / 180.0);
  m.for_each<1>([&](EdgeId e) {
    if (m.up_count(e) != 2) return;
    const auto f = m.up(e);
    const Vec3 a = face_area_vector(m, f[0]), b = face_area_vector(m, f[1]);
    if (a.dot(b) < c * a.norm() * b.norm()) {
      out.push_back(f[0].index);
      out.push_back(f[1].index);
    }
  });
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// The faces to cut, by face slot.
using FaceMarks = std::vector<std::uint8_t>;

// Vertices of the marked faces, sorted.
std::vector<Index> cut_vertices(const SurfaceMesh& m, const FaceMarks& cut) {
  std::vector<Index> verts;
  m.for_each<2>([&](FaceId f) {
    if (cut[f.index])
      for (Index v : m.vertices(f)) verts.push_back(v);
  });
  std::sort(verts.begin(), verts.end());
  verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
  return verts;
}

// Marks every face around v.
void cut_star(const SurfaceMesh& m, Index v, FaceMarks& cut) {
  m.for_each_up(VertexId(v), [&](EdgeId e) { m.for_each_up(e, [&](FaceId f) { cut[f.index] = 1; }); });
}

// Adds every face that shares a vertex with a marked face, `rings` times.
void grow_rings(const SurfaceMesh& m, FaceMarks& cut, int rings) {
  for (int r = 0; r < rings; ++r)
    for (Index v : cut_vertices(m, cut)) cut_star(m, v, cut);
}

// Grows the cut at every vertex where it would not leave exactly one kept fan and one removed fan.
// Around a manifold interior vertex the faces form a cycle, so that holds exactly when two of its
// edges have one kept and one cut face. (A vertex whose faces are all cut is inside the hole.)
void make_rims_simple(const SurfaceMesh& m, FaceMarks& cut) {
  for (bool changed = true; changed;) {
    changed = false;
    for (Index v : cut_vertices(m, cut)) {
      int mixed = 0;
      bool kept = false;
      m.for_each_up(VertexId(v), [&](EdgeId e) {
        int c = 0, n = 0;
        m.for_each_up(e, [&](FaceId f) {
          c += cut[f.index];
          ++n;
        });
        if (c != n) kept = true;
        if (c > 0 && c < n) ++mixed;
      });
      if (kept && mixed != 2) {
        cut_star(m, v, cut);
        changed = true;
      }
    }
  }
}

// The cut's regions (faces joined across edges).
struct Region {
  int marker = kUnmarked;    // the faces' common marker, else kUnmarked
  bool intersecting = false; // holds a face of an intersecting pair
};
struct Regions {
  std::vector<Index> of_face;  // by face slot, kInvalidIndex outside the cut
  std::vector<Region> list;
};
Regions find_regions(const SurfaceMesh& m, const FaceMarks& cut, const FaceMarks& intersecting) {
  Regions r;
  r.of_face.assign(m.capacity<2>(), kInvalidIndex);
  std::vector<Index> stack;
  m.for_each<2>([&](FaceId seed) {
    if (!cut[seed.index] || r.of_face[seed.index] != kInvalidIndex) return;
    const Index id = static_cast<Index>(r.list.size());
    Region g;
    g.marker = m.data(seed).marker;
    r.of_face[seed.index] = id;
    stack.push_back(seed.index);
    while (!stack.empty()) {
      const FaceId f(stack.back());
      stack.pop_back();
      if (m.data(f).marker != g.marker) g.marker = kUnmarked;
      if (f.index < intersecting.size() && intersecting[f.index]) g.intersecting = true;
      for (int i = 0; i < 3; ++i)
        m.for_each_up(m.down(f, i), [&](FaceId h) {
          if (cut[h.index] && r.of_face[h.index] == kInvalidIndex) {
            r.of_face[h.index] = id;
            stack.push_back(h.index);
          }
        });
    }
    r.list.push_back(g);
  });
  return r;
}

// Removes the cut faces and the edges and vertices left without a face.
struct CutCounts {
  std::size_t faces = 0, vertices = 0;
};
CutCounts remove_faces(SurfaceMesh& m, const std::vector<FaceId>& faces) {
  CutCounts c;
  std::vector<EdgeId> edges;
  std::vector<Index> verts;
  for (FaceId f : faces) {
    for (int i = 0; i < 3; ++i) edges.push_back(m.down(f, i));
    for (Index v : m.vertices(f)) verts.push_back(v);
    m.remove(f);
    ++c.faces;
  }
  for (EdgeId e : edges)
    if (m.alive(e) && m.up_count(e) == 0) m.remove(e);
  std::sort(verts.begin(), verts.end());
  verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
  for (Index v : verts)
    if (m.up_count(VertexId(v)) == 0) {
      m.remove(VertexId(v));
      ++c.vertices;
    }
  return c;
}

// Pieces cut off from the rest: components with a boundary edge and at most max_faces faces.
std::vector<FaceId> speck_faces(const SurfaceMesh& m, std::size_t max_faces, std::size_t* specks) {
  std::vector<Index> comp;
  const std::size_t n = m.components(&comp);
  std::vector<std::size_t> size(n, 0);
  std::vector<std::uint8_t> open(n, 0);
  m.for_each<2>([&](FaceId f) {
    ++size[comp[f.index]];
    for (int i = 0; i < 3; ++i)
      if (m.up_count(m.down(f, i)) == 1) open[comp[f.index]] = 1;
  });
  std::vector<FaceId> out;
  m.for_each<2>([&](FaceId f) {
    const Index c = comp[f.index];
    if (open[c] && size[c] <= max_faces) out.push_back(f);
  });
  for (std::size_t c = 0; c < n; ++c) *specks += open[c] && size[c] <= max_faces;
  return out;
}

// Gives each patch (new faces joined across edges) the marker of the region whose hole it fills,
// found through one of its rim vertices (rim_region: by vertex slot, recorded before the cut).
void mark_patches(SurfaceMesh& m, const std::vector<std::uint8_t>& old_face, const std::vector<Index>& rim_region,
                  const Regions& regions) {
  auto is_new = [&](FaceId f) { return f.index >= old_face.size() || !old_face[f.index]; };
  std::vector<std::uint8_t> seen(m.capacity<2>(), 0);
  std::vector<FaceId> patch, stack;
  m.for_each<2>([&](FaceId seed) {
    if (!is_new(seed) || seen[seed.index]) return;
    patch.clear();
    seen[seed.index] = 1;
    stack.push_back(seed);
    int marker = kUnmarked;
    while (!stack.empty()) {
      const FaceId f = stack.back();
      stack.pop_back();
      patch.push_back(f);
      for (Index v : m.vertices(f))
        if (v < rim_region.size() && rim_region[v] != kInvalidIndex) marker = regions.list[rim_region[v]].marker;
      for (int i = 0; i < 3; ++i)
        m.for_each_up(m.down(f, i), [&](FaceId g) {
          if (is_new(g) && !seen[g.index]) {
            seen[g.index] = 1;
            stack.push_back(g);
          }
        });
    }
    for (FaceId f : patch) m.data(f).marker = marker;
  });
}

// Regions whose removal would cut the surface in two: their rim touches two or more pieces of the
// kept faces (joined across edges) larger than a speck.
std::vector<std::uint8_t> separating_regions(const SurfaceMesh& m, const Regions& regions, std::size_t speck) {
  std::vector<Index> parent(m.capacity<2>());
  for (Index i = 0; i < parent.size(); ++i) parent[i] = i;
  auto root = [&](Index a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  auto kept = [&](FaceId f) { return regions.of_face[f.index] == kInvalidIndex; };
  m.for_each<1>([&](EdgeId e) {
    const auto f = m.up(e);
    if (f.size() == 2 && kept(f[0]) && kept(f[1])) parent[root(f[0].index)] = root(f[1].index);
  });
  std::vector<std::size_t> size(parent.size(), 0);
  m.for_each<2>([&](FaceId f) {
    if (kept(f)) ++size[root(f.index)];
  });
  std::vector<Index> first(regions.list.size(), kInvalidIndex);
  std::vector<std::uint8_t> out(regions.list.size(), 0);
  m.for_each<1>([&](EdgeId e) {
    const auto f = m.up(e);
    if (f.size() != 2 || kept(f[0]) == kept(f[1])) return;
    const FaceId k = kept(f[0]) ? f[0] : f[1], c = kept(f[0]) ? f[1] : f[0];
    const Index piece = root(k.index), g = regions.of_face[c.index];
    if (size[piece] <= speck) return;
    if (first[g] == kInvalidIndex) first[g] = piece;
    else if (first[g] != piece) out[g] = 1;
  });
  return out;
}

// What one cut and fill did.
struct Round {
  std::size_t faces_removed = 0, vertices_removed = 0, faces_added = 0, vertices_added = 0, holes = 0, specks = 0;
  std::size_t regions_kept = 0;  // pleat-only regions left uncut because they separate the surface
  std::string failure;           // why a hole could not be filled (then the round failed)
};

// A component whose faces would all be cut is tangled throughout: dropped when it is a speck,
// otherwise the repair cannot keep it (throws).
void check_no_component_vanishes(const SurfaceMesh& m, const std::vector<FaceId>& faces, std::size_t speck, Round& r) {
  std::vector<Index> comp;
  const std::size_t n = m.components(&comp);
  std::vector<std::size_t> size(n, 0), cut(n, 0);
  m.for_each<2>([&](FaceId f) { ++size[comp[f.index]]; });
  for (FaceId f : faces) ++cut[comp[f.index]];
  for (std::size_t c = 0; c < n; ++c) {
    if (cut[c] < size[c]) continue;
    if (size[c] <= speck) {
      ++r.specks;
      continue;
    }
    Vec3 at = Vec3::Zero();
    m.for_each<2>([&](FaceId f) {
      if (comp[f.index] == c) at = position(m, m.vertices(f)[0]);
    });
    throw MeshError(std::string(kWhere) + "a whole component (" + std::to_string(size[c]) + " faces, near " +
                    point_text(at) + ") is tangled throughout and would be cut away; the mesh is unchanged");
  }
}

// Cuts the faces of `intersecting` grown by `rings` and those of `pleats` grown by `pleat_rings`,
// then fills the holes. A region without an intersecting face is left uncut when it separates the
// surface (a ring around a tube: filling both rims would split the tube in two). Returns false
// (m is then half done) when a hole could not be filled; a round that cuts nothing returns true
// with faces_removed == 0.
bool cut_and_fill(SurfaceMesh& m, const FaceMarks& intersecting, const std::vector<Index>& pleats, int rings,
                  int pleat_rings, const RepairIntersectionsOptions& o, Round& r) {
  FaceMarks cut = intersecting;
  cut.resize(m.capacity<2>(), 0);
  grow_rings(m, cut, rings);
  FaceMarks pleat_cut(m.capacity<2>(), 0);
  for (Index f : pleats) pleat_cut[f] = 1;
  grow_rings(m, pleat_cut, pleat_rings);
  for (std::size_t f = 0; f < cut.size(); ++f) cut[f] |= pleat_cut[f];
  make_rims_simple(m, cut);
  const Regions regions = find_regions(m, cut, intersecting);
  const std::vector<std::uint8_t> separating = separating_regions(m, regions, o.max_speck_faces);
  std::vector<Index> rim_region(m.capacity<0>(), kInvalidIndex);
  std::vector<FaceId> faces;
  std::vector<std::uint8_t> counted(regions.list.size(), 0);
  m.for_each<2>([&](FaceId f) {
    const Index g = regions.of_face[f.index];
    if (g == kInvalidIndex) return;
    const Region& region = regions.list[g];
    if (!region.intersecting && separating[g]) {
      r.regions_kept += !counted[g];
      counted[g] = 1;
      return;
    }
    faces.push_back(f);
    for (Index v : m.vertices(f)) rim_region[v] = g;
  });
  if (faces.empty()) return true;
  check_no_component_vanishes(m, faces, o.max_speck_faces, r);
  CutCounts c = remove_faces(m, faces);
  if (o.max_speck_faces > 0) {
    const CutCounts s = remove_faces(m, speck_faces(m, o.max_speck_faces, &r.specks));
    c.faces += s.faces;
    c.vertices += s.vertices;
  }
  r.faces_removed = c.faces;
  r.vertices_removed = c.vertices;
  std::vector<std::uint8_t> old_face(m.capacity<2>(), 0);
  m.for_each<2>([&](FaceId f) { old_face[f.index] = 1; });
  // Vertices removed by the cut may be reused by the fill: only surviving rim vertices count.
  for (Index v = 0; v < rim_region.size(); ++v)
    if (!m.alive(VertexId(v))) rim_region[v] = kInvalidIndex;
  FillHolesOptions fo;
  fo.max_hole_edges = o.max_hole_edges;
  const FillHolesStats fs = fill_holes(m, fo);
  for (const HoleReport& h : fs.holes)
    if (h.status != HoleStatus::filled) {
      r.failure = "a hole of " + std::to_string(h.loop.size()) + " edges near " + point_text(position(m, h.loop[0])) +
                  " could not be filled (" + to_string(h.status) + ")";
      return false;
    }
  mark_patches(m, old_face, rim_region, regions);
  r.faces_added = fs.faces_added;
  r.vertices_added = fs.vertices_added;
  r.holes = fs.holes_filled;
  return true;
}

FaceMarks faces_of_pairs(const SurfaceMesh& m, const std::vector<std::pair<FaceId, FaceId>>& pairs) {
  FaceMarks out(m.capacity<2>(), 0);
  for (const auto& p : pairs) out[p.first.index] = out[p.second.index] = 1;
  return out;
}

SurfaceMesh compacted(const SurfaceMesh& m) {
  SurfaceMesh out = surface_from_arrays(to_arrays(m));
  out.global() = m.global();
  return out;
}

}  // namespace

RepairIntersectionsStats repair_self_intersections(SurfaceMesh& mesh, const RepairIntersectionsOptions& o) {
  check_options(o);
  RepairIntersectionsStats st;
  st.faces_before = st.faces_after = mesh.size<2>();
  st.volume_before = st.volume_after = signed_volume(mesh);
  st.euler_before = st.euler_after = mesh.euler_characteristic();
  auto pairs = self_intersections(mesh);
  std::vector<Index> pleats = pleat_faces(mesh, o.pleat_angle);
  st.pairs_before = st.pairs_after = pairs.size();
  st.pleat_faces_before = st.pleat_faces_after = pleats.size();
  if (pairs.empty() && pleats.empty()) return st;
  check_input(mesh);

  SurfaceMesh work = mesh;
  for (int it = 0; it < o.max_iterations && !(pairs.empty() && pleats.empty()); ++it) {
    if (o.progress && !o.progress(double(it) / o.max_iterations,
                                  "iteration " + std::to_string(it + 1) + ": " + std::to_string(pairs.size()) +
                                      " intersecting pairs"))
      throw Cancelled();
    const FaceMarks intersecting = faces_of_pairs(work, pairs);
    Round r;
    SurfaceMesh attempt;
    bool ok = false;
    for (int g = 0; g <= o.max_growth && !ok; ++g) {
      attempt = work;
      r = Round{};
      ok = cut_and_fill(attempt, intersecting, pleats, o.rings + it + g, g, o, r);
    }
    if (!ok)
      throw MeshError(std::string(kWhere) + "the result would not be closed: " + r.failure + "; the mesh is unchanged");
    st.pleat_regions_kept = r.regions_kept;
    if (r.faces_removed == 0) break;  // only pleats that are not discs are left
    work = std::move(attempt);
    st.faces_removed += r.faces_removed;
    st.vertices_removed += r.vertices_removed;
    st.faces_added += r.faces_added;
    st.vertices_added += r.vertices_added;
    st.holes_filled += r.holes;
    st.specks_dropped += r.specks;
    ++st.iterations;
    pairs = self_intersections(work);
    pleats = pleat_faces(work, o.pleat_angle);
  }

  // Every hole was filled and every rim was one simple loop, so this holds by construction; it is
  // checked because the caller is promised a closed manifold.
  const TopologyReport t = topology(work);
  if (!t.closed() || !t.manifold())
    throw MeshError(std::string(kWhere) + "the result would not be a closed manifold (" +
                    std::to_string(t.boundary_edges.size()) + " boundary edges, " +
                    std::to_string(t.nonmanifold_edges.size()) + " non-manifold edges, " +
                    std::to_string(t.nonmanifold_vertices.size()) + " pinched vertices); the mesh is unchanged");
  if (work.size<2>() == 0)
    throw MeshError(std::string(kWhere) +
                    "the repair would leave no face: the whole surface is tangled; the mesh is unchanged");
  work = compacted(work);
  pairs = self_intersections(work);
  st.pairs_after = pairs.size();
  st.pleat_faces_after = pleat_faces(work, o.pleat_angle).size();
  const FaceMarks left = faces_of_pairs(work, pairs);
  for (Index f = 0; f < left.size(); ++f)
    if (left[f]) st.faces_left.push_back(f);
  st.faces_after = work.size<2>();
  st.volume_after = signed_volume(work);
  st.euler_after = work.euler_characteristic();
  if (o.progress && !o.progress(1.0, "repair done")) throw Cancelled();
  mesh = std::move(work);
  return st;
}

}  // namespace gamer
