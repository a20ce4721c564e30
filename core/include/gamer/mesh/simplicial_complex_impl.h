#pragma once
// Out-of-line members of SimplicialComplex (included at the end of simplicial_complex.h).
#include <deque>

namespace gamer {
namespace casc_detail {

// Equality of vertex-name arrays, written out: std::array's operator== calls memcmp, a library call
// per comparison, which was 28 % of building a complex of 548k tetrahedra.
template <std::size_t N>
bool names_equal(const std::array<Index, N>& a, const std::array<Index, N>& b) {
  for (std::size_t i = 0; i < N; ++i)
    if (a[i] != b[i]) return false;
  return true;
}

// Groups equal keys (sorted index arrays) in linear time: a counting sort on the smallest vertex,
// then a small sort inside each bucket. Returns the group of every key; groups are numbered in
// bucket order, and the first member of a group is its smallest key index. Defined for N = 2, 3, 4
// in core/src/mesh/group_equal_keys.cpp (the buckets are sorted in parallel).
template <std::size_t N>
std::vector<Index> group_equal_keys(const std::vector<std::array<Index, N>>& keys, std::size_t n_vertices,
                                    std::vector<Index>* first_member);
extern template std::vector<Index> group_equal_keys<2>(const std::vector<std::array<Index, 2>>&, std::size_t,
                                                       std::vector<Index>*);
extern template std::vector<Index> group_equal_keys<3>(const std::vector<std::array<Index, 3>>&, std::size_t,
                                                       std::vector<Index>*);
extern template std::vector<Index> group_equal_keys<4>(const std::vector<std::array<Index, 4>>&, std::size_t,
                                                       std::vector<Index>*);

template <std::size_t N>
std::string names_to_string(const std::array<Index, N>& a) {
  std::string s = "(";
  for (std::size_t i = 0; i < N; ++i) s += (i ? ", " : "") + std::to_string(a[i]);
  return s + ")";
}

}  // namespace casc_detail

// ------------------------------------------------------------------ slot management
template <int Dim, class Colors>
template <int K>
void SimplicialComplex<Dim, Colors>::resize_level(std::size_t n) {
  auto& st = store<K>();
  if constexpr (K == 0) st.live.resize(n, 0);
  if constexpr (K >= 1) {
    Names<K> dead;
    dead.fill(kInvalidIndex);
    st.verts.resize(n, dead);
    st.next_up.resize(n, dead);
  }
  if constexpr (K >= 2) st.facets.resize(n);
  if constexpr (K < Dim) st.first_up.resize(n, kInvalidIndex);
  std::get<K>(data_).resize(n);
}

template <int Dim, class Colors>
template <int K>
Index SimplicialComplex<Dim, Colors>::allocate() {
  auto& st = store<K>();
  Index s;
  if (!st.free_list.empty()) {
    s = st.free_list.back();
    st.free_list.pop_back();
  } else {
    s = st.slots();
    if (s == kInvalidIndex) throw MeshError("too many simplices for 32-bit handles");
    resize_level<K>(static_cast<std::size_t>(s) + 1);
  }
  if constexpr (K == 0) st.live[s] = 1;
  if constexpr (K < Dim) st.first_up[s] = kInvalidIndex;
  ++st.count;
  return s;
}

template <int Dim, class Colors>
template <int K>
void SimplicialComplex<Dim, Colors>::release(Index s) {
  auto& st = store<K>();
  if constexpr (K == 0) st.live[s] = 0;
  else st.verts[s].fill(kInvalidIndex);
  std::get<K>(data_)[s] = Data<K>();
  st.free_list.push_back(s);
  --st.count;
}

template <int Dim, class Colors>
template <int K>
void SimplicialComplex<Dim, Colors>::unlink_up(Index s, int i, Index facet) {
  const Index slot = s * (K + 1) + static_cast<Index>(i);
  Index* link = &store<K - 1>().first_up[facet];
  while (*link != slot) {
    if (*link == kInvalidIndex) throw MeshError("internal: coface list of a facet lost a coface");
    link = &store<K>().next_up[*link / (K + 1)][*link % (K + 1)];
  }
  *link = store<K>().next_up[s][i];
  store<K>().next_up[s][i] = kInvalidIndex;
}

// ------------------------------------------------------------------ lookup
template <int Dim, class Colors>
template <int K>
SimplexId<K> SimplicialComplex<Dim, Colors>::find(const Names<K>& names) const {
  for (Index v : names)
    if (!alive(VertexId(v))) return SimplexId<K>();
  if constexpr (K == 0) {
    return VertexId(names[0]);
  } else {
    const Names<K> key = sorted(names);
    Names<K - 1> facet_key;
    std::copy(key.begin(), key.end() - 1, facet_key.begin());
    SimplexId<K - 1> f = find<K - 1>(facet_key);
    if (!f.valid()) return SimplexId<K>();
    SimplexId<K> found;
    for_each_up(f, [&](SimplexId<K> c) {
      if (!found.valid() && casc_detail::names_equal(sorted(vertices(c)), key)) found = c;
    });
    return found;
  }
}

template <int Dim, class Colors>
std::vector<VertexId> SimplicialComplex<Dim, Colors>::k_ring(VertexId v, int k, VisitMarks* marks) const {
  VisitMarks local;
  VisitMarks& m = marks ? *marks : local;
  if (m.stamp.size() < capacity<0>()) m.stamp.resize(capacity<0>(), 0);
  if (++m.current == 0) {  // wrapped around: forget every old mark
    std::fill(m.stamp.begin(), m.stamp.end(), 0);
    m.current = 1;
  }
  std::vector<VertexId> ring;
  m.stamp[v.index] = m.current;
  std::size_t begin = 0;
  ring.push_back(v);
  for (int d = 0; d < k; ++d) {
    const std::size_t end = ring.size();
    for (std::size_t i = begin; i < end; ++i)
      for_each_up(ring[i], [&](EdgeId e) {
        VertexId w = other_vertex(e, ring[i]);
        if (m.stamp[w.index] != m.current) {
          m.stamp[w.index] = m.current;
          ring.push_back(w);
        }
      });
    begin = end;
  }
  ring.erase(ring.begin());
  return ring;
}

// ------------------------------------------------------------------ star, closure, link
namespace casc_detail {
inline void sort_unique(std::vector<Index>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}
}  // namespace casc_detail

template <int Dim, class Colors>
template <int K>
SimplexSet<Dim> SimplicialComplex<Dim, Colors>::star(SimplexId<K> s) const {
  SimplexSet<Dim> out;
  out.level[K].push_back(s.index);
  // Level by level upwards: the cofaces of everything found so far.
  auto grow = [&](auto level_tag) {
    constexpr int L = decltype(level_tag)::value;
    if constexpr (L >= K && L < Dim) {
      for (Index i : out.level[L])
        for_each_up(SimplexId<L>(i), [&](SimplexId<L + 1> c) { out.level[L + 1].push_back(c.index); });
      casc_detail::sort_unique(out.level[L + 1]);
    }
  };
  grow(std::integral_constant<int, 0>());
  grow(std::integral_constant<int, 1>());
  grow(std::integral_constant<int, 2>());
  return out;
}

template <int Dim, class Colors>
template <int K>
SimplexSet<Dim> SimplicialComplex<Dim, Colors>::closure(SimplexId<K> s) const {
  SimplexSet<Dim> out;
  out.level[K].push_back(s.index);
  auto shrink = [&](auto level_tag) {
    constexpr int L = decltype(level_tag)::value;
    if constexpr (L >= 1 && L <= K) {
      for (Index i : out.level[L])
        for (int j = 0; j <= L; ++j) out.level[L - 1].push_back(facet_index<L>(i, j));
      casc_detail::sort_unique(out.level[L - 1]);
    }
  };
  shrink(std::integral_constant<int, 3>());
  shrink(std::integral_constant<int, 2>());
  shrink(std::integral_constant<int, 1>());
  return out;
}

template <int Dim, class Colors>
template <int K>
SimplexSet<Dim> SimplicialComplex<Dim, Colors>::link(SimplexId<K> s) const {
  Names<K> own;
  if constexpr (K == 0) own[0] = s.index;
  else own = vertices(s);
  auto disjoint = [&](const auto& names) {
    for (Index a : names)
      for (Index b : own)
        if (a == b) return false;
    return true;
  };
  // The closure of the star is the union of the closures of its top simplices (and, for simplices
  // of lower dimension without cofaces, of the simplices of the star themselves).
  SimplexSet<Dim> st = star(s);
  SimplexSet<Dim> out;
  auto collect = [&](auto level_tag) {
    constexpr int L = decltype(level_tag)::value;
    if constexpr (L <= Dim) {
      for (Index i : st.level[L]) {
        SimplexSet<Dim> c = closure(SimplexId<L>(i));
        out.level[0].insert(out.level[0].end(), c.level[0].begin(), c.level[0].end());
        for (int l = 1; l <= L; ++l) out.level[l].insert(out.level[l].end(), c.level[l].begin(), c.level[l].end());
      }
    }
  };
  collect(std::integral_constant<int, K>());
  if constexpr (K + 1 <= Dim) collect(std::integral_constant<int, K + 1>());
  if constexpr (K + 2 <= Dim) collect(std::integral_constant<int, K + 2>());
  if constexpr (K + 3 <= Dim) collect(std::integral_constant<int, K + 3>());
  SimplexSet<Dim> result;
  auto filter = [&](auto level_tag) {
    constexpr int L = decltype(level_tag)::value;
    if constexpr (L <= Dim) {
      casc_detail::sort_unique(out.level[L]);
      for (Index i : out.level[L]) {
        bool keep;
        if constexpr (L == 0) keep = disjoint(std::array<Index, 1>{i});
        else keep = disjoint(vertices(SimplexId<L>(i)));
        if (keep) result.level[L].push_back(i);
      }
    }
  };
  filter(std::integral_constant<int, 0>());
  filter(std::integral_constant<int, 1>());
  filter(std::integral_constant<int, 2>());
  filter(std::integral_constant<int, 3>());
  return result;
}

// ------------------------------------------------------------------ topology queries
template <int Dim, class Colors>
std::vector<VertexId> SimplicialComplex<Dim, Colors>::nonmanifold_vertices() const {
  std::vector<VertexId> out;
  std::vector<Index> tops, parent;
  for_each<0>([&](VertexId v) {
    SimplexSet<Dim> st = star(v);
    tops = st.level[Dim];
    if (tops.size() < 2) return;
    // Union-find among the top simplices of the star, joined through facets that contain v.
    parent.resize(tops.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto root = [&](Index a) {
      while (parent[a] != a) a = parent[a] = parent[parent[a]];
      return a;
    };
    auto local = [&](Index t) {
      return static_cast<Index>(std::lower_bound(tops.begin(), tops.end(), t) - tops.begin());
    };
    for (Index f : st.level[Dim - 1]) {
      Index first = kInvalidIndex;
      for_each_up(SimplexId<Dim - 1>(f), [&](TopId c) {
        Index r = root(local(c.index));
        if (first == kInvalidIndex) first = r;
        else parent[r] = root(first);
      });
    }
    std::size_t groups = 0;
    for (Index i = 0; i < tops.size(); ++i) groups += (root(i) == i);
    if (groups > 1) out.push_back(v);
  });
  return out;
}

template <int Dim, class Colors>
std::size_t SimplicialComplex<Dim, Colors>::components(std::vector<Index>* component_of) const {
  std::vector<Index> parent(capacity<0>());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](Index a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for_each<Dim>([&](TopId t) {
    const auto& n = vertices(t);
    for (int i = 1; i <= Dim; ++i) {
      Index a = root(n[0]), b = root(n[i]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  });
  std::vector<Index> label(capacity<0>(), kInvalidIndex);
  std::vector<Index> out(capacity<Dim>(), kInvalidIndex);
  std::size_t count = 0;
  for_each<Dim>([&](TopId t) {
    Index r = root(vertices(t)[0]);
    if (label[r] == kInvalidIndex) label[r] = static_cast<Index>(count++);
    out[t.index] = label[r];
  });
  if (component_of) *component_of = std::move(out);
  return count;
}

template <int Dim, class Colors>
OrientationReport SimplicialComplex<Dim, Colors>::orientation_search(std::vector<TopId>* to_flip) const {
  OrientationReport r;
  const std::size_t n = capacity<Dim>();
  std::vector<std::int8_t> state(n, -1);  // -1 unvisited, 0 keep, 1 flip
  std::vector<Index> component_members;
  std::deque<Index> queue;
  for_each<Dim - 1>([&](SimplexId<Dim - 1> f) {
    std::size_t c = up_count(f);
    if (c > 2) r.pseudo_manifold = false;
    if (c == 2) {
      auto cof = up(f);
      int i = 0, j = 0;
      while (down(cof[0], i) != f) ++i;
      while (down(cof[1], j) != f) ++j;
      if (induced_sign(cof[0].index, i) == induced_sign(cof[1].index, j)) ++r.inconsistent_facets;
    }
  });
  for_each<Dim>([&](TopId seed) {
    if (state[seed.index] != -1) return;
    ++r.components;
    bool consistent = true;
    component_members.clear();
    state[seed.index] = 0;
    queue.push_back(seed.index);
    while (!queue.empty()) {
      Index t = queue.front();
      queue.pop_front();
      component_members.push_back(t);
      for (int i = 0; i <= Dim; ++i) {
        SimplexId<Dim - 1> f = down(TopId(t), i);
        if (up_count(f) != 2) continue;
        for_each_up(f, [&](TopId c) {
          if (c.index == t) return;
          int j = 0;
          while (down(c, j) != f) ++j;
          // Consistent neighbours induce opposite orientations on the shared facet.
          int mine = induced_sign(t, i) * (state[t] ? -1 : 1);
          int wanted = (induced_sign(c.index, j) == -mine) ? 0 : 1;
          if (state[c.index] == -1) {
            state[c.index] = static_cast<std::int8_t>(wanted);
            queue.push_back(c.index);
          } else if (state[c.index] != wanted) {
            consistent = false;
          }
        });
      }
    }
    if (!consistent) r.orientable = false;
    if (consistent && to_flip)
      for (Index t : component_members)
        if (state[t] == 1) to_flip->push_back(TopId(t));
  });
  return r;
}

// ------------------------------------------------------------------ bulk construction
template <int Dim, class Colors>
template <int K>
void SimplicialComplex<Dim, Colors>::build_facets_of_level() {
  // Creates level K-1 (K-1 >= 1) from the facets of every K-simplex, deduplicated.
  auto& upper = store<K>();
  const Index n = upper.slots();
  std::vector<Names<K - 1>> keys(static_cast<std::size_t>(n) * (K + 1));
  for (Index s = 0; s < n; ++s)
    for (int i = 0; i <= K; ++i) {
      Names<K - 1> f;
      for (int j = 0, m = 0; j <= K; ++j)
        if (j != i) f[m++] = upper.verts[s][j];
      keys[static_cast<std::size_t>(s) * (K + 1) + i] = sorted(f);
    }
  std::vector<Index> first;
  std::vector<Index> group = casc_detail::group_equal_keys(keys, capacity<0>(), &first);
  resize_level<K - 1>(first.size());
  auto& lower = store<K - 1>();
  for (Index g = 0; g < first.size(); ++g) lower.verts[g] = keys[first[g]];
  lower.count = first.size();
  for (Index s = 0; s < n; ++s)
    for (int i = 0; i <= K; ++i) upper.facets[s][i] = group[static_cast<std::size_t>(s) * (K + 1) + i];
}

template <int Dim, class Colors>
template <class TopData>
BuildReport SimplicialComplex<Dim, Colors>::build(const std::vector<Names<Dim>>& tops,
                                                  const std::vector<TopData>& top_data) {
  if (size<1>() != 0) throw MeshError("build: the complex already has simplices above the vertices");
  if (!store<0>().free_list.empty()) throw MeshError("build: vertex handles must be contiguous");
  if (!top_data.empty() && top_data.size() != tops.size())
    throw MeshError("build: " + std::to_string(top_data.size()) + " data entries for " +
                    std::to_string(tops.size()) + " simplices");
  const std::size_t nv = capacity<0>();
  for (std::size_t t = 0; t < tops.size(); ++t)
    for (int i = 0; i <= Dim; ++i) {
      if (tops[t][i] >= nv)
        throw MeshError("simplex " + std::to_string(t) + " " + casc_detail::names_to_string(tops[t]) +
                        ": vertex index " + std::to_string(tops[t][i]) + " is out of range (" +
                        std::to_string(nv) + " vertices)");
      for (int j = 0; j < i; ++j)
        if (tops[t][i] == tops[t][j])
          throw MeshError("simplex " + std::to_string(t) + " " + casc_detail::names_to_string(tops[t]) +
                          " repeats vertex " + std::to_string(tops[t][i]));
    }
  // Drop repeated top simplices (same vertex set), keeping the first.
  BuildReport report;
  std::vector<Names<Dim>> keys(tops.size());
  for (std::size_t t = 0; t < tops.size(); ++t) keys[t] = sorted(tops[t]);
  std::vector<Index> first;
  std::vector<Index> group = casc_detail::group_equal_keys(keys, nv, &first);
  keys.clear();
  keys.shrink_to_fit();
  std::vector<Index> kept;
  kept.reserve(first.size());
  for (Index t = 0; t < tops.size(); ++t) {
    if (first[group[t]] == t) {
      kept.push_back(t);
    } else {
      report.dropped_inputs.push_back(t);
      report.duplicate_of.push_back(first[group[t]]);
    }
  }
  report.duplicate_simplices_dropped = report.dropped_inputs.size();
  group.clear();
  group.shrink_to_fit();

  resize_level<Dim>(kept.size());
  auto& top = store<Dim>();
  top.count = kept.size();
  for (std::size_t s = 0; s < kept.size(); ++s) {
    top.verts[s] = tops[kept[s]];
    if (!top_data.empty()) std::get<Dim>(data_)[s] = top_data[kept[s]];
  }
  // Levels Dim-1 .. 1 from the facets of the level above. Facet i is opposite stored vertex i.
  if constexpr (Dim >= 2) build_facets_of_level<Dim>();
  if constexpr (Dim >= 3) build_facets_of_level<2>();
  // Thread the coface lists, going down in reverse handle order so each list ends up ascending.
  auto thread = [&](auto level_tag) {
    constexpr int L = decltype(level_tag)::value;
    if constexpr (L >= 1 && L <= Dim) {
      const Index n = store<L>().slots();
      for (Index s = n; s-- > 0;)
        for (int i = L; i >= 0; --i) link_up<L>(s, i, facet_index<L>(s, i));
    }
  };
  thread(std::integral_constant<int, 1>());
  thread(std::integral_constant<int, 2>());
  thread(std::integral_constant<int, 3>());
  return report;
}

// ------------------------------------------------------------------ validation
template <int Dim, class Colors>
template <int K>
void SimplicialComplex<Dim, Colors>::validate_level() const {
  const auto& st = store<K>();
  auto fail = [&](Index s, const std::string& what) {
    throw MeshError("validate: level-" + std::to_string(K) + " simplex " + std::to_string(s) + ": " + what);
  };
  std::size_t live = 0;
  for (Index s = 0; s < st.slots(); ++s) {
    if (!st.alive(s)) continue;
    ++live;
    if constexpr (K >= 1) {
      const Names<K>& n = st.verts[s];
      for (int i = 0; i <= K; ++i) {
        if (!alive(VertexId(n[i]))) fail(s, "vertex " + std::to_string(n[i]) + " does not exist");
        for (int j = 0; j < i; ++j)
          if (n[i] == n[j]) fail(s, "repeats vertex " + std::to_string(n[i]));
      }
      if (K < Dim && !std::is_sorted(n.begin(), n.end())) fail(s, "vertex names are not sorted");
      for (int i = 0; i <= K; ++i) {
        const Index f = facet_index<K>(s, i);
        if (!alive(SimplexId<K - 1>(f))) fail(s, "facet " + std::to_string(i) + " does not exist");
        Names<K - 1> expect;
        for (int j = 0, m = 0; j <= K; ++j)
          if (j != i) expect[m++] = n[j];
        Names<K - 1> got;
        if constexpr (K == 1) got[0] = f;
        else got = vertices(SimplexId<K - 1>(f));
        if (sorted(got) != sorted(expect)) fail(s, "facet " + std::to_string(i) + " has the wrong vertices");
        // The slot must be on the facet's coface list.
        bool listed = false;
        for_each_up(SimplexId<K - 1>(f), [&](SimplexId<K> c) { listed = listed || c.index == s; });
        if (!listed) fail(s, "missing from the coface list of facet " + std::to_string(i));
      }
      if (find<K>(n) != SimplexId<K>(s)) fail(s, "duplicate of simplex " + std::to_string(find<K>(n).index));
    }
    if constexpr (K < Dim) {
      // Every entry of the coface list points back at us, and the list ends.
      std::size_t steps = 0;
      for (Index slot = st.first_up[s]; slot != kInvalidIndex;
           slot = store<K + 1>().next_up[slot / (K + 2)][slot % (K + 2)]) {
        if (++steps > store<K + 1>().slots() * (K + 2)) fail(s, "coface list does not end");
        const Index c = slot / (K + 2);
        if (!store<K + 1>().alive(c)) fail(s, "coface " + std::to_string(c) + " does not exist");
        if (facet_index<K + 1>(c, static_cast<int>(slot % (K + 2))) != s)
          fail(s, "coface " + std::to_string(c) + " does not have it as a facet");
      }
    }
  }
  if (live != st.count)
    throw MeshError("validate: level " + std::to_string(K) + " counts " + std::to_string(st.count) +
                    " simplices but has " + std::to_string(live));
}

template <int Dim, class Colors>
void SimplicialComplex<Dim, Colors>::validate() const {
  validate_level<0>();
  validate_level<1>();
  if constexpr (Dim >= 2) validate_level<2>();
  if constexpr (Dim >= 3) validate_level<3>();
}

}  // namespace gamer
