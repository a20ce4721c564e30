#pragma once
// Internal pieces shared by smooth.cpp, edge_flip.cpp and normal_smooth.cpp: a flat vertex -> face
// adjacency rebuilt once per iteration, vertex classification, visit stamps, the LST-damped vertex
// move. Not part of the public API.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Eigenvalues>

#include "gamer/mesh/geometry.h"
#include "gamer/mesh/large_vector.h"
#include "gamer/mesh/surface_mesh.h"

namespace gamer::smooth_detail {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;
// Loops over fewer elements than this run on one thread (a parallel region costs more).
constexpr std::int64_t kParallelMin = 4096;

// Visit marks over vertex and face handles sharing one counter: next() starts a new visit,
// insert_*() is true the first time a handle is seen in it.
struct StampStore {
  LargeVector<Index> vertex, face;
  Index current = 0;
  void next(std::size_t n_vertices, std::size_t n_faces) {
    if (vertex.size() < n_vertices) vertex.resize(n_vertices, 0);
    if (face.size() < n_faces) face.resize(n_faces, 0);
    if (++current == 0) {  // wrapped: forget every old mark
      std::fill(vertex.begin(), vertex.end(), 0);
      std::fill(face.begin(), face.end(), 0);
      current = 1;
    }
  }
  bool insert_vertex(Index i) {
    if (vertex[i] == current) return false;
    vertex[i] = current;
    return true;
  }
  bool insert_face(Index i) {
    if (face[i] == current) return false;
    face[i] = current;
    return true;
  }
};

// Vertex -> incident faces in CSR form, faces of a vertex in increasing handle order.
struct VertexFaces {
  LargeVector<Index> offset;  // capacity<0>() + 1
  LargeVector<Index> face;
  void build(const SurfaceMesh& m) {
    const std::size_t nv = m.capacity<0>();
    offset.assign(nv + 1, 0);
    m.for_each<2>([&](FaceId f) {
      for (Index v : m.vertices(f)) ++offset[v + 1];
    });
    for (std::size_t v = 0; v < nv; ++v) offset[v + 1] += offset[v];
    face.resize(offset[nv]);
    LargeVector<Index> fill(offset.begin(), offset.end() - 1);
    m.for_each<2>([&](FaceId f) {
      for (Index v : m.vertices(f)) face[fill[v]++] = f.index;
    });
  }
  const Index* begin(Index v) const { return face.data() + offset[v]; }
  const Index* end(Index v) const { return face.data() + offset[v + 1]; }
  Index count(Index v) const { return offset[v + 1] - offset[v]; }
};

// The other two vertices of face names n seen from v, in oriented order (v, first, second).
inline void others(const Triangle& n, Index v, Index& first, Index& second) {
  if (n[0] == v) {
    first = n[1], second = n[2];
  } else if (n[1] == v) {
    first = n[2], second = n[0];
  } else {
    first = n[0], second = n[1];
  }
}

enum VertexClass : std::uint8_t { kInterior = 0, kBoundary = 1, kNonManifold = 2, kIsolated = 3 };

// Neighbour table of one vertex built from its faces: each neighbour with the third vertices of
// the (up to two) faces of the edge to it.
struct NeighbourEntry {
  Index s;
  Index opposite[2];
  int count;
};

// Fills `table` from the faces of v (given as face handles, duplicates allowed and skipped via
// `seen`, a scratch list). Returns the number of distinct faces.
template <class FaceRange>
std::size_t neighbour_table(const SurfaceMesh& m, Index v, const FaceRange& faces, std::vector<NeighbourEntry>& table,
                            std::vector<Index>& seen) {
  table.clear();
  seen.clear();
  auto add = [&](Index s, Index opp) {
    for (auto& e : table)
      if (e.s == s) {
        if (e.count < 2) e.opposite[e.count] = opp;
        ++e.count;
        return;
      }
    table.push_back({s, {opp, kInvalidIndex}, 1});
  };
  for (Index f : faces) {
    if (std::find(seen.begin(), seen.end(), f) != seen.end()) continue;
    seen.push_back(f);
    Index a, b;
    others(m.vertices(FaceId(f)), v, a, b);
    add(a, b);
    add(b, a);
  }
  return seen.size();
}

// Classifies a vertex from its neighbour table (faces already deduplicated): interior when every
// edge has two faces and the faces form one closed fan, boundary for one open fan, otherwise
// non-manifold (isolated when it has no face).
inline VertexClass classify(const SurfaceMesh& m, Index v, const std::vector<Index>& faces,
                            const std::vector<NeighbourEntry>& table, std::vector<Index>& queue,
                            std::vector<char>& reached) {
  if (faces.empty()) return kIsolated;
  int ones = 0;
  for (const auto& e : table) {
    if (e.count > 2) return kNonManifold;
    if (e.count == 1) ++ones;
  }
  if (ones != 0 && ones != 2) return kNonManifold;
  // The faces must be connected through edges at v: walk from the first face.
  queue.clear();
  reached.assign(faces.size(), 0);
  reached[0] = 1;
  queue.push_back(0);
  for (std::size_t q = 0; q < queue.size(); ++q) {
    Index a, b;
    others(m.vertices(FaceId(faces[queue[q]])), v, a, b);
    for (std::size_t k = 0; k < faces.size(); ++k) {
      if (reached[k]) continue;
      Index c, d;
      others(m.vertices(FaceId(faces[k])), v, c, d);
      if (c == a || c == b || d == a || d == b) {
        reached[k] = 1;
        queue.push_back(static_cast<Index>(k));
      }
    }
  }
  if (queue.size() != faces.size()) return kNonManifold;
  return ones ? kBoundary : kInterior;
}

// The law of cosines at the smallest corner of a triangle given squared side lengths opposite each
// corner: numerator p + q - s and the squared side lengths p, q adjacent to it (s the shortest,
// opposite it), so that its cosine is num / (2 sqrt(p q)).
struct SmallestCorner {
  double num, p, q;
};
inline SmallestCorner smallest_corner(double a2, double b2, double c2) {
  double shortest = a2, p = b2, q = c2;
  if (b2 < shortest) shortest = b2, p = a2, q = c2;
  if (c2 < shortest) shortest = c2, p = a2, q = b2;
  return {p + q - shortest, p, q};
}

// Largest cosine among the three corners of a triangle given squared side lengths opposite each
// corner: the cosine of the smallest angle, which is opposite the shortest side (one square root
// instead of three; this runs for every edge of every flip pass). 1 for a degenerate triangle.
inline double max_corner_cos(double a2, double b2, double c2) {
  if (!(a2 > 0 && b2 > 0 && c2 > 0)) return 1.0;
  const SmallestCorner c = smallest_corner(a2, b2, c2);
  return std::min(1.0, c.num / (2 * std::sqrt(c.p * c.q)));
}

// For comparisons only: c |c| of max_corner_cos's c, which orders triangles the same way (it
// grows as the smallest angle shrinks) without the square root. 1 for a degenerate triangle.
inline double max_corner_cos_key(double a2, double b2, double c2) {
  if (!(a2 > 0 && b2 > 0 && c2 > 0)) return 1.0;
  const SmallestCorner c = smallest_corner(a2, b2, c2);
  return std::min(1.0, c.num * std::abs(c.num) / (4 * c.p * c.q));
}

// max_corner_cos_key of face f, its corners at pos(v).
template <class Position>
double face_angle_key(const SurfaceMesh& m, FaceId f, Position&& pos) {
  const Triangle& t = m.vertices(f);
  const Vec3 &a = pos(t[0]), &b = pos(t[1]), &c = pos(t[2]);
  return max_corner_cos_key((b - c).squaredNorm(), (c - a).squaredNorm(), (a - b).squaredNorm());
}

// Per-thread scratch of the vertex move.
struct MoveScratch {
  std::vector<NeighbourEntry> table;
  std::vector<Index> seen, ring, faces, queue;
  std::vector<char> reached;
  std::vector<Vec3> face_vectors;
  StampStore* stamps = nullptr;  // sized to the mesh; one per thread
};

// What a smoothing step computes once per face before the moves: its unit normal and its
// face_angle_key (one 32-byte record, so the array of 100k faces and up lies on huge pages).
struct StepFace {
  Vec3 normal;
  double angle_key;
};

// Adjacency through the CSR and precomputed face records.
struct CsrSource {
  const VertexFaces* vf;
  const LargeVector<StepFace>* faces;
  const LargeVector<Vec3>* umbrellas;  // umbrella_vector() of every vertex slot
  template <class F>
  void for_each_face(const SurfaceMesh&, Index v, F&& f) const {
    for (const Index* p = vf->begin(v); p != vf->end(v); ++p) f(*p);
  }
  Vec3 normal(const SurfaceMesh&, Index f) const { return (*faces)[f].normal; }
  Vec3 umbrella(const SurfaceMesh&, Index v) const { return (*umbrellas)[v]; }
  double angle_key(const SurfaceMesh&, Index f) const { return (*faces)[f].angle_key; }
};

// Umbrella vector of v: mean of the other corners of its faces minus v (each neighbour of an
// interior vertex is a corner of two faces, so this is the neighbour centroid); zero without faces.
template <class FaceLoop>
Vec3 umbrella_vector(const SurfaceMesh& m, Index v, FaceLoop&& loop) {
  Vec3 sum = Vec3::Zero();
  std::size_t corners = 0;
  loop([&](Index f) {
    Index a, b;
    others(m.vertices(FaceId(f)), v, a, b);
    sum += position(m, a) + position(m, b);
    corners += 2;
  });
  return corners ? Vec3(sum / double(corners) - position(m, v)) : Vec3::Zero();
}

// Adjacency through the mesh's coface lists (faces may be reported twice), normals on the fly.
struct MeshSource {
  template <class F>
  void for_each_face(const SurfaceMesh& m, Index v, F&& f) const {
    m.for_each_up(VertexId(v), [&](EdgeId e) { m.for_each_up(e, [&](FaceId c) { f(c.index); }); });
  }
  Vec3 normal(const SurfaceMesh& m, Index f) const { return face_normal(m, FaceId(f)); }
  Vec3 umbrella(const SurfaceMesh& m, Index v) const {
    // Faces come twice through the edge lists; the mean is the same.
    return umbrella_vector(m, v, [&](auto&& f) { for_each_face(m, v, f); });
  }
  double angle_key(const SurfaceMesh& m, Index f) const {
    return face_angle_key(m, FaceId(f), [&](Index v) -> const Vec3& { return position(m, v); });
  }
};

// MeshSource with a memo of the face normals and umbrella vectors it computes: neighbouring moves of
// a step read many of the same ones (positions do not change during a step, so a value once computed
// stays right, and the moves are the same to the bit). The memo is direct-mapped by handle, one per
// thread and step, on that thread's stack: no heap memory, so it cannot change glibc's trimming of
// the caller's heap (a per-handle array did, and every later call paid page faults for it).
struct MemoMeshSource : MeshSource {
  struct Memo {
    // 1024 slots each (64 KiB a thread) find nearly every value that 2048 or 4096 would.
    static constexpr Index kSlots = 1024;  // a power of two
    struct Slot {
      Index key = kInvalidIndex;
      Vec3 value;
    };
    std::array<Slot, kSlots> normals, umbrellas;
    // The value of handle `key` in `slots`, computed and stored when its slot holds another.
    template <class Compute>
    static const Vec3& recall(std::array<Slot, kSlots>& slots, Index key, Compute&& compute) {
      Slot& s = slots[key & (kSlots - 1)];
      if (s.key != key) s = {key, compute()};
      return s.value;
    }
  };
  Memo* memo;
  Vec3 normal(const SurfaceMesh& m, Index f) const {
    return Memo::recall(memo->normals, f, [&] { return MeshSource::normal(m, f); });
  }
  Vec3 umbrella(const SurfaceMesh& m, Index v) const {
    return Memo::recall(memo->umbrellas, v, [&] { return MeshSource::umbrella(m, v); });
  }
};

// LST of v: sum of n n^T over the distinct faces incident to v and its neighbours up to rings-1
// edges away. s.table must hold v's neighbour table (its first ring). Starts a new visit of s.stamps.
template <class Source>
Eigen::Matrix3d lst(const SurfaceMesh& m, const Source& src, Index v, int rings, MoveScratch& s) {
  StampStore& st = *s.stamps;
  st.next(m.capacity<0>(), m.capacity<2>());
  s.ring.clear();
  s.ring.push_back(v);
  st.insert_vertex(v);
  if (rings > 1)
    for (const auto& e : s.table)
      if (st.insert_vertex(e.s)) s.ring.push_back(e.s);
  std::size_t begin = 1;
  for (int d = 2; d < rings; ++d) {
    const std::size_t end = s.ring.size();
    for (std::size_t i = begin; i < end; ++i)
      src.for_each_face(m, s.ring[i], [&](Index f) {
        for (Index u : m.vertices(FaceId(f)))
          if (st.insert_vertex(u)) s.ring.push_back(u);
      });
    begin = end;
  }
  double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  for (Index w : s.ring)
    src.for_each_face(m, w, [&](Index f) {
      if (!st.insert_face(f)) return;
      const Vec3 n = src.normal(m, f);
      xx += n.x() * n.x();
      xy += n.x() * n.y();
      xz += n.x() * n.z();
      yy += n.y() * n.y();
      yz += n.y() * n.z();
      zz += n.z() * n.z();
    });
  Eigen::Matrix3d t;
  t << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  return t;
}

// Angle-weighted target of v from its neighbour table (every entry must have two opposites).
// Returns false when the weights vanish.
inline bool angle_target(const SurfaceMesh& m, Index v, const std::vector<NeighbourEntry>& table, Vec3& target) {
  const Vec3& x = position(m, v);
  Vec3 sum = Vec3::Zero();
  double wsum = 0;
  for (const auto& e : table) {
    const Vec3& ps = position(m, e.s);
    const Vec3 pu = position(m, e.opposite[0]) - ps, pw = position(m, e.opposite[1]) - ps;
    const double lu = pu.norm(), lw = pw.norm();
    if (!(lu > 0) || !(lw > 0)) continue;  // zero-length edge: no information
    const double inv = 1.0 / (lu * lw);
    const Vec3 u = pu * (lw * inv), w = pw * (lu * inv);  // unit vectors, one division for both
    const double alpha = 1.0 + u.dot(w);
    const Vec3 bis = u + w;
    // The plane's normal (u x w) x bis, left unnormalised: x - ((x - s) . P) P / (P . P) projects
    // onto the plane all the same.
    Vec3 perp = u.cross(w).cross(bis);
    double lp2 = perp.squaredNorm();
    if (!(lp2 > 1e-24 * bis.squaredNorm() && lp2 > 0)) {
      perp = u;  // degenerate angle: GAMer's fallback
      lp2 = 1;
    }
    const Vec3 xi = x - ((x - ps).dot(perp) / lp2) * perp;
    sum += alpha * xi;
    wsum += alpha;
  }
  if (!(wsum > 0)) return false;
  target = sum / wsum;
  return true;
}

// max_corner_cos_key of v's worst face (deduplicated list) with v placed at x: grows as the
// smallest angle around v shrinks.
template <class FaceList>
double local_angle_key(const SurfaceMesh& m, Index v, const Vec3& x, const FaceList& faces) {
  double worst = -1;
  for (Index f : faces) {
    Index a, b;
    others(m.vertices(FaceId(f)), v, a, b);
    const Vec3 &pa = position(m, a), &pb = position(m, b);
    worst = std::max(worst, max_corner_cos_key((pa - pb).squaredNorm(), (x - pb).squaredNorm(), (x - pa).squaredNorm()));
  }
  return worst;
}

// The area vectors of v's faces (deduplicated list) with v placed at x: (a - x) x (b - x) for the
// other corners a, b in oriented order, into face_vectors; returns their sum.
template <class FaceList>
Vec3 star_area_vectors(const SurfaceMesh& m, Index v, const Vec3& x, const FaceList& faces, std::vector<Vec3>& face_vectors) {
  Vec3 area = Vec3::Zero();
  face_vectors.clear();
  for (Index f : faces) {
    Index a, b;
    others(m.vertices(FaceId(f)), v, a, b);
    face_vectors.push_back((position(m, a) - x).cross(position(m, b) - x));
    area += face_vectors.back();
  }
  return area;
}

// True when a face of the star turns against the star's area vector (the sum of its faces' area
// vectors): the surface folds back on itself at v (a pleat or a spike).
inline bool star_folded(const std::vector<Vec3>& face_vectors, const Vec3& area) {
  for (const Vec3& fv : face_vectors)
    if (fv.dot(area) < 0) return true;
  return false;
}

// The two neighbours of a vertex on a ridge line (exactly two of its edges are sharp), where they are.
struct RidgeLine {
  Vec3 a, b;
};

// A vertex on a ridge line moves only along it: to the point nearest its free move on the segments
// from x towards a and towards b, at most a third of the way (so that two neighbours on the line,
// moving at the same time, never meet). Each step moves the vertex along one of its own ridge edges,
// so the ridge stays on the polyline it was (feature vertices slide along their feature edges, as in
// Botsch and Kobbelt, "A remeshing approach to multiresolution modeling", SGP 2004).
inline Vec3 along_ridge(const Vec3& x, const RidgeLine& r, const Vec3& free_move) {
  Vec3 best = x;
  double best_d2 = (free_move - x).squaredNorm();
  for (const Vec3* end : {&r.a, &r.b}) {
    const Vec3 d = (*end - x) / 3.0;
    const double dd = d.squaredNorm();
    if (!(dd > 0)) continue;
    const Vec3 p = x + std::clamp((free_move - x).dot(d) / dd, 0.0, 1.0) * d;
    const double d2 = (free_move - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = p;
    }
  }
  return best;
}

// The damped move of a free vertex v; false when v cannot move (not interior manifold, or no
// information). new_position receives the moved position. noise_weight scales the normal part of
// the bi-Laplacian term U(v) - mean U(s) added to the angle target (0: angle target only).
// keep_volume takes the volume-changing component out of the damped angle move.
// ridge: v is on a ridge line and moves only along it (along_ridge), else nullptr.
// s.seen and s.table must hold v's faces and neighbour table (neighbour_table); vertex_move below
// builds them first.
template <class Source>
bool vertex_move_from_table(const SurfaceMesh& m, const Source& src, Index v, int rings, double noise_weight,
                            bool keep_volume, MoveScratch& s, Vec3& new_position, const RidgeLine* ridge = nullptr) {
  if (s.table.size() < 3) return false;
  for (const auto& e : s.table)
    if (e.count != 2) return false;
  Vec3 target;
  if (!angle_target(m, v, s.table, target)) return false;
  const Vec3& x = position(m, v);
  const Vec3 star_area = star_area_vectors(m, v, x, s.seen, s.face_vectors);
  Vec3 moved = x;
  if (star_folded(s.face_vectors, star_area)) {
    // The LST cannot tell a pleat from a feature (its normals spread in every direction, so every
    // direction is damped), and a folded star is no feature: move to the neighbours' centroid.
    moved += src.umbrella(m, v);
  } else {
    const Eigen::Matrix3d t = lst(m, src, v, rings, s);
    // (I + T)^-1 scales the components of a move along T's eigenvectors by 1 / (1 + lambda_k): the
    // damping, without an eigen-decomposition (T is positive semi-definite, so I + T is invertible
    // with eigenvalues >= 1, a well-conditioned 3x3 inverse).
    const Eigen::Matrix3d damping = (Eigen::Matrix3d::Identity() + t).inverse();
    Vec3 step = damping * (target - x);
    if (keep_volume) {
      // Moving x by u changes the enclosed volume by u . A / 6, A = sum over the faces (x, a, b) of
      // (a - x) x (b - x) (the other corners fixed). The angle move shrinks curved surfaces like a
      // Laplacian; its component along A is taken out, so the local volume is kept to first order.
      const double a2 = star_area.squaredNorm();
      if (a2 > 0) step -= (step.dot(star_area) / a2) * star_area;
    }
    if (noise_weight != 0) {
      // Normal part of the bi-Laplacian along the dominant LST direction (the surface normal).
      Vec3 mean = Vec3::Zero();
      for (const auto& e : s.table) mean += src.umbrella(m, e.s);
      const Vec3 b = src.umbrella(m, v) - mean / double(s.table.size());
      // (An eigenvector by power iteration from the star's area vector was cheaper, but where it had
      // not converged, at ridges and pleats, the real cell meshes ended with smaller angles.)
      const Vec3 nv = eigen_decreasing(t).vectors.col(0);
      step += damping * (noise_weight * nv.dot(b) * nv);
    }
    moved += step;
  }
  if (!moved.allFinite()) return false;
  if (ridge) moved = along_ridge(x, *ridge, moved);
  // Quality guard: the smallest angle of the faces around v (neighbours where they are now) must not
  // get smaller; otherwise try half and a quarter of the move, else stay. (The faces' keys where
  // they are come from the source, a CsrSource's from the step's face pass: each face once instead
  // of once per corner; the same values, the key not depending on where a face's corners start.)
  double before = -1;
  for (Index f : s.seen) before = std::max(before, src.angle_key(m, f));
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (local_angle_key(m, v, moved, s.seen) <= before + 1e-12) {
      new_position = moved;
      return true;
    }
    moved = x + 0.5 * (moved - x);
  }
  return false;
}

// vertex_move_from_table with v's faces and neighbour table built first.
template <class Source>
bool vertex_move(const SurfaceMesh& m, const Source& src, Index v, int rings, double noise_weight, bool keep_volume,
                 MoveScratch& s, Vec3& new_position, const RidgeLine* ridge = nullptr) {
  s.faces.clear();
  src.for_each_face(m, v, [&](Index f) { s.faces.push_back(f); });
  neighbour_table(m, v, s.faces, s.table, s.seen);
  return vertex_move_from_table(m, src, v, rings, noise_weight, keep_volume, s, new_position, ridge);
}

}  // namespace gamer::smooth_detail
