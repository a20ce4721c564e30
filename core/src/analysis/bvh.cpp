#include "gamer/analysis/bvh.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <string>
#include <utility>

#include "gamer/error.h"
#include "mesh/parallel_schedule.h"

namespace gamer {

namespace {

// Trees this large build their two top subtrees on two threads.
constexpr std::size_t kParallelBuildMin = 20000;

// The low 21 bits of x with two zero bits put between each (x = ...cba -> ...00c00b00a).
std::uint64_t spread_bits(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

// Morton (Z-order) codes of the box centres, 21 bits per axis over the centres' bounding box.
LargeVector<std::uint64_t> morton_codes(const LargeVector<Aabb>& boxes) {
  Aabb bounds;
  for (const Aabb& b : boxes) bounds.expand(b.center());
  const Vec3 extent = bounds.hi - bounds.lo;
  Vec3 scale;
  for (int k = 0; k < 3; ++k) scale[k] = extent[k] > 0 ? double((1u << 21) - 1) / extent[k] : 0.0;
  LargeVector<std::uint64_t> codes(boxes.size());
  const std::int64_t n = static_cast<std::int64_t>(boxes.size());
#pragma omp parallel for schedule(static) if (n > std::int64_t(kParallelBuildMin))
  for (std::int64_t i = 0; i < n; ++i) {
    const Vec3 q = (boxes[i].center() - bounds.lo).cwiseProduct(scale);
    codes[i] = spread_bits(std::uint64_t(q.x())) | spread_bits(std::uint64_t(q.y())) << 1 |
               spread_bits(std::uint64_t(q.z())) << 2;
  }
  return codes;
}

// Sorts items (0..n-1 on entry) by code: a stable least-significant-digit radix sort, so equal codes
// stay in item order and the tree does not depend on anything but the boxes. codes comes back sorted;
// items_tmp (as long as items) is scratch, handed back for the caller's own use.
void radix_sort(LargeVector<std::uint64_t>& codes, LargeVector<Index>& items, LargeVector<Index>& items_tmp) {
  constexpr int kBits = 11, kBuckets = 1 << kBits;
  LargeVector<std::uint64_t> codes_tmp(codes.size());
  for (int shift = 0; shift < 63; shift += kBits) {
    std::array<std::size_t, kBuckets + 1> start{};
    for (std::uint64_t c : codes) ++start[((c >> shift) & (kBuckets - 1)) + 1];
    if (start[1] == codes.size()) continue;  // every code has digit 0 here: nothing moves
    std::partial_sum(start.begin(), start.end(), start.begin());
    for (std::size_t i = 0; i < codes.size(); ++i) {
      const std::size_t to = start[(codes[i] >> shift) & (kBuckets - 1)]++;
      codes_tmp[to] = codes[i];
      items_tmp[to] = items[i];
    }
    codes.swap(codes_tmp);
    items.swap(items_tmp);
  }
}

// Builds nodes over runs of the Morton-sorted items: a run is split where the highest bit in which
// its codes differ changes (an octree-like cut through the middle of its cell), or in half when all
// its codes are equal.
struct Builder {
  const LargeVector<Aabb>& boxes;  // in tree order: boxes[k] is the box of items[k]
  const LargeVector<Index>& items;
  const LargeVector<std::uint64_t>& codes;  // codes[k]: code of items[k]
  Index leaf_size;
  LargeVector<Bvh::Node> nodes;

  Index split(Index first, Index count) const {
    const std::uint64_t a = codes[first], b = codes[first + count - 1];
    if (a == b) return first + count / 2;
    const int bit = 63 - __builtin_clzll(a ^ b);
    const auto begin = codes.begin() + first;
    return first + static_cast<Index>(std::partition_point(begin, begin + count, [&](std::uint64_t c) {
                     return ((c >> bit) & 1) == 0;
                   }) - begin);
  }

  // Appends the subtree over items[first, first + count) and returns its root.
  Index build(Index first, Index count) {
    const Index id = static_cast<Index>(nodes.size());
    nodes.emplace_back();
    if (count <= leaf_size) {
      Aabb box;
      for (Index k = first; k < first + count; ++k) box.expand(boxes[k]);
      nodes[id].box = box;
      nodes[id].first = first;
      nodes[id].count = count;
      return id;
    }
    const Index mid = split(first, count);
    build(first, mid - first);
    const Index right = build(mid, first + count - mid);
    Aabb box = nodes[id + 1].box;
    box.expand(nodes[right].box);
    nodes[id].box = box;
    nodes[id].right = right;
    return id;
  }

  // Moves another builder's subtree to the end of this one's nodes (its child links shifted).
  Index append(const LargeVector<Bvh::Node>& sub) {
    const Index offset = static_cast<Index>(nodes.size());
    for (Bvh::Node n : sub) {
      if (!n.leaf()) n.right += offset;
      nodes.push_back(n);
    }
    return offset;
  }
};

}  // namespace

void Bvh::build(LargeVector<Aabb> item_boxes, int leaf_size) {
  boxes_ = std::move(item_boxes);
  nodes_.clear();
  parent_.clear();
  leaf_of_.clear();
  slot_of_.clear();
  items_.resize(boxes_.size());
  std::iota(items_.begin(), items_.end(), Index(0));
  if (boxes_.empty()) return;
  LargeVector<std::uint64_t> codes = morton_codes(boxes_);
  LargeVector<Index> scratch(boxes_.size());
  radix_sort(codes, items_, scratch);
  // The boxes into tree order, once, so that every later query reads a leaf's boxes from consecutive
  // slots; slot_of_ goes into the sort's scratch (memory touched already).
  slot_of_.swap(scratch);
  const std::int64_t count = static_cast<std::int64_t>(boxes_.size());
  LargeVector<Aabb> in_order(boxes_.size());
#pragma omp parallel for schedule(dynamic, kBusyCoreChunk) if (count > std::int64_t(kParallelBuildMin))
  for (std::int64_t k = 0; k < count; ++k) {
    in_order[k] = boxes_[items_[k]];
    slot_of_[items_[k]] = static_cast<Index>(k);
  }
  boxes_.swap(in_order);
  const Index size = static_cast<Index>(std::max(1, leaf_size)), n = static_cast<Index>(boxes_.size());
  // Leaves hold leaf_size / 2 items on average on surface meshes; a short reserve only costs a copy.
  const std::size_t expected_nodes = 4 * boxes_.size() / size + 16;
  Builder root{boxes_, items_, codes, size, std::move(nodes_)};
  root.nodes.reserve(expected_nodes);
  if (boxes_.size() < kParallelBuildMin) {
    root.build(0, n);
  } else {
    // The two halves are built apart (disjoint item ranges; the left one in place after the root)
    // and stored one after the other, so the tree is the same as a serial build's whatever the
    // thread count.
    const Index mid = root.split(0, n);
    root.nodes.emplace_back();
    Builder right{boxes_, items_, codes, size, {}};
    right.nodes.reserve(expected_nodes / 2);
#pragma omp parallel sections
    {
#pragma omp section
      root.build(0, mid);
#pragma omp section
      right.build(mid, n - mid);
    }
    const Index r = root.append(right.nodes);
    Aabb box = root.nodes[1].box;
    box.expand(root.nodes[r].box);
    root.nodes[0].box = box;
    root.nodes[0].right = r;
  }
  nodes_ = std::move(root.nodes);
}

void Bvh::link_parents() {
  parent_.assign(nodes_.size(), kInvalidIndex);
  leaf_of_.resize(boxes_.size());
  for (Index i = 0; i < static_cast<Index>(nodes_.size()); ++i) {
    const Node& node = nodes_[i];
    if (node.leaf()) {
      for (Index k = node.first; k < node.first + node.count; ++k) leaf_of_[items_[k]] = i;
    } else {
      parent_[i + 1] = parent_[node.right] = i;
    }
  }
}

void Bvh::refit(const LargeVector<Aabb>& boxes) {
  if (boxes.size() != boxes_.size())
    throw MeshError("Bvh::refit: " + std::to_string(boxes.size()) + " boxes for a tree over " +
                    std::to_string(boxes_.size()) + " items");
  for (std::size_t k = 0; k < boxes_.size(); ++k) boxes_[k] = boxes[items_[k]];
  refit();
}

void Bvh::grow(Index item, const Aabb& box) {
  if (leaf_of_.size() != boxes_.size()) link_parents();  // first grow since the build
  boxes_[slot_of_[item]].expand(box);
  for (Index i = leaf_of_[item]; i != kInvalidIndex; i = parent_[i]) nodes_[i].box.expand(box);
}

void Bvh::refit() {
  // Depth-first storage: both children of node i come after it, so a backward sweep sees children
  // before their parent.
  for (std::size_t i = nodes_.size(); i-- > 0;) {
    Node& n = nodes_[i];
    Aabb box;
    if (n.leaf()) {
      for (Index k = n.first; k < n.first + n.count; ++k) box.expand(boxes_[k]);
    } else {
      box.expand(nodes_[i + 1].box);
      box.expand(nodes_[n.right].box);
    }
    n.box = box;
  }
}

}  // namespace gamer
