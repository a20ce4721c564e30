#pragma once
// A colored abstract simplicial complex (CASC; Lee, Moody, Amaro, McCammon, Holst, ACM TOMS 45, 2019):
// every simplex of every level k = 0..Dim is a node with its own data ("color"), linked down to its
// k+1 facets and up to its cofaces. Surface meshes (Dim 2) and tetrahedral meshes (Dim 3) are the
// same template with one API.
//
// Storage is flat and index based (no allocation per simplex, no map per node):
//   * a k-simplex (k >= 1) stores its k+1 vertex names. Intermediate levels keep them sorted; the top
//     level keeps the order it was given, which is the simplex's orientation (counter-clockwise seen
//     from outside for faces, positive volume for tetrahedra).
//   * it stores the handles of its k+1 facets (facet i is the one opposite vertex i of its stored
//     order; for edges the facets are the vertices themselves).
//   * the cofaces of a simplex form a singly linked list threaded through the cofaces: a "slot"
//     c*(k+2)+i names facet i of coface c, first_up[s] is the first slot of s's list and
//     next_up[c][i] the next one. Insertion is O(1), removal walks one short list.
// Handles are indices and are stable: a handle stays valid until its simplex is removed; freed slots
// are reused by later insertions. Vertex names are vertex handles.
//
// Nothing here prints or exits; invalid input throws gamer::MeshError naming the simplex.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "gamer/error.h"
#include "gamer/mesh/large_vector.h"
#include "gamer/types.h"

namespace gamer {

// Handle of a simplex of level K. Default-constructed handles are invalid.
template <int K>
struct SimplexId {
  Index index = kInvalidIndex;
  constexpr SimplexId() = default;
  constexpr explicit SimplexId(Index i) : index(i) {}
  constexpr bool valid() const { return index != kInvalidIndex; }
  friend constexpr bool operator==(SimplexId a, SimplexId b) { return a.index == b.index; }
  friend constexpr bool operator!=(SimplexId a, SimplexId b) { return a.index != b.index; }
  friend constexpr bool operator<(SimplexId a, SimplexId b) { return a.index < b.index; }
};
using VertexId = SimplexId<0>;
using EdgeId = SimplexId<1>;
using FaceId = SimplexId<2>;
using CellId = SimplexId<3>;

struct NoData {};

// A set of simplices given per level, as handle indices (result of star, closure, link).
template <int Dim>
struct SimplexSet {
  std::array<std::vector<Index>, Dim + 1> level;
  std::size_t size() const {
    std::size_t n = 0;
    for (const auto& l : level) n += l.size();
    return n;
  }
};

// What bulk construction did besides building: what it dropped.
struct BuildReport {
  std::size_t duplicate_simplices_dropped = 0;  // top simplices with the same vertex set as an earlier one
  std::vector<Index> duplicate_of;              // for each dropped input simplex: index of the kept one
  std::vector<Index> dropped_inputs;            // input indices of the dropped simplices
};

// Result of the consistent-orientation search over the top simplices.
struct OrientationReport {
  std::size_t components = 0;         // connected through manifold facets
  bool orientable = true;             // every component admits a consistent orientation
  bool pseudo_manifold = true;        // no facet has more than two cofaces
  std::size_t inconsistent_facets = 0;  // manifold facets whose two cofaces disagree (before fixing)
  std::size_t flipped = 0;            // top simplices flipped (fix mode only)
};

// Colors supplies the data type of every level: Colors::template Data<K> and Colors::Global.
template <int Dim, class Colors>
class SimplicialComplex {
  static_assert(Dim >= 1 && Dim <= 3, "levels 1 to 3 are supported");

 public:
  static constexpr int dimension = Dim;
  template <int K>
  using Data = typename Colors::template Data<K>;
  using Global = typename Colors::Global;
  template <int K>
  using Names = std::array<Index, K + 1>;
  using TopId = SimplexId<Dim>;

  // ---------------------------------------------------------------- sizes and iteration
  template <int K>
  std::size_t size() const { return store<K>().count; }
  // Number of slots (live or free) of level K: handles are < capacity<K>().
  template <int K>
  std::size_t capacity() const { return store<K>().slots(); }
  template <int K>
  bool alive(SimplexId<K> s) const { return s.index < capacity<K>() && store<K>().alive(s.index); }

  // Calls f(SimplexId<K>) for every live K-simplex in handle order.
  template <int K, class F>
  void for_each(F&& f) const {
    const auto& st = store<K>();
    for (Index i = 0; i < st.slots(); ++i)
      if (st.alive(i)) f(SimplexId<K>(i));
  }
  template <int K>
  std::vector<SimplexId<K>> simplices() const {
    std::vector<SimplexId<K>> out;
    out.reserve(size<K>());
    for_each<K>([&](SimplexId<K> s) { out.push_back(s); });
    return out;
  }

  // ---------------------------------------------------------------- data ("colors")
  template <int K>
  Data<K>& data(SimplexId<K> s) { return std::get<K>(data_)[s.index]; }
  template <int K>
  const Data<K>& data(SimplexId<K> s) const { return std::get<K>(data_)[s.index]; }
  Global& global() { return global_; }
  const Global& global() const { return global_; }

  // ---------------------------------------------------------------- construction
  VertexId add_vertex(const Data<0>& d = Data<0>()) {
    Index i = allocate<0>();
    std::get<0>(data_)[i] = d;
    return VertexId(i);
  }
  // Room for n vertex slots, so that adding vertices one by one up to n moves no storage (each
  // growth of a large level copies it into fresh pages).
  void reserve_vertices(std::size_t n) {
    auto& st = store<0>();
    st.live.reserve(n);
    st.first_up.reserve(n);
    std::get<0>(data_).reserve(n);
  }

  // Inserts the K-simplex with these vertex names and its whole closure; returns its handle (the
  // existing one when it is already there). At the top level the given order is the orientation.
  template <int K>
  SimplexId<K> insert(const Names<K>& names, const Data<K>& d = Data<K>()) {
    static_assert(K >= 1 && K <= Dim);
    for (int i = 0; i <= K; ++i) {
      if (!alive(VertexId(names[i])))
        throw MeshError("insert: vertex " + std::to_string(names[i]) + " does not exist");
      for (int j = 0; j < i; ++j)
        if (names[i] == names[j])
          throw MeshError("insert: vertex " + std::to_string(names[i]) + " is repeated in a simplex");
    }
    if (SimplexId<K> found = find<K>(names); found.valid()) return found;
    std::array<Index, K + 1> facets;
    for (int i = 0; i <= K; ++i) facets[i] = insert_facet<K>(names, i);
    Index s = allocate<K>();
    auto& st = store<K>();
    st.verts[s] = (K == Dim) ? names : sorted(names);
    // Facets follow the stored vertex order: facet i is opposite stored vertex i.
    if (K < Dim) facets = facets_in_stored_order<K>(names, st.verts[s], facets);
    if constexpr (K >= 2) st.facets[s] = facets;
    for (int i = 0; i <= K; ++i) link_up<K>(s, i, facets[i]);
    std::get<K>(data_)[s] = d;
    return SimplexId<K>(s);
  }

  // Removes the simplex and its star (every simplex that contains it). Its closure stays.
  template <int K>
  void remove(SimplexId<K> s) {
    require_alive(s, "remove");
    if constexpr (K < Dim) {
      // Remove cofaces first; each removal unlinks itself from our list.
      while (store<K>().first_up[s.index] != kInvalidIndex)
        remove<K + 1>(SimplexId<K + 1>(store<K>().first_up[s.index] / (K + 2)));
    }
    if constexpr (K >= 1) {
      for (int i = 0; i <= K; ++i) unlink_up<K>(s.index, i, facet_index<K>(s.index, i));
    }
    release<K>(s.index);
  }

  // Builds the complex from a top-simplex list in linear time. Vertex data must already be there
  // (add_vertex). Indices out of range or repeated within a simplex throw, naming the simplex.
  // Simplices with the same vertex set as an earlier one are dropped and reported.
  template <class TopData>
  BuildReport build(const std::vector<Names<Dim>>& tops, const std::vector<TopData>& top_data);

  // ---------------------------------------------------------------- lookup and traversal
  // Handle of the K-simplex with these vertex names (any order), or an invalid handle.
  template <int K>
  SimplexId<K> find(const Names<K>& names) const;

  // Vertex names as stored (top level: oriented order; lower levels: ascending).
  template <int K>
  const Names<K>& vertices(SimplexId<K> s) const { return store<K>().verts[s.index]; }
  // Facet i (opposite stored vertex i).
  template <int K>
  SimplexId<K - 1> down(SimplexId<K> s, int i) const { return SimplexId<K - 1>(facet_index<K>(s.index, i)); }
  template <int K>
  std::array<SimplexId<K - 1>, K + 1> down(SimplexId<K> s) const {
    std::array<SimplexId<K - 1>, K + 1> out;
    for (int i = 0; i <= K; ++i) out[i] = down(s, i);
    return out;
  }
  // Calls f(SimplexId<K+1>) for each coface.
  template <int K, class F>
  void for_each_up(SimplexId<K> s, F&& f) const {
    static_assert(K < Dim);
    for (Index slot = store<K>().first_up[s.index]; slot != kInvalidIndex;) {
      Index c = slot / (K + 2);
      int i = static_cast<int>(slot % (K + 2));
      f(SimplexId<K + 1>(c));
      slot = store<K + 1>().next_up[c][i];
    }
  }
  template <int K>
  std::vector<SimplexId<K + 1>> up(SimplexId<K> s) const {
    std::vector<SimplexId<K + 1>> out;
    for_each_up(s, [&](SimplexId<K + 1> c) { out.push_back(c); });
    return out;
  }
  template <int K>
  std::size_t up_count(SimplexId<K> s) const {
    std::size_t n = 0;
    for_each_up(s, [&](SimplexId<K + 1>) { ++n; });
    return n;
  }
  // Vertices that share an edge with v.
  std::vector<VertexId> neighbours(VertexId v) const {
    std::vector<VertexId> out;
    for_each_up(v, [&](EdgeId e) { out.push_back(other_vertex(e, v)); });
    return out;
  }
  VertexId other_vertex(EdgeId e, VertexId v) const {
    const auto& n = vertices(e);
    return VertexId(n[0] == v.index ? n[1] : n[0]);
  }
  // Top simplices that share a facet with t.
  std::vector<TopId> adjacent(TopId t) const {
    std::vector<TopId> out;
    for (int i = 0; i <= Dim; ++i)
      for_each_up(down(t, i), [&](TopId c) {
        if (c != t) out.push_back(c);
      });
    return out;
  }
  // Vertices at edge distance 1..k from v (v itself excluded), nearest first.
  // marks: optional scratch reused across calls (sized on first use), so repeated queries on a big
  // mesh cost only the size of the ring.
  struct VisitMarks {
    std::vector<Index> stamp;
    Index current = 0;
  };
  std::vector<VertexId> k_ring(VertexId v, int k, VisitMarks* marks = nullptr) const;

  // Star: every simplex containing s (s included). Closure: every face of s (s included).
  // Link: the simplices of the closure of the star that share no vertex with s.
  template <int K>
  SimplexSet<Dim> star(SimplexId<K> s) const;
  template <int K>
  SimplexSet<Dim> closure(SimplexId<K> s) const;
  template <int K>
  SimplexSet<Dim> link(SimplexId<K> s) const;

  // ---------------------------------------------------------------- topology
  std::vector<SimplexId<Dim - 1>> boundary_facets() const {  // exactly one coface
    std::vector<SimplexId<Dim - 1>> out;
    for_each<Dim - 1>([&](SimplexId<Dim - 1> f) {
      if (up_count(f) == 1) out.push_back(f);
    });
    return out;
  }
  std::vector<SimplexId<Dim - 1>> nonmanifold_facets() const {  // three or more cofaces
    std::vector<SimplexId<Dim - 1>> out;
    for_each<Dim - 1>([&](SimplexId<Dim - 1> f) {
      if (up_count(f) > 2) out.push_back(f);
    });
    return out;
  }
  // Vertices whose star is not connected through facets containing them (bow-ties, pinches).
  std::vector<VertexId> nonmanifold_vertices() const;
  std::vector<VertexId> isolated_vertices() const {  // in no edge
    std::vector<VertexId> out;
    for_each<0>([&](VertexId v) {
      if (store<0>().first_up[v.index] == kInvalidIndex) out.push_back(v);
    });
    return out;
  }
  // Connected components of the top simplices (connected when they share a vertex). Returns the
  // number of components; component_of[t.index] is filled for every live top simplex (others get
  // kInvalidIndex). Components are numbered in order of their first top simplex.
  std::size_t components(std::vector<Index>* component_of = nullptr) const;

  // Orientation of the top simplices, by breadth-first search across manifold facets (two
  // cofaces). orientation() only reports; orient() also flips simplices so that every orientable
  // component is consistent, the first simplex of each component keeping its orientation.
  OrientationReport orientation() const { return orientation_search(nullptr); }
  OrientationReport orient() {
    std::vector<TopId> to_flip;
    OrientationReport r = orientation_search(&to_flip);
    for (TopId t : to_flip) flip(t);
    r.flipped = to_flip.size();
    return r;
  }

  // Reverses the orientation of a top simplex.
  void flip(TopId t) {
    require_alive(t, "flip");
    // Facets follow the stored order, so the two facet slots swap too; relinking them keeps the
    // coface lists consistent with the new slot numbers.
    const Index s = t.index;
    unlink_up<Dim>(s, Dim - 1, facet_index<Dim>(s, Dim - 1));
    unlink_up<Dim>(s, Dim, facet_index<Dim>(s, Dim));
    auto& st = store<Dim>();
    std::swap(st.verts[s][Dim - 1], st.verts[s][Dim]);
    if constexpr (Dim >= 2) std::swap(st.facets[s][Dim - 1], st.facets[s][Dim]);
    link_up<Dim>(s, Dim - 1, facet_index<Dim>(s, Dim - 1));
    link_up<Dim>(s, Dim, facet_index<Dim>(s, Dim));
  }
  // +1 when the stored order of t is an even permutation of its sorted names, else -1.
  int parity(TopId t) const { return permutation_parity(vertices(t)); }

  // Sum over levels of (-1)^k times the number of k-simplices.
  long long euler_characteristic() const {
    long long chi = 0;
    chi += static_cast<long long>(size<0>());
    chi -= static_cast<long long>(size<1>());
    if constexpr (Dim >= 2) chi += static_cast<long long>(size<2>());
    if constexpr (Dim >= 3) chi -= static_cast<long long>(size<3>());
    return chi;
  }

  // Checks every invariant of the storage; throws MeshError describing the first violation.
  void validate() const;

  // Clears everything (data included).
  void clear() { *this = SimplicialComplex(); }

 private:
  // ---------------------------------------------------------------- storage
  template <int K>
  struct Store {
    LargeVector<Names<K>> verts;                 // K >= 1
    LargeVector<Names<K>> facets;                // K >= 2 (edges use verts)
    LargeVector<Names<K>> next_up;               // K >= 1: next coface slot of facet i
    LargeVector<Index> first_up;                 // K < Dim: first coface slot, kInvalidIndex if none
    LargeVector<std::uint8_t> live;              // K == 0 only; other levels mark dead by verts[0]
    std::vector<Index> free_list;
    std::size_t count = 0;

    Index slots() const { return static_cast<Index>(K == 0 ? live.size() : verts.size()); }
    bool alive(Index i) const {
      if constexpr (K == 0) return live[i] != 0;
      else return verts[i][0] != kInvalidIndex;
    }
  };
  template <std::size_t... I>
  static auto make_stores(std::index_sequence<I...>) -> std::tuple<Store<static_cast<int>(I)>...>;
  template <std::size_t... I>
  static auto make_data(std::index_sequence<I...>)
      -> std::tuple<LargeVector<Data<static_cast<int>(I)>>...>;
  using Stores = decltype(make_stores(std::make_index_sequence<Dim + 1>()));
  using DataVectors = decltype(make_data(std::make_index_sequence<Dim + 1>()));

  Stores stores_;
  DataVectors data_;
  Global global_{};

  template <int K>
  Store<K>& store() { return std::get<K>(stores_); }
  template <int K>
  const Store<K>& store() const { return std::get<K>(stores_); }

  template <int K>
  Index facet_index(Index s, int i) const {
    if constexpr (K == 1) return store<1>().verts[s][1 - i];  // the vertex opposite vertex i
    else return store<K>().facets[s][i];
  }

  template <int K>
  void require_alive(SimplexId<K> s, const char* what) const {
    if (!alive(s))
      throw MeshError(std::string(what) + ": level-" + std::to_string(K) + " simplex " +
                      std::to_string(s.index) + " does not exist");
  }

  template <int K>
  Index allocate();
  template <int K>
  void release(Index s);
  template <int K>
  void resize_level(std::size_t n);

  template <int K>
  void link_up(Index s, int i, Index facet) {
    auto& fs = store<K - 1>();
    store<K>().next_up[s][i] = fs.first_up[facet];
    fs.first_up[facet] = s * (K + 1) + static_cast<Index>(i);
  }
  template <int K>
  void unlink_up(Index s, int i, Index facet);

  template <int K>
  Index insert_facet(const Names<K>& names, int i) {
    Names<K - 1> f;
    for (int j = 0, n = 0; j <= K; ++j)
      if (j != i) f[n++] = names[j];
    if constexpr (K == 1) return f[0];
    else return insert<K - 1>(f).index;
  }
  template <int K>
  static Names<K> facets_in_stored_order(const Names<K>& given, const Names<K>& stored,
                                         const Names<K>& facets_by_given) {
    Names<K> out;
    for (int i = 0; i <= K; ++i) {
      int j = static_cast<int>(std::find(given.begin(), given.end(), stored[i]) - given.begin());
      out[i] = facets_by_given[j];
    }
    return out;
  }

  template <std::size_t N>
  static std::array<Index, N> sorted(std::array<Index, N> a) {
    std::sort(a.begin(), a.end());
    return a;
  }
  template <std::size_t N>
  static int permutation_parity(std::array<Index, N> a) {
    int parity = 1;
    for (std::size_t i = 0; i < N; ++i)
      for (std::size_t j = i + 1; j < N; ++j)
        if (a[j] < a[i]) parity = -parity;
    return parity;
  }

  OrientationReport orientation_search(std::vector<TopId>* to_flip) const;
  // Sign of the orientation that top simplex t induces on its facet i (before any flip).
  int induced_sign(Index t, int i) const {
    const auto& n = store<Dim>().verts[t];
    Names<Dim - 1> f;
    for (int j = 0, m = 0; j <= Dim; ++j)
      if (j != i) f[m++] = n[j];
    return ((i % 2) ? -1 : 1) * permutation_parity(f);
  }
  template <int K>
  void validate_level() const;
  template <int K>
  void build_facets_of_level();
};

}  // namespace gamer

#include "gamer/mesh/simplicial_complex_impl.h"
