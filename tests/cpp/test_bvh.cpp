// Bvh build: a large tree (built in two halves on two threads) is the same tree whatever the thread
// count, well formed, and its overlap queries find exactly what a brute-force scan finds.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <random>
#include <vector>

#include "gamer/analysis/bvh.h"

using namespace gamer;

namespace {

LargeVector<Aabb> random_boxes(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> at(0, 100), size(0, 1);
  LargeVector<Aabb> boxes(n);
  for (Aabb& b : boxes) {
    const Vec3 lo(at(rng), at(rng), at(rng));
    b.expand(lo);
    b.expand(Vec3(lo + Vec3(size(rng), size(rng), size(rng))));
  }
  return boxes;
}

Bvh built_with_threads(const LargeVector<Aabb>& boxes, int threads) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  Bvh tree(boxes, 8);
  omp_set_num_threads(saved);
  return tree;
}

}  // namespace

TEST(Bvh, LargeBuildIsIndependentOfThreadsAndExact) {
  const LargeVector<Aabb> boxes = random_boxes(30000, 3);  // above the parallel build threshold
  const Bvh one = built_with_threads(boxes, 1), two = built_with_threads(boxes, 2);
  ASSERT_EQ(one.items(), two.items());
  ASSERT_EQ(one.nodes().size(), two.nodes().size());
  for (std::size_t i = 0; i < one.nodes().size(); ++i) {
    const Bvh::Node &a = one.nodes()[i], &b = two.nodes()[i];
    EXPECT_EQ(a.right, b.right);
    EXPECT_EQ(a.first, b.first);
    EXPECT_EQ(a.count, b.count);
    EXPECT_EQ(a.box.lo, b.box.lo);
    EXPECT_EQ(a.box.hi, b.box.hi);
  }
  // Well formed: every item in exactly one leaf, leaves no larger than leaf_size, children after
  // their parent and inside its box.
  std::vector<int> seen(boxes.size(), 0);
  const auto& nodes = two.nodes();
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const Bvh::Node& n = nodes[i];
    if (n.leaf()) {
      EXPECT_LE(n.count, 8u);
      for (Index k = n.first; k < n.first + n.count; ++k) ++seen[two.items()[k]];
      continue;
    }
    ASSERT_GT(n.right, i + 1);
    ASSERT_LT(n.right, nodes.size());
    for (const Bvh::Node* c : {&nodes[i + 1], &nodes[n.right]}) {
      EXPECT_TRUE((n.box.lo.array() <= c->box.lo.array()).all());
      EXPECT_TRUE((n.box.hi.array() >= c->box.hi.array()).all());
    }
  }
  EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int c) { return c == 1; }));
  for (const Aabb& q : random_boxes(200, 11)) {
    std::vector<Index> found, brute;
    two.for_each_overlap(q, [&](Index item) { found.push_back(item); });
    for (Index i = 0; i < boxes.size(); ++i)
      if (boxes[i].overlaps(q)) brute.push_back(i);
    std::sort(found.begin(), found.end());
    EXPECT_EQ(found, brute);
  }
}

// Depth of the deepest leaf (node 0 is the root, children of i are i + 1 and right).
int depth(const Bvh& tree, Index node = 0) {
  const Bvh::Node& n = tree.nodes()[node];
  return n.leaf() ? 0 : 1 + std::max(depth(tree, node + 1), depth(tree, n.right));
}

TEST(Bvh, ClusteredAndCoincidentBoxesKeepTheTreeShallow) {
  // Boxes at one point (equal Morton codes: split in halves) plus a geometric cluster, whose octree
  // cuts go down one level per halving of its cell: the query stacks (128 entries) must suffice.
  LargeVector<Aabb> boxes;
  for (int i = 0; i < 5000; ++i) boxes.push_back(Aabb{Vec3::Zero(), Vec3::Zero()});
  for (int i = 0; i < 60; ++i) {
    const Vec3 p = Vec3::Constant(std::ldexp(1.0, -i));
    boxes.push_back(Aabb{p, p});
  }
  const Bvh tree(boxes, 4);
  EXPECT_LE(depth(tree), 63 + 13);
  std::vector<Index> found;
  tree.for_each_overlap(Aabb{Vec3::Constant(0.5), Vec3::Constant(1.0)}, [&](Index i) { found.push_back(i); });
  std::sort(found.begin(), found.end());
  EXPECT_EQ(found, (std::vector<Index>{5000, 5001}));  // 2^0 and 2^-1
}

TEST(Bvh, GrowMakesAMovedItemFindableWithoutARefit) {
  const LargeVector<Aabb> boxes = random_boxes(30000, 5);
  Bvh tree(boxes, 8);
  const Aabb far{Vec3::Constant(500), Vec3::Constant(501)};  // outside every box and node
  auto found_far = [&] {
    std::vector<Index> found;
    tree.for_each_overlap(far, [&](Index i) { found.push_back(i); });
    return found;
  };
  EXPECT_TRUE(found_far().empty());
  tree.grow(123, far);
  EXPECT_EQ(found_far(), std::vector<Index>{123});
  EXPECT_TRUE(tree.box(123).overlaps(boxes[123]));  // grown, not replaced
  const Vec3 inside = Vec3::Constant(500.5);
  EXPECT_EQ(tree.nearest(inside, [&](Index i, double) { return tree.box(i).squared_distance(inside); }).first, 123u);
}

TEST(Bvh, BoxesStoredInTreeOrderStillAnswerByItem) {
  // The tree keeps the item boxes in slot order (items()[k] at slot k): box(item) must still be the
  // box that was given for that item, and set_box_at(k) must change the box of items()[k] only.
  const LargeVector<Aabb> boxes = random_boxes(30000, 7);
  Bvh tree(boxes, 8);
  std::size_t wrong = 0;
  for (Index i = 0; i < boxes.size(); ++i) wrong += tree.box(i).lo != boxes[i].lo || tree.box(i).hi != boxes[i].hi;
  EXPECT_EQ(wrong, 0u);
  const Index slot = 777, item = tree.items()[slot];
  const Aabb far{Vec3::Constant(500), Vec3::Constant(501)};
  tree.set_box_at(slot, far);
  tree.refit();
  EXPECT_EQ(tree.box(item).lo, far.lo);
  std::vector<Index> at_far;
  tree.for_each_overlap(far, [&](Index i) { at_far.push_back(i); });
  EXPECT_EQ(at_far, std::vector<Index>{item});
}
