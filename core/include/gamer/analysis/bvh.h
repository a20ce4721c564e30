#pragma once
// Bounding volume hierarchy of axis-aligned boxes: the spatial index of the self-intersection check,
// of the conditioning guards and of point-to-surface distance queries. Built as a linear BVH: the box
// centres are sorted along a Morton (Z-order) curve by radix sort and every run of the sorted items is
// cut where the highest bit of its codes changes, which halves its octree cell. Building is O(n)
// after the sort (about ten times faster than a median split, the trees are as good for the
// well-spread boxes of a surface), the depth is at most 63 + log2(n); an overlap query costs
// O(log n + k). Nodes are stored depth first: the left child of node i is i + 1. The item boxes are
// stored in tree order (the box of items()[k] at slot k), so that a leaf's boxes share cache lines:
// a query reads them one after the other instead of one random line per item.
#include <algorithm>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "gamer/mesh/large_vector.h"
#include "gamer/types.h"

namespace gamer {

struct Aabb {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
  void expand(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void expand(const Aabb& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  // Closed boxes: touching counts as overlapping (the exact tests decide afterwards).
  bool overlaps(const Aabb& b) const {
    return lo.x() <= b.hi.x() && b.lo.x() <= hi.x() && lo.y() <= b.hi.y() && b.lo.y() <= hi.y() &&
           lo.z() <= b.hi.z() && b.lo.z() <= hi.z();
  }
  // Squared distance from p to the box (0 inside).
  double squared_distance(const Vec3& p) const {
    const Vec3 d = (lo - p).cwiseMax(Vec3::Zero()).cwiseMax(p - hi);
    return d.squaredNorm();
  }
  Vec3 center() const { return 0.5 * (lo + hi); }
};

class Bvh {
 public:
  struct Node {
    Aabb box;
    Index right = kInvalidIndex;  // right child (left is this + 1); kInvalidIndex for a leaf
    Index first = 0, count = 0;   // leaf: items()[first, first + count)
    bool leaf() const { return right == kInvalidIndex; }
  };

  Bvh() = default;
  // Builds over boxes[i] (item i). leaf_size: most items in a leaf. Pass the boxes as an rvalue
  // when the caller has no further use for them: the tree keeps them without a copy.
  explicit Bvh(LargeVector<Aabb> boxes, int leaf_size = 4) { build(std::move(boxes), leaf_size); }
  void build(LargeVector<Aabb> boxes, int leaf_size = 4);
  // Replaces the item boxes (same number of items) and recomputes every node box, keeping the tree:
  // O(n), for items that moved a little (queries stay exact, only their speed depends on how far).
  void refit(const LargeVector<Aabb>& boxes);
  // The same in place, for owners that change some boxes: set_box, then refit() before the next query.
  // set_box_at takes a slot (a position in items()): owners that refit every box go through the slots
  // in order, so the boxes are written in the order they are stored.
  void set_box(Index item, const Aabb& box) { boxes_[slot_of_[item]] = box; }
  void set_box_at(Index slot, const Aabb& box) { boxes_[slot] = box; }
  const Aabb& box(Index item) const { return boxes_[slot_of_[item]]; }
  std::size_t size() const { return boxes_.size(); }
  void refit();
  // Grows the box of item to contain `box`, and the boxes of the nodes above it: O(depth), for an
  // item that changed between two refits (queries stay exact; the tree gets a little looser).
  void grow(Index item, const Aabb& box);

  const LargeVector<Node>& nodes() const { return nodes_; }
  const LargeVector<Index>& items() const { return items_; }
  bool empty() const { return nodes_.empty(); }

  // Calls f(item) for every item whose box overlaps `query` (closed boxes).
  template <class F>
  void for_each_overlap(const Aabb& query, F&& f) const {
    if (nodes_.empty()) return;
    Index stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      if (!n.box.overlaps(query)) continue;
      if (n.leaf()) {
        for (Index k = n.first; k < n.first + n.count; ++k)
          if (boxes_[k].overlaps(query)) f(items_[k]);
      } else {
        stack[top++] = n.right;
        stack[top++] = static_cast<Index>(&n - nodes_.data()) + 1;
      }
    }
  }

  // Branch-and-bound nearest search: item_distance2(item, best2) returns the squared distance of p
  // to the item (it may return anything >= best2 early). Returns the nearest item and its squared
  // distance (kInvalidIndex / +inf for an empty tree). With a finite max_distance2 only items nearer
  // than that are looked at (kInvalidIndex / max_distance2 when there is none): a bounded search.
  template <class F>
  std::pair<Index, double> nearest(const Vec3& p, F&& item_distance2,
                                   double max_distance2 = std::numeric_limits<double>::infinity()) const {
    std::pair<Index, double> best{kInvalidIndex, max_distance2};
    if (nodes_.empty()) return best;
    // Two plain arrays, not pairs: an array of pairs is zeroed on every call (2 KiB per search).
    Index stack_node[128];
    double stack_d2[128];
    int top = 0;
    stack_node[top] = 0;
    stack_d2[top++] = nodes_[0].box.squared_distance(p);
    while (top > 0) {
      --top;
      const Index ni = stack_node[top];
      if (stack_d2[top] >= best.second) continue;
      const Node& n = nodes_[ni];
      if (n.leaf()) {
        for (Index k = n.first; k < n.first + n.count; ++k) {
          if (boxes_[k].squared_distance(p) >= best.second) continue;
          const Index it = items_[k];
          const double d = item_distance2(it, best.second);
          if (d < best.second || (d == best.second && it < best.first)) best = {it, d};
        }
      } else {
        const Index l = ni + 1, r = n.right;
        const double dl = nodes_[l].box.squared_distance(p), dr = nodes_[r].box.squared_distance(p);
        // Visit the nearer child first (pushed last).
        const bool left_first = dl < dr;
        stack_node[top] = left_first ? r : l;
        stack_d2[top++] = left_first ? dr : dl;
        stack_node[top] = left_first ? l : r;
        stack_d2[top++] = left_first ? dl : dr;
      }
    }
    return best;
  }

 private:
  LargeVector<Node> nodes_;
  LargeVector<Index> items_;
  LargeVector<Aabb> boxes_;     // slot k: the box of items_[k]
  LargeVector<Index> slot_of_;  // item -> slot
  // Made by the first grow(), so trees that are only queried do not pay for them.
  LargeVector<Index> parent_, leaf_of_;  // node -> parent (kInvalidIndex at the root), item -> leaf
  void link_parents();
};

}  // namespace gamer
