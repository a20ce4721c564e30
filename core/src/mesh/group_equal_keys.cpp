// The grouping of equal keys behind SimplicialComplex::build (declared in simplicial_complex_impl.h),
// with the buckets of the counting sort sorted and numbered in parallel.
#include <algorithm>
#include <cstdint>

#include "gamer/mesh/simplicial_complex.h"
#include "mesh/parallel_schedule.h"

namespace gamer::casc_detail {

template <std::size_t N>
std::vector<Index> group_equal_keys(const std::vector<std::array<Index, N>>& keys, std::size_t n_vertices,
                                    std::vector<Index>* first_member) {
  std::vector<Index> offset(n_vertices + 1, 0);
  for (const auto& k : keys) ++offset[k[0] + 1];
  for (std::size_t v = 0; v < n_vertices; ++v) offset[v + 1] += offset[v];
  std::vector<Index> order(keys.size());
  {
    std::vector<Index> fill(offset.begin(), offset.end() - 1);
    for (Index i = 0; i < keys.size(); ++i) order[fill[keys[i][0]]++] = i;
  }
  // Two passes over the buckets: each bucket sorted and its groups numbered from 0 (groups_before[v + 1]
  // its count), then, the counts summed in bucket order, every number made global. Each bucket is written
  // by the one iteration that owns it, so the result is that of one thread.
  struct Entry {
    std::array<Index, N> key;
    Index index;
  };
  // Keys of one bucket share their first vertex: the rest decides, then the key index (so the first of
  // a group is its smallest index).
  const auto less = [](const Entry& a, const Entry& b) {
    for (std::size_t i = 1; i < N; ++i)
      if (a.key[i] != b.key[i]) return a.key[i] < b.key[i];
    return a.index < b.index;
  };
  std::vector<Index> group(keys.size());
  std::vector<Index> groups_before(n_vertices + 1, 0);
  const auto buckets = static_cast<std::int64_t>(n_vertices);
#pragma omp parallel
  {
    // A bucket's keys copied next to each other: sorting them in place of their indices reads each key
    // once instead of at every comparison (the keys of one vertex lie all over the input).
    std::vector<Entry> bucket;
#pragma omp for schedule(dynamic, kBusyCoreChunk)
    for (std::int64_t v = 0; v < buckets; ++v) {
      bucket.clear();
      for (Index i = offset[v]; i < offset[v + 1]; ++i) bucket.push_back({keys[order[i]], order[i]});
      std::sort(bucket.begin(), bucket.end(), less);
      Index local = 0;
      for (std::size_t j = 0; j < bucket.size(); ++j) {
        if (j > 0 && !names_equal(bucket[j].key, bucket[j - 1].key)) ++local;
        order[offset[v] + j] = bucket[j].index;
        group[bucket[j].index] = local;
      }
      groups_before[v + 1] = bucket.empty() ? 0 : local + 1;
    }
  }
  for (std::size_t v = 0; v < n_vertices; ++v) groups_before[v + 1] += groups_before[v];
  first_member->assign(groups_before[n_vertices], 0);
#pragma omp parallel for schedule(dynamic, kBusyCoreChunk)
  for (std::int64_t v = 0; v < buckets; ++v) {
    Index previous = kInvalidIndex;
    for (Index i = offset[v]; i < offset[v + 1]; ++i) {
      const Index local = group[order[i]];
      if (local != previous) (*first_member)[groups_before[v] + local] = order[i];
      previous = local;
      group[order[i]] = groups_before[v] + local;
    }
  }
  return group;
}

template std::vector<Index> group_equal_keys<2>(const std::vector<std::array<Index, 2>>&, std::size_t,
                                                std::vector<Index>*);
template std::vector<Index> group_equal_keys<3>(const std::vector<std::array<Index, 3>>&, std::size_t,
                                                std::vector<Index>*);
template std::vector<Index> group_equal_keys<4>(const std::vector<std::array<Index, 4>>&, std::size_t,
                                                std::vector<Index>*);

}  // namespace gamer::casc_detail
