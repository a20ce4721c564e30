#include "gamer/bvh.h"

#include <numeric>
#include <string>

#include "gamer/error.h"

namespace gamer {

namespace {
struct Builder {
  const std::vector<Aabb>& boxes;
  std::vector<Index>& items;
  std::vector<Bvh::Node>& nodes;
  std::vector<Vec3> centres;
  Index leaf_size;

  Index build(Index first, Index count) {
    const Index id = static_cast<Index>(nodes.size());
    nodes.emplace_back();
    Aabb box, cbox;
    for (Index k = first; k < first + count; ++k) {
      box.expand(boxes[items[k]]);
      cbox.expand(centres[items[k]]);
    }
    nodes[id].box = box;
    const Vec3 spread = cbox.hi - cbox.lo;
    if (count <= leaf_size || spread.maxCoeff() <= 0) {
      nodes[id].first = first;
      nodes[id].count = count;
      return id;
    }
    int axis = 0;
    if (spread.y() > spread[axis]) axis = 1;
    if (spread.z() > spread[axis]) axis = 2;
    const Index half = count / 2;
    auto begin = items.begin() + first;
    // Ties broken by item index so the tree does not depend on the standard library's partition.
    std::nth_element(begin, begin + half, begin + count, [&](Index a, Index b) {
      const double ca = centres[a][axis], cb = centres[b][axis];
      return ca < cb || (ca == cb && a < b);
    });
    build(first, half);
    const Index right = build(first + half, count - half);
    nodes[id].right = right;
    return id;
  }
};
}  // namespace

void Bvh::build(const std::vector<Aabb>& boxes, int leaf_size) {
  boxes_ = boxes;
  nodes_.clear();
  items_.resize(boxes.size());
  std::iota(items_.begin(), items_.end(), Index(0));
  if (boxes.empty()) return;
  nodes_.reserve(2 * boxes.size() + 1);  // a median-split tree has fewer than 2n nodes
  Builder b{boxes_, items_, nodes_, {}, static_cast<Index>(std::max(1, leaf_size))};
  b.centres.resize(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) b.centres[i] = boxes[i].center();
  b.build(0, static_cast<Index>(boxes.size()));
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
