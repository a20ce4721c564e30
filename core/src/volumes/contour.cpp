// Marching tetrahedra on the Freudenthal split of the sample lattice, for scalar fields, masks and
// label images. See gamer/volumes/contour.h for the method and the guarantees.
#include "gamer/volumes/contour.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <string>

#include "gamer/error.h"

namespace gamer {
namespace {

// Cube corner c in 0..7: bit 0 = +x, bit 1 = +y, bit 2 = +z. Edge directions d in 1..7 use the same bits.
inline std::array<int, 3> bits(int c) { return {c & 1, (c >> 1) & 1, (c >> 2) & 1}; }

constexpr int kTetEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

struct Tables {
  int tet[6][4];          // corners of the 6 tetrahedra, each a chain 0 ⊂ v1 ⊂ v2 ⊂ 7
  int ntri[6][16];        // triangles for the mask of "high" tet vertices
  int tri[6][16][2][3];   // tet-edge indices (0..5) of each triangle, oriented high -> low
  Tables() {
    const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (int t = 0; t < 6; ++t) {
      tet[t][0] = 0;
      tet[t][1] = 1 << perms[t][0];
      tet[t][2] = tet[t][1] | (1 << perms[t][1]);
      tet[t][3] = 7;
    }
    auto edge_of = [](int a, int b) {
      if (a > b) std::swap(a, b);
      for (int e = 0; e < 6; ++e)
        if (kTetEdges[e][0] == a && kTetEdges[e][1] == b) return e;
      return -1;
    };
    for (int t = 0; t < 6; ++t) {
      for (int m = 0; m < 16; ++m) {
        ntri[t][m] = 0;
        std::vector<int> hi, lo;
        for (int v = 0; v < 4; ++v) ((m >> v) & 1 ? hi : lo).push_back(v);
        std::vector<std::array<int, 3>> tris;
        std::vector<std::array<int, 2>> sep;  // (high vertex, low vertex) separated by the triangle
        if (hi.size() == 1) {
          tris.push_back({edge_of(hi[0], lo[0]), edge_of(hi[0], lo[1]), edge_of(hi[0], lo[2])});
          sep.push_back({hi[0], lo[0]});
        } else if (hi.size() == 3) {
          tris.push_back({edge_of(lo[0], hi[0]), edge_of(lo[0], hi[1]), edge_of(lo[0], hi[2])});
          sep.push_back({hi[0], lo[0]});
        } else if (hi.size() == 2) {
          const int a = hi[0], b = hi[1], c = lo[0], d = lo[1];
          tris.push_back({edge_of(a, c), edge_of(a, d), edge_of(b, d)});
          tris.push_back({edge_of(a, c), edge_of(b, d), edge_of(b, c)});
          sep.push_back({a, c});
          sep.push_back({a, c});
        }
        for (std::size_t i = 0; i < tris.size(); ++i) {
          // Doubled lattice coordinates of the edge midpoints: the midpoint triangle is the zero set
          // of a linear function that is +1 on high and -1 on low vertices, so it separates them.
          std::array<std::array<long, 3>, 3> p;
          for (int k = 0; k < 3; ++k) {
            const auto& e = kTetEdges[tris[i][k]];
            const auto b0 = bits(tet[t][e[0]]), b1 = bits(tet[t][e[1]]);
            for (int q = 0; q < 3; ++q) p[k][q] = b0[q] + b1[q];
          }
          const auto bh = bits(tet[t][sep[i][0]]), bl = bits(tet[t][sep[i][1]]);
          long u[3], v[3], n[3], dir[3];
          for (int q = 0; q < 3; ++q) {
            u[q] = p[1][q] - p[0][q];
            v[q] = p[2][q] - p[0][q];
            dir[q] = bl[q] - bh[q];
          }
          n[0] = u[1] * v[2] - u[2] * v[1];
          n[1] = u[2] * v[0] - u[0] * v[2];
          n[2] = u[0] * v[1] - u[1] * v[0];
          if (n[0] * dir[0] + n[1] * dir[1] + n[2] * dir[2] < 0) std::swap(tris[i][1], tris[i][2]);
          for (int k = 0; k < 3; ++k) tri[t][m][i][k] = tris[i][k];
        }
        ntri[t][m] = int(tris.size());
      }
    }
  }
};
const Tables& tables() {
  static const Tables t;
  return t;
}

// Calls visit(X, Y, c) for every cube of the layer between padded slices s0 and s1 whose corner
// labels c (bit 0 of the corner: +X, bit 1: +Y, bit 2: in s1) are not all equal.
template <class L, class Visit>
void for_each_mixed_cube(const L* s0, const L* s1, int NX, int NY, Visit&& visit) {
  for (int Y = 0; Y + 1 < NY; ++Y)
    for (int X = 0; X + 1 < NX; ++X) {
      L c[8];
      for (int k = 0; k < 8; ++k) {
        const std::size_t p = std::size_t(Y + ((k >> 1) & 1)) * NX + X + (k & 1);
        c[k] = (k & 4) ? s1[p] : s0[p];
      }
      bool uniform = true;
      for (int k = 1; k < 8; ++k) uniform &= c[k] == c[0];
      if (!uniform) visit(X, Y, c);
    }
}

// How the corner labels lv of a tetrahedron meet: one label (no surface), two (hi and lo set, and
// m has bit v for each corner labelled hi: the table case) or more (a junction).
enum class TetLabels { one, two, junction };
template <class L>
TetLabels tet_labels(const L lv[4], L& hi, L& lo, int& m) {
  hi = std::max(std::max(lv[0], lv[1]), std::max(lv[2], lv[3]));
  lo = std::min(std::min(lv[0], lv[1]), std::min(lv[2], lv[3]));
  if (hi == lo) return TetLabels::one;
  m = 0;
  for (int v = 0; v < 4; ++v) {
    if (lv[v] != hi && lv[v] != lo) return TetLabels::junction;
    m |= (lv[v] == hi) << v;
  }
  return TetLabels::two;
}

// A tetrahedron with three or four labels, handled serially after the parallel sweep.
template <class L>
struct JunctionTet {
  int x, y, z, t;
  Index edge[6];
  L label[4];
};

// The sweep over the padded lattice (NX = nx+2, ...; padded sample (X,Y,Z) is real sample
// (X-1,Y-1,Z-1); the outer layer is label 0). Fill(Z, buf) writes the labels of padded slice Z;
// EdgePos(X,Y,Z,d) returns the vertex on the edge from padded sample (X,Y,Z) in direction d.
template <class L, class Fill, class EdgePos, class SamplePos>
void sweep(int NX, int NY, int NZ, const Fill& fill, const EdgePos& edge_pos, const SamplePos& sample_pos,
           SurfaceArrays& out, std::vector<std::array<int, 2>>* face_labels, std::size_t* inside,
           std::size_t* junctions) {
  const Tables& T = tables();
  const std::size_t plane = std::size_t(NX) * NY;
  std::vector<std::size_t> count_in(NZ, 0), count_out(NZ, 0), count_inside(NZ, 0), count_faces(NZ, 0);
  // Triangles of a cube layer with two-label tetrahedra only (junction tetrahedra are added later).
  auto layer_face_count = [&](const L* s0, const L* s1) {
    std::size_t nf = 0;
    for_each_mixed_cube(s0, s1, NX, NY, [&](int, int, const L* c) {
      for (int t = 0; t < 6; ++t) {
        const int* tv = T.tet[t];
        const L lv[4] = {c[tv[0]], c[tv[1]], c[tv[2]], c[tv[3]]};
        L hi, lo;
        int m;
        if (tet_labels(lv, hi, lo, m) == TetLabels::two) nf += T.ntri[t][m];
      }
    });
    return nf;
  };

  // Pass 1: count crossing edges that start in each slice (in-plane: dirs 1,2,3; upward: 4..7).
#pragma omp parallel
  {
    std::vector<L> s0(plane), s1(plane);
#pragma omp for schedule(dynamic, 4)
    for (int Z = 0; Z < NZ; ++Z) {
      fill(Z, s0.data());
      if (Z + 1 < NZ) fill(Z + 1, s1.data());
      std::size_t cin = 0, cout = 0, cins = 0;
      for (int Y = 0; Y < NY; ++Y) {
        const L* r0 = &s0[std::size_t(Y) * NX];
        const L* r0n = Y + 1 < NY ? r0 + NX : nullptr;
        const L* r1 = Z + 1 < NZ ? &s1[std::size_t(Y) * NX] : nullptr;
        const L* r1n = (r1 && r0n) ? r1 + NX : nullptr;
        for (int X = 0; X < NX; ++X) {
          const L a = r0[X];
          cins += a != 0;
          const bool xn = X + 1 < NX;
          if (xn) cin += a != r0[X + 1];
          if (r0n) cin += a != r0n[X];
          if (r0n && xn) cin += a != r0n[X + 1];
          if (r1) {
            cout += a != r1[X];
            if (xn) cout += a != r1[X + 1];
            if (r1n) cout += a != r1n[X];
            if (r1n && xn) cout += a != r1n[X + 1];
          }
        }
      }
      count_in[Z] = cin;
      count_out[Z] = cout;
      count_inside[Z] = cins;
      if (Z + 1 < NZ) count_faces[Z] = layer_face_count(s0.data(), s1.data());
    }
  }
  std::vector<std::size_t> base(NZ + 1, 0);
  for (int Z = 0; Z < NZ; ++Z) base[Z + 1] = base[Z] + count_in[Z] + count_out[Z];
  if (inside) *inside = std::accumulate(count_inside.begin(), count_inside.end(), std::size_t(0));
  const std::size_t nedge_vertices = base[NZ];
  if (nedge_vertices >= std::size_t(kInvalidIndex) - 1)
    throw MeshError("contour: the surface would have " + std::to_string(nedge_vertices) +
                    " vertices, more than 32-bit indices allow; use a coarser grid");
  out.vertices.resize(nedge_vertices);  // Eigen vectors are not initialised: every entry is written below

  // Triangles go straight to their final place: layer Z starts at face_base[Z].
  std::vector<std::size_t> face_base(NZ + 1, 0);
  for (int Z = 0; Z < NZ; ++Z) face_base[Z + 1] = face_base[Z] + count_faces[Z];
  out.faces.resize(face_base[NZ]);
  if (face_labels) face_labels->resize(face_base[NZ]);
  std::vector<std::vector<JunctionTet<L>>> layer_junctions(std::max(NZ - 1, 0));

  // Pass 2: per cube layer Z (samples in slices Z and Z+1): vertex ids, positions, triangles.
#pragma omp parallel
  {
    std::vector<L> s0(plane), s1(plane);
    std::vector<Index> in0(plane * 3), out0(plane * 4), in1(plane * 3);
    auto number_inplane = [&](const std::vector<L>& s, std::vector<Index>& ids, Index next, int Z,
                              bool write) {
      for (int Y = 0; Y < NY; ++Y)
        for (int X = 0; X < NX; ++X) {
          const std::size_t p = std::size_t(Y) * NX + X;
          const L a = s[p];
          for (int d = 1; d <= 3; ++d) {
            const int dx = d & 1, dy = (d >> 1) & 1;
            if (X + dx >= NX || Y + dy >= NY) continue;
            if (a != s[p + dx + std::size_t(dy) * NX]) {
              ids[p * 3 + (d - 1)] = next;
              if (write) out.vertices[next] = edge_pos(X, Y, Z, d);
              ++next;
            }
          }
        }
      return next;
    };
#pragma omp for schedule(dynamic, 2)
    for (int Z = 0; Z < NZ - 1; ++Z) {
      fill(Z, s0.data());
      fill(Z + 1, s1.data());
      Index next = Index(base[Z]);
      next = number_inplane(s0, in0, next, Z, true);
      for (int Y = 0; Y < NY; ++Y)
        for (int X = 0; X < NX; ++X) {
          const std::size_t p = std::size_t(Y) * NX + X;
          const L a = s0[p];
          for (int d = 4; d <= 7; ++d) {
            const int dx = d & 1, dy = (d >> 1) & 1;
            if (X + dx >= NX || Y + dy >= NY) continue;
            if (a != s1[p + dx + std::size_t(dy) * NX]) {
              out0[p * 4 + (d - 4)] = next;
              out.vertices[next] = edge_pos(X, Y, Z, d);
              ++next;
            }
          }
        }
      number_inplane(s1, in1, Index(base[Z + 1]), Z + 1, false);

      std::size_t next_face = face_base[Z];
      auto& junction = layer_junctions[Z];
      for_each_mixed_cube(s0.data(), s1.data(), NX, NY, [&](int X, int Y, const L* c) {
        auto edge_id = [&](int lo, int hi) -> Index {
          const int d = lo ^ hi;
          const std::size_t p = std::size_t(Y + ((lo >> 1) & 1)) * NX + X + (lo & 1);
          if (lo & 4) return in1[p * 3 + (d - 1)];
          if (d <= 3) return in0[p * 3 + (d - 1)];
          return out0[p * 4 + (d - 4)];
        };
        for (int t = 0; t < 6; ++t) {
          const int* tv = T.tet[t];
          const L lv[4] = {c[tv[0]], c[tv[1]], c[tv[2]], c[tv[3]]};
          L hi, lo;
          int m;
          const TetLabels kind = tet_labels(lv, hi, lo, m);
          if (kind == TetLabels::one) continue;
          if (kind == TetLabels::junction) {
            JunctionTet<L> j;
            j.x = X;
            j.y = Y;
            j.z = Z;
            j.t = t;
            for (int e = 0; e < 6; ++e) {
              const int a = kTetEdges[e][0], b = kTetEdges[e][1];
              j.edge[e] = lv[a] != lv[b] ? edge_id(tv[a], tv[b]) : kInvalidIndex;
            }
            for (int v = 0; v < 4; ++v) j.label[v] = lv[v];
            junction.push_back(j);
            continue;
          }
          for (int i = 0; i < T.ntri[t][m]; ++i) {
            Triangle f;
            for (int k = 0; k < 3; ++k) {
              const auto& e = kTetEdges[T.tri[t][m][i][k]];
              f[k] = edge_id(tv[e[0]], tv[e[1]]);
            }
            if (face_labels) (*face_labels)[next_face] = {int(hi), int(lo)};
            out.faces[next_face++] = f;
          }
        }
      });
    }
  }


  // Junction tetrahedra (three or four labels): cone every face curve to the tetrahedron's centroid;
  // faces with three labels get a centroid vertex shared with the neighbouring tetrahedron.
  std::size_t njunction = 0;
  std::map<std::array<std::uint64_t, 3>, Index> face_centre;
  using P12 = std::array<long long, 3>;  // 12 x padded lattice coordinates
  for (const auto& layer : layer_junctions) {
    njunction += layer.size();
    for (const auto& j : layer) {
      std::array<std::array<int, 3>, 4> P;
      std::array<std::uint64_t, 4> key;
      for (int v = 0; v < 4; ++v) {
        const auto b = bits(T.tet[j.t][v]);
        P[v] = {j.x + b[0], j.y + b[1], j.z + b[2]};
        key[v] = (std::uint64_t(P[v][2]) * NY + P[v][1]) * NX + P[v][0];
      }
      auto edge_index = [](int a, int b) {
        if (a > b) std::swap(a, b);
        for (int e = 0; e < 6; ++e)
          if (kTetEdges[e][0] == a && kTetEdges[e][1] == b) return e;
        return -1;
      };
      auto mid12 = [&](int a, int b) {
        return P12{6LL * (P[a][0] + P[b][0]), 6LL * (P[a][1] + P[b][1]), 6LL * (P[a][2] + P[b][2])};
      };
      const Index centre = Index(out.vertices.size());
      Vec3 cpos = Vec3::Zero();
      P12 c12{0, 0, 0};
      for (int v = 0; v < 4; ++v) {
        cpos += sample_pos(P[v][0], P[v][1], P[v][2]) / 4.0;
        for (int q = 0; q < 3; ++q) c12[q] += 3LL * P[v][q];
      }
      out.vertices.push_back(cpos);
      auto emit = [&](Index a, const P12& pa, Index b, const P12& pb, int u, int w) {
        // Triangle (a, b, centre) separating tet vertices u and w.
        const int hi = j.label[u] > j.label[w] ? u : w;
        const int lo = hi == u ? w : u;
        long long e1[3], e2[3], n[3], d[3];
        for (int q = 0; q < 3; ++q) {
          e1[q] = pb[q] - pa[q];
          e2[q] = c12[q] - pa[q];
          d[q] = 12LL * (P[lo][q] - P[hi][q]);
        }
        n[0] = e1[1] * e2[2] - e1[2] * e2[1];
        n[1] = e1[2] * e2[0] - e1[0] * e2[2];
        n[2] = e1[0] * e2[1] - e1[1] * e2[0];
        Triangle f{a, b, centre};
        if (n[0] * d[0] + n[1] * d[1] + n[2] * d[2] < 0) std::swap(f[1], f[2]);
        out.faces.push_back(f);
        if (face_labels) face_labels->push_back({int(j.label[hi]), int(j.label[lo])});
      };
      for (int omit = 0; omit < 4; ++omit) {
        int fv[3], n = 0;
        for (int v = 0; v < 4; ++v)
          if (v != omit) fv[n++] = v;
        const L a = j.label[fv[0]], b = j.label[fv[1]], c = j.label[fv[2]];
        if (a == b && b == c) continue;
        if (a != b && b != c && a != c) {
          std::array<std::uint64_t, 3> k{key[fv[0]], key[fv[1]], key[fv[2]]};
          std::sort(k.begin(), k.end());
          auto it = face_centre.find(k);
          Index fc;
          if (it == face_centre.end()) {
            fc = Index(out.vertices.size());
            out.vertices.push_back((sample_pos(P[fv[0]][0], P[fv[0]][1], P[fv[0]][2]) +
                                    sample_pos(P[fv[1]][0], P[fv[1]][1], P[fv[1]][2]) +
                                    sample_pos(P[fv[2]][0], P[fv[2]][1], P[fv[2]][2])) /
                                   3.0);
            face_centre.emplace(k, fc);
          } else {
            fc = it->second;
          }
          P12 f12{0, 0, 0};
          for (int v = 0; v < 3; ++v)
            for (int q = 0; q < 3; ++q) f12[q] += 4LL * P[fv[v]][q];
          for (int e = 0; e < 3; ++e) {
            const int u = fv[e], w = fv[(e + 1) % 3];
            emit(j.edge[edge_index(u, w)], mid12(u, w), fc, f12, u, w);
          }
        } else {
          // Two labels on the face: one vertex differs from the other two; one straight segment.
          const int odd = (a == b) ? fv[2] : (a == c) ? fv[1] : fv[0];
          int other[2], m = 0;
          for (int v = 0; v < 3; ++v)
            if (fv[v] != odd) other[m++] = fv[v];
          emit(j.edge[edge_index(odd, other[0])], mid12(odd, other[0]), j.edge[edge_index(odd, other[1])],
               mid12(odd, other[1]), odd, other[0]);
        }
      }
    }
  }
  if (out.vertices.size() >= std::size_t(kInvalidIndex) - 1)
    throw MeshError("contour: too many vertices for 32-bit indices; use a coarser grid");
  if (junctions) *junctions = njunction;
}

template <class T>
void check_grid(const Grid3<T>& g, const char* what) {
  for (int a = 0; a < 3; ++a) {
    if (g.dims[a] < 1)
      throw MeshError(std::string(what) + ": grid size " + std::to_string(g.dims[a]) + " along axis " +
                      std::to_string(a) + " (must be >= 1)");
    if (!(g.spacing[a] > 0) || !std::isfinite(g.spacing[a]))
      throw MeshError(std::string(what) + ": grid spacing along axis " + std::to_string(a) +
                      " must be positive and finite");
  }
  if (g.values.size() != g.size())
    throw MeshError(std::string(what) + ": grid has " + std::to_string(g.values.size()) +
                    " values, expected nx*ny*nz = " + std::to_string(g.size()));
}

template <class G>
auto make_sample_pos(const G& g) {
  return [&g](int X, int Y, int Z) { return g.position(X - 1, Y - 1, Z - 1); };
}

template <class T, class Classify>
auto make_fill(const Grid3<T>& g, Classify classify) {
  const int NX = g.dims[0] + 2, NY = g.dims[1] + 2, NZ = g.dims[2] + 2;
  return [&g, classify, NX, NY, NZ](int Z, std::uint8_t* buf) {
    if (Z == 0 || Z == NZ - 1) {
      std::fill(buf, buf + std::size_t(NX) * NY, std::uint8_t(0));
      return;
    }
    for (int Y = 0; Y < NY; ++Y) {
      std::uint8_t* row = buf + std::size_t(Y) * NX;
      if (Y == 0 || Y == NY - 1) {
        std::fill(row, row + NX, std::uint8_t(0));
        continue;
      }
      const T* src = &g.values[g.index(0, Y - 1, Z - 1)];
      row[0] = 0;
      row[NX - 1] = 0;
      for (int X = 1; X < NX - 1; ++X) row[X] = classify(src[X - 1]);
    }
  };
}

inline Vec3 lattice_dir(int d) { return Vec3(d & 1, (d >> 1) & 1, (d >> 2) & 1); }

}  // namespace

SurfaceArrays contour_grid(const ScalarGrid& grid, const ContourOptions& options, ContourStats* stats) {
  check_grid(grid, "contour_grid");
  if (!std::isfinite(options.isovalue)) throw InvalidArgument("contour_grid: isovalue must be finite, got " + std::to_string(options.isovalue));
  if (!(options.edge_margin >= 0 && options.edge_margin < 0.5))
    throw InvalidArgument("contour_grid: edge_margin must be in [0, 0.5), got " + std::to_string(options.edge_margin));
  const double margin = std::max(1e-3, options.edge_margin);
  const float iso = float(options.isovalue);
  const bool above = options.inside_above;
  auto classify = [iso, above](float v) -> std::uint8_t { return above ? v >= iso : v <= iso; };
  const int NX = grid.dims[0] + 2, NY = grid.dims[1] + 2, NZ = grid.dims[2] + 2;
  auto sample_pos = make_sample_pos(grid);
  auto edge_pos = [&](int X, int Y, int Z, int d) -> Vec3 {
    const int X1 = X + (d & 1), Y1 = Y + ((d >> 1) & 1), Z1 = Z + ((d >> 2) & 1);
    const Vec3 p0 = sample_pos(X, Y, Z), p1 = sample_pos(X1, Y1, Z1);
    auto interior = [&](int a, int b, int c) {
      return a >= 1 && b >= 1 && c >= 1 && a <= NX - 2 && b <= NY - 2 && c <= NZ - 2;
    };
    double t = 0.5;
    if (interior(X, Y, Z) && interior(X1, Y1, Z1)) {
      const double v0 = grid.values[grid.index(X - 1, Y - 1, Z - 1)];
      const double v1 = grid.values[grid.index(X1 - 1, Y1 - 1, Z1 - 1)];
      t = (options.isovalue - v0) / (v1 - v0);
      if (!std::isfinite(t)) t = 0.5;
      t = std::clamp(t, margin, 1.0 - margin);
    }
    return p0 + t * (p1 - p0);
  };
  SurfaceArrays out;
  std::size_t inside = 0;
  sweep<std::uint8_t>(NX, NY, NZ, make_fill(grid, classify), edge_pos, sample_pos, out, nullptr, &inside,
                      nullptr);
  if (stats) {
    stats->dims = grid.dims;
    stats->inside_samples = inside;
    stats->vertices = out.vertices.size();
    stats->faces = out.faces.size();
    face_components(out, &stats->components);
  }
  return out;
}

SurfaceArrays contour_mask(const Grid3<std::uint8_t>& mask, ContourStats* stats) {
  check_grid(mask, "contour_mask");
  const int NX = mask.dims[0] + 2, NY = mask.dims[1] + 2, NZ = mask.dims[2] + 2;
  auto sample_pos = make_sample_pos(mask);
  auto edge_pos = [&](int X, int Y, int Z, int d) -> Vec3 {
    return sample_pos(X, Y, Z) + 0.5 * Vec3(lattice_dir(d).cwiseProduct(mask.spacing));
  };
  SurfaceArrays out;
  std::size_t inside = 0;
  sweep<std::uint8_t>(NX, NY, NZ, make_fill(mask, [](std::uint8_t v) -> std::uint8_t { return v != 0; }),
                      edge_pos, sample_pos, out, nullptr, &inside, nullptr);
  if (stats) {
    stats->dims = mask.dims;
    stats->inside_samples = inside;
    stats->vertices = out.vertices.size();
    stats->faces = out.faces.size();
    face_components(out, &stats->components);
  }
  return out;
}

LabelSurface contour_labels(const LabelGrid& labels, LabelContourStats* stats) {
  check_grid(labels, "contour_labels");
  const int NX = labels.dims[0] + 2, NY = labels.dims[1] + 2, NZ = labels.dims[2] + 2;
  auto sample_pos = make_sample_pos(labels);
  auto edge_pos = [&](int X, int Y, int Z, int d) -> Vec3 {
    return sample_pos(X, Y, Z) + 0.5 * Vec3(lattice_dir(d).cwiseProduct(labels.spacing));
  };
  auto fill = [&](int Z, std::int32_t* buf) {
    if (Z == 0 || Z == NZ - 1) {
      std::fill(buf, buf + std::size_t(NX) * NY, 0);
      return;
    }
    for (int Y = 0; Y < NY; ++Y) {
      std::int32_t* row = buf + std::size_t(Y) * NX;
      if (Y == 0 || Y == NY - 1) {
        std::fill(row, row + NX, 0);
        continue;
      }
      const std::int32_t* src = &labels.values[labels.index(0, Y - 1, Z - 1)];
      row[0] = 0;
      row[NX - 1] = 0;
      std::copy(src, src + (NX - 2), row + 1);
    }
  };
  LabelSurface out;
  std::size_t junctions = 0;
  sweep<std::int32_t>(NX, NY, NZ, fill, edge_pos, sample_pos, out.surface, &out.face_labels, nullptr,
                      &junctions);
  std::vector<std::int32_t> found(labels.values.begin(), labels.values.end());
  std::sort(found.begin(), found.end());
  found.erase(std::unique(found.begin(), found.end()), found.end());
  for (auto l : found)
    if (l != 0) out.labels.push_back(l);
  if (stats) {
    stats->dims = labels.dims;
    stats->vertices = out.surface.vertices.size();
    stats->faces = out.surface.faces.size();
    stats->junction_tets = junctions;
  }
  return out;
}

SurfaceArrays label_surface(const LabelSurface& all, int label) {
  SurfaceArrays out;
  std::vector<Index> remap(all.surface.vertices.size(), kInvalidIndex);
  for (std::size_t f = 0; f < all.surface.faces.size(); ++f) {
    const auto& pr = all.face_labels[f];
    if (pr[0] != label && pr[1] != label) continue;
    Triangle t = all.surface.faces[f];
    if (pr[1] == label) std::swap(t[1], t[2]);
    for (auto& v : t) {
      if (remap[v] == kInvalidIndex) {
        remap[v] = Index(out.vertices.size());
        out.vertices.push_back(all.surface.vertices[v]);
      }
      v = remap[v];
    }
    out.faces.push_back(t);
    out.markers.push_back(pr[0] == label ? pr[1] : pr[0]);
  }
  return out;
}

double signed_volume(const SurfaceArrays& s) {
  double v = 0;
  for (const auto& f : s.faces)
    v += s.vertices[f[0]].dot(s.vertices[f[1]].cross(s.vertices[f[2]]));
  return v / 6.0;
}

std::vector<int> face_components(const SurfaceArrays& s, int* count) {
  std::vector<Index> parent(s.vertices.size());
  std::iota(parent.begin(), parent.end(), Index(0));
  auto find = [&](Index a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (const auto& f : s.faces) {
    Index a = find(f[0]);
    for (int k = 1; k < 3; ++k) {
      Index b = find(f[k]);
      if (a != b) {
        if (b < a) std::swap(a, b);
        parent[b] = a;
      }
    }
  }
  std::vector<int> comp_of_root(s.vertices.size(), -1);
  std::vector<int> comp(s.faces.size());
  int n = 0;
  for (std::size_t f = 0; f < s.faces.size(); ++f) {
    const Index r = find(s.faces[f][0]);
    if (comp_of_root[r] < 0) comp_of_root[r] = n++;
    comp[f] = comp_of_root[r];
  }
  if (count) *count = n;
  return comp;
}

}  // namespace gamer
