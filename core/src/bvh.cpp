#include "gamer/bvh.h"

#include <algorithm>
#include <numeric>
#include <utility>
#include <string>

#include "gamer/error.h"

namespace gamer {

namespace {

// Trees this large build their two top subtrees on two threads.
constexpr std::size_t kParallelBuildMin = 20000;

struct Builder {
  const std::vector<Aabb>& boxes;
  const std::vector<Vec3>& centres;
  std::vector<Index>& items;
  std::vector<Bvh::Node> nodes;
  Index leaf_size;

  // Appends a node over items[first, first + count) and returns whether it is to be split (at
  // `half`, items ordered along the split axis) or stays a leaf.
  bool add_node(Index first, Index count, Index& half) {
    Bvh::Node& node = nodes.emplace_back();
    Aabb box, cbox;
    for (Index k = first; k < first + count; ++k) {
      box.expand(boxes[items[k]]);
      cbox.expand(centres[items[k]]);
    }
    node.box = box;
    const Vec3 spread = cbox.hi - cbox.lo;
    if (count <= leaf_size || spread.maxCoeff() <= 0) {
      node.first = first;
      node.count = count;
      return false;
    }
    int axis = 0;
    if (spread.y() > spread[axis]) axis = 1;
    if (spread.z() > spread[axis]) axis = 2;
    half = count / 2;
    auto begin = items.begin() + first;
    // Ties broken by item index so the tree does not depend on the standard library's partition.
    std::nth_element(begin, begin + half, begin + count, [&](Index a, Index b) {
      const double ca = centres[a][axis], cb = centres[b][axis];
      return ca < cb || (ca == cb && a < b);
    });
    return true;
  }

  Index build(Index first, Index count) {
    const Index id = static_cast<Index>(nodes.size());
    Index half = 0;
    if (!add_node(first, count, half)) return id;
    build(first, half);
    const Index right = build(first + half, count - half);
    nodes[id].right = right;
    return id;
  }

  // Moves another builder's subtree to the end of this one's nodes (its child links shifted).
  Index append(const std::vector<Bvh::Node>& sub) {
    const Index offset = static_cast<Index>(nodes.size());
    for (Bvh::Node n : sub) {
      if (!n.leaf()) n.right += offset;
      nodes.push_back(n);
    }
    return offset;
  }
};

}  // namespace

void Bvh::build(std::vector<Aabb> item_boxes, int leaf_size) {
  boxes_ = std::move(item_boxes);
  const std::vector<Aabb>& boxes = boxes_;
  nodes_.clear();
  items_.resize(boxes.size());
  std::iota(items_.begin(), items_.end(), Index(0));
  if (boxes.empty()) return;
  std::vector<Vec3> centres(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) centres[i] = boxes[i].center();
  const Index size = static_cast<Index>(std::max(1, leaf_size)), n = static_cast<Index>(boxes.size());
  Builder root{boxes_, centres, items_, {}, size};
  root.nodes.reserve(4 * boxes.size() / size + 1);  // median-split leaves hold at least leaf_size / 2 items
  Index half = 0;
  if (boxes.size() < kParallelBuildMin) {
    root.build(0, n);
  } else if (root.add_node(0, n, half)) {
    // The two halves are built apart (disjoint item ranges) and stored one after the other, so the
    // tree is the same as a serial build's whatever the thread count.
    Builder left{boxes_, centres, items_, {}, size}, right{boxes_, centres, items_, {}, size};
#pragma omp parallel sections
    {
#pragma omp section
      left.build(0, half);
#pragma omp section
      right.build(half, n - half);
    }
    root.append(left.nodes);
    root.nodes[0].right = root.append(right.nodes);
  }
  nodes_ = std::move(root.nodes);
}

void Bvh::refit(const std::vector<Aabb>& boxes) {
  if (boxes.size() != boxes_.size())
    throw MeshError("Bvh::refit: " + std::to_string(boxes.size()) + " boxes for a tree over " +
                    std::to_string(boxes_.size()) + " items");
  boxes_ = boxes;
  // Depth-first storage: both children of node i come after it, so a backward sweep sees children
  // before their parent.
  for (std::size_t i = nodes_.size(); i-- > 0;) {
    Node& n = nodes_[i];
    Aabb box;
    if (n.leaf()) {
      for (Index k = n.first; k < n.first + n.count; ++k) box.expand(boxes_[items_[k]]);
    } else {
      box.expand(nodes_[i + 1].box);
      box.expand(nodes_[n.right].box);
    }
    n.box = box;
  }
}

}  // namespace gamer
