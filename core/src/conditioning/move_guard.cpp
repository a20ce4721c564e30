// Intersection guard for vertex moves (see move_guard.h).
#include "conditioning/move_guard.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "conditioning/coarsen_guard.h"
#include "conditioning/smooth_detail.h"
#include "gamer/analysis/distance.h"
#include "gamer/analysis/intersections.h"
#include "gamer/mesh/geometry.h"
#include "mesh/parallel_schedule.h"

namespace gamer::smooth_detail {

namespace {

// Loops of tree queries (a microsecond or more each) pay for a parallel region from this many on.
constexpr std::int64_t kParallelQueryMin = 256;

Aabb face_box(const SurfaceMesh& m, Index f) {
  Aabb b;
  for (Index v : m.vertices(FaceId(f))) b.expand(position(m, v));
  return b;
}

bool has_vertex(const Triangle& t, Index v) { return t[0] == v || t[1] == v || t[2] == v; }

}  // namespace

template <class Position>
bool MoveGuard::meets_any(const SurfaceMesh& m, const Triangle& t, Position&& pos, Index skip_a, Index skip_b) const {
  const std::array<Vec3, 3> pt{pos(t[0]), pos(t[1]), pos(t[2])};
  Aabb box;
  for (const Vec3& x : pt) box.expand(x);
  for (Index v : t) box.expand(position(m, v));  // the index holds the current boxes
  bool hit = false;
  bvh_.for_each_overlap(box, [&](Index item) {
    const FaceId g(faces_[item]);
    if (hit || !m.alive(g)) return;
    const Triangle& tg = m.vertices(g);
    if (tg == t || (has_vertex(tg, skip_a) && has_vertex(tg, skip_b))) return;
    hit = predicates::faces_intersect(pt, t, {pos(tg[0]), pos(tg[1]), pos(tg[2])}, tg);
  });
  return hit;
}

MoveGuard::MoveGuard(const SurfaceMesh& m) {
  index_faces(m);
  clearance_.assign(m.capacity<0>(), 0.0);
  drift_.assign(m.capacity<0>(), 0.0);
  thin_.assign(m.capacity<0>(), 0);
}

void MoveGuard::index_faces(const SurfaceMesh& m) {
  faces_.clear();
  faces_.reserve(m.size<2>());
  item_of_.assign(m.capacity<2>(), kInvalidIndex);
  m.for_each<2>([&](FaceId f) {
    item_of_[f.index] = static_cast<Index>(faces_.size());
    faces_.push_back(f.index);
  });
  LargeVector<Aabb> boxes(faces_.size());
  const std::int64_t n = static_cast<std::int64_t>(faces_.size());
#pragma omp parallel for schedule(dynamic, kBusyCoreChunk) if (n > kParallelMin)
  for (std::int64_t i = 0; i < n; ++i) boxes[i] = face_box(m, faces_[i]);
  bvh_.build(std::move(boxes), 8);
}

void MoveGuard::refit(const SurfaceMesh& m) {
  // In the tree's slot order, so that the boxes are written where they lie one after the other.
  const std::int64_t n = static_cast<std::int64_t>(faces_.size());
  const LargeVector<Index>& items = bvh_.items();
#pragma omp parallel for schedule(dynamic, kBusyCoreChunk) if (n > kParallelMin)
  for (std::int64_t k = 0; k < n; ++k) bvh_.set_box_at(static_cast<Index>(k), face_box(m, faces_[items[k]]));
  bvh_.refit();
}

template <class Position>
double MoveGuard::clearance(const SurfaceMesh& m, Index v, Position&& pos, double reach, bool& thin) const {
  const Vec3& x = pos(v);
  double longest2 = 0;
  m.for_each_up(VertexId(v), [&](EdgeId e) {
    longest2 = std::max(longest2, (pos(m.other_vertex(e, VertexId(v)).index) - x).squaredNorm());
  });
  const auto distance2 = [&](const Triangle& t) {
    return (closest_point_on_triangle(x, pos(t[0]), pos(t[1]), pos(t[2])) - x).squaredNorm();
  };
  // Searched out to the thin-place distance at least, so that `thin` is exact.
  const double thin2 = kThinFraction * kThinFraction * longest2;
  const double best2 = std::min(longest2, std::max(reach * reach, thin2));
  // Nearest face not incident to v (incident faces count as infinitely far), no further than that.
  const auto nearest = bvh_.nearest(x, [&](Index item, double) {
    const Triangle& t = m.vertices(FaceId(faces_[item]));
    return has_vertex(t, v) ? std::numeric_limits<double>::infinity() : distance2(t);
  }, best2);
  thin = nearest.first != kInvalidIndex && nearest.second < thin2;
  return std::sqrt(nearest.second);  // best2 when nothing is nearer
}

bool MoveGuard::flip_allowed(const SurfaceMesh& m, Index a, Index b, Index p, Index n, Index apex,
                             const Vec3& target) const {
  const Triangle old_faces[2] = {{a, b, p}, {b, a, n}}, new_faces[2] = {{a, n, p}, {n, b, p}};
  if (apex != kInvalidIndex) {
    // A cap flip: the new faces and the apex's others with the apex moved; the old pair is skipped.
    auto moved = [&](Index v) -> const Vec3& { return v == apex ? target : position(m, v); };
    for (const Triangle& t : new_faces)
      if (meets_any(m, t, moved, a, b)) return false;
    bool meets = false;
    for_each_face_at(m, apex, [&](FaceId f, Index, Index) {
      const Triangle& t = m.vertices(f);
      meets = meets || (!(has_vertex(t, a) && has_vertex(t, b)) && meets_any(m, t, moved, a, b));
    });
    return !meets;
  }
  bool allowed = true;
  for (const Triangle& t : new_faces) {
    const std::array<Vec3, 3> pt{position(m, t[0]), position(m, t[1]), position(m, t[2])};
    Aabb box;
    for (const Vec3& x : pt) box.expand(x);
    bvh_.for_each_overlap(box, [&](Index item) {
      const FaceId g(faces_[item]);
      if (!allowed || !m.alive(g)) return;
      const Triangle& tg = m.vertices(g);
      if (has_vertex(tg, a) && has_vertex(tg, b)) return;  // a face the flip removes
      const auto pg = corners(m, g);
      if (!predicates::faces_intersect(pt, t, pg, tg)) return;
      allowed = false;
    });
  }
  if (allowed) return true;
  // A quad that was tangled already (an input that intersects itself) may be flipped.
  auto now = [&](Index v) -> const Vec3& { return position(m, v); };
  return meets_any(m, old_faces[0], now, a, b) || meets_any(m, old_faces[1], now, a, b);
}

void MoveGuard::flipped(const SurfaceMesh& m, FaceId old1, FaceId old2, FaceId new1, FaceId new2, Index apex,
                        const Vec3& from) {
  const Index i1 = item_of_[old1.index], i2 = item_of_[old2.index];
  item_of_[old1.index] = item_of_[old2.index] = kInvalidIndex;
  const std::size_t need = std::max(new1.index, new2.index) + std::size_t(1);
  if (item_of_.size() < need) item_of_.resize(need, kInvalidIndex);
  faces_[i1] = new1.index;
  faces_[i2] = new2.index;
  item_of_[new1.index] = i1;
  item_of_[new2.index] = i2;
  Aabb quad = bvh_.box(i1);
  quad.expand(bvh_.box(i2));
  bvh_.grow(i1, quad);
  bvh_.grow(i2, quad);
  // The fans at the quad's corners changed; with an apex, every fan at its faces' corners too.
  forget_fans_at(m, new1);
  forget_fans_at(m, new2);
  if (apex == kInvalidIndex) return;
  for_each_face_at(m, apex, [&](FaceId f, Index, Index) { forget_fans_at(m, f); });
  // The apex moved onto the old edge, inside the quad's box; its other faces grow to where they are.
  for_each_face_at(m, apex, [&](FaceId f, Index, Index) {
    if (f != new1 && f != new2) bvh_.grow(item_of_[f.index], face_box(m, f.index));
  });
  drift_[apex] += (position(m, apex) - from).norm();
}

void MoveGuard::add_folded_fans(const SurfaceMesh& m, const VertexFaces& vf, const LargeVector<Index>& tested,
                                bool last, LargeVector<Index>& check) {
  // Every face of a tested vertex is tested against all the faces it overlaps, so only fans with an
  // untested move in them are to be certified. A certificate holds while the fan's vertices have
  // moved less, in all, than its margin (fan_embedded): each step adds the moves (whole, as a bound)
  // of the fan's centre and of its farthest moving neighbour to the fan's travel.
  const std::size_t nv = m.capacity<0>();
  LargeVector<char>& is_tested = fan_tested_;
  is_tested.resize(nv, 0);
  for (Index v : tested) is_tested[v] = 1;
  if (fan_margin_.size() < nv) {
    fan_margin_.resize(nv, -1.0);
    fan_travel_.resize(nv, 0.0);
  }
  const LargeVector<Index>& slot = slot_;
  const LargeVector<double>& step = step_;
  LargeVector<Index>& folded = fans_folded_;
  folded.clear();
  const std::int64_t n = static_cast<std::int64_t>(nv);
#pragma omp parallel if (n > kParallelMin)
  {
    std::vector<coarsen_detail::Spoke> spokes;
    std::vector<Index> local;
#pragma omp for schedule(dynamic, kBusyCoreChunk)
    for (std::int64_t i = 0; i < n; ++i) {
      const Index w = static_cast<Index>(i);
      if (vf.count(w) == 0) continue;
      bool any_moved = slot[w] != kInvalidIndex, untested_move = any_moved && !is_tested[w];
      const double own = any_moved ? step[slot[w]] : 0.0;
      double farthest = 0;
      for (const Index* f = vf.begin(w); f != vf.end(w); ++f) {
        const Triangle& t = m.vertices(FaceId(*f));
        for (Index u : t) {
          if (u == w || slot[u] == kInvalidIndex) continue;
          any_moved = true;
          untested_move = untested_move || !is_tested[u];
          farthest = std::max(farthest, step[slot[u]]);
        }
      }
      if (!any_moved) continue;
      double& margin = fan_margin_[w];
      double& travel = fan_travel_[w];
      if (margin >= 0) travel += own + farthest;
      if (is_tested[w] || !untested_move || (margin >= 0 && travel <= margin)) continue;
      spokes.clear();
      for (const Index* f = vf.begin(w); f != vf.end(w); ++f) {
        Index p, q;
        others(m.vertices(FaceId(*f)), w, p, q);
        spokes.push_back({p, q, position(m, p), position(m, q)});
      }
      // After the last step no certificate is used again: its margin is not worth its square roots.
      if (coarsen_detail::fan_embedded(position(m, w), spokes, last ? nullptr : &margin)) {
        // Certified at the whole moves: the step's shortenings still to come stay within them.
        travel = own + farthest;
      } else {
        margin = -1;
        local.push_back(w);
      }
    }
#pragma omp critical
    folded.insert(folded.end(), local.begin(), local.end());
  }
  std::sort(folded.begin(), folded.end());  // the threads' order is not the result's
  for (Index w : folded) incident_faces(m, w, check);
  for (Index v : tested) is_tested[v] = 0;
}

void MoveGuard::forget_fans_at(const SurfaceMesh& m, FaceId f) {
  for (Index v : m.vertices(f))
    if (v < fan_margin_.size()) fan_margin_[v] = -1;
}

void MoveGuard::incident_faces(const SurfaceMesh& m, Index v, LargeVector<Index>& out) const {
  for_each_face_at(m, v, [&](FaceId f, Index, Index) { out.push_back(f.index); });
}

std::size_t MoveGuard::settle(SurfaceMesh& m, const VertexFaces& vf, const LargeVector<Index>& moved,
                              const LargeVector<Vec3>& old, bool last) {
  const std::size_t nv = m.capacity<0>();
  if (clearance_.size() < nv) {  // vertices added since the guard was made: measured when they move
    clearance_.resize(nv, 0.0);
    drift_.resize(nv, 0.0);
    thin_.resize(nv, 0);
  }
  // Per-handle scratch kept between steps (sized once, reset below only where it was set).
  LargeVector<Index>& slot = slot_;  // vertex handle -> row of `moved`
  slot.resize(nv, kInvalidIndex);
  // Per-step scratch lives in the guard: fresh memory costs a page fault per 4 KiB on first touch.
  LargeVector<double>& step = step_;
  step.resize(moved.size());
  LargeVector<Index>& remeasure = remeasure_;  // rows of `moved`
  remeasure.clear();
  remeasure.reserve(moved.size());  // grown by doubling, it would touch fresh memory twice
  for (std::size_t i = 0; i < moved.size(); ++i) {
    const Index v = moved[i];
    slot[v] = static_cast<Index>(i);
    step[i] = (position(m, v) - old[i]).norm();
    if (drift_[v] + step[i] > kCheckFraction * clearance_[v]) remeasure.push_back(static_cast<Index>(i));
  }
  // Position of v before the step (reverted vertices are there already), and now.
  auto before = [&](Index v) -> const Vec3& { return slot[v] != kInvalidIndex ? old[slot[v]] : position(m, v); };
  const auto now = [&](Index v) -> const Vec3& { return position(m, v); };
  // Clearances the moves would use up are measured again, at the positions before the step (the
  // index still holds their boxes), out to what the move needs. After the last step a clearance only
  // decides whether the move is tested exactly, for which kDecideReach suffices: the same moves are.
  const double reach = last ? kDecideReach : kMeasureReach;
  const std::int64_t nr = static_cast<std::int64_t>(remeasure.size());
#pragma omp parallel for schedule(dynamic, 32) if (nr > kParallelQueryMin)
  for (std::int64_t k = 0; k < nr; ++k) {
    const Index i = remeasure[k], v = moved[i];
    bool thin;
    clearance_[v] = clearance(m, v, before, reach * step[i] / kCheckFraction, thin);
    thin_[v] = thin;
    drift_[v] = 0;
  }
  // The index moves on to the new positions; after the last step only if a test below needs it.
  bool current = !last;
  if (current) refit(m);
  const auto make_current = [&] {
    if (!current) refit(m);
    current = true;
  };
  LargeVector<Index>& tested = tested_;
  LargeVector<Index>& check = check_;
  tested.clear();
  check.clear();
  tested.reserve(moved.size());
  check.reserve(3 * m.size<2>());  // the faces at the tested vertices, each counted at its 3 corners at most
  for (std::size_t i = 0; i < moved.size(); ++i) {
    const Index v = moved[i];
    drift_[v] += step[i];
    if (drift_[v] > kCheckFraction * clearance_[v] || thin_[v]) {
      tested.push_back(v);
      incident_faces(m, v, check);
    }
  }
  add_folded_fans(m, vf, tested, last, check);
  // Per row: how often the move was halved (kHalvings + 1: put back), and in which round last.
  LargeVector<std::uint8_t>& shortened = shortened_;
  LargeVector<std::uint32_t>& shortened_in = shortened_in_;
  LargeVector<Vec3>& full = full_;
  shortened.assign(moved.size(), 0);
  shortened_in.assign(moved.size(), 0);
  full.resize(moved.size());
  for (std::size_t i = 0; i < moved.size(); ++i) full[i] = position(m, moved[i]);
  LargeVector<char>& in_check = in_check_;
  in_check.resize(m.capacity<2>(), 0);
  // A vertex with a face that met another before the step (a tangled input) keeps its move: the
  // guard keeps clean parts clean but does not freeze the smoothing of a tangle. Known lazily.
  LargeVector<char>& tangle_state = tangle_state_;  // 0 unknown, 1 tangled, 2 not
  tangle_state.resize(nv, 0);
  LargeVector<Index> star, looked_at;
  auto tangled = [&](Index v) {
    if (tangle_state[v] == 0) {
      looked_at.push_back(v);
      star.clear();
      incident_faces(m, v, star);
      bool t = false;
      for (Index f : star) t = t || meets_any(m, m.vertices(FaceId(f)), before, kInvalidIndex, kInvalidIndex);
      tangle_state[v] = t ? 1 : 2;
    }
    return tangle_state[v] == 1;
  };
  // Rounds of exact tests of the faces in `check` until none makes a new pair.
  std::uint32_t rounds = 0;
  auto settle_rounds = [&] {
    if (!check.empty()) make_current();
    while (!check.empty()) {
      ++rounds;
      std::sort(check.begin(), check.end());
      check.erase(std::unique(check.begin(), check.end()), check.end());
      std::vector<std::pair<Index, Index>> fresh;
      const std::int64_t nc = static_cast<std::int64_t>(check.size());
      for (Index f : check) in_check[f] = 1;
#pragma omp parallel if (nc > kParallelQueryMin)
      {
        std::vector<std::pair<Index, Index>> local;
#pragma omp for schedule(dynamic, 64)
        for (std::int64_t i = 0; i < nc; ++i) {
          const Index f = check[i];
          const Triangle& tf = m.vertices(FaceId(f));
          const auto pf = corners(m, FaceId(f));
          bvh_.for_each_overlap(bvh_.box(item_of_[f]), [&](Index item) {
            const Index g = faces_[item];
            if (g == f || (g < f && in_check[g])) return;  // a pair of two checked faces is tested once
            const Triangle& tg = m.vertices(FaceId(g));
            if (!predicates::faces_intersect(pf, tf, corners(m, FaceId(g)), tg)) return;
            const std::array<Vec3, 3> bf{before(tf[0]), before(tf[1]), before(tf[2])};
            const std::array<Vec3, 3> bg{before(tg[0]), before(tg[1]), before(tg[2])};
            if (predicates::faces_intersect(bf, tf, bg, tg)) return;
            // A face already tangled before the step (an input that intersects itself) may move on.
            if (meets_any(m, tf, before, kInvalidIndex, kInvalidIndex) || meets_any(m, tg, before, kInvalidIndex, kInvalidIndex))
              return;
            local.emplace_back(std::min(f, g), std::max(f, g));
          });
        }
#pragma omp critical
        fresh.insert(fresh.end(), local.begin(), local.end());
      }
      std::sort(fresh.begin(), fresh.end());
      fresh.erase(std::unique(fresh.begin(), fresh.end()), fresh.end());
      for (Index f : check) in_check[f] = 0;
      check.clear();
      // The moved corners of both faces of a new pair go half of the way back (once per round), and
      // after kHalvings halvings all of it: a short move keeps most of what smoothing gains.
      for (const auto& [f, g] : fresh)
        for (Index face : {f, g})
          for (Index v : m.vertices(FaceId(face))) {
            const Index i = slot[v];
            if (i == kInvalidIndex || shortened[i] > kHalvings || shortened_in[i] == rounds || tangled(v)) continue;
            shortened_in[i] = rounds;
            double kept = ++shortened[i] > kHalvings ? 0.0 : std::ldexp(1.0, -shortened[i]);
            if (kept > 0) {
              // A shorter move must not make the smallest angle at v worse than where v was (the
              // smoother checked only the whole move): else it is put back.
              star.clear();
              incident_faces(m, v, star);
              if (local_angle_key(m, v, old[i] + kept * (full[i] - old[i]), star) > local_angle_key(m, v, old[i], star) + 1e-12) {
                kept = 0;
                shortened[i] = kHalvings + 1;
              }
            }
            const Vec3 x = old[i] + kept * (full[i] - old[i]);
            drift_[v] -= (position(m, v) - x).norm();
            m.data(VertexId(v)).position = x;
            incident_faces(m, v, check);
          }
      for (Index f : check) bvh_.grow(item_of_[f], face_box(m, f));
    }
  };
  settle_rounds();
  // Quality of the step as a whole. The smoother checks each move against its neighbours' positions
  // before the step (a Jacobi step), and each shortening above against its neighbours at the time;
  // two neighbours that both move, or a neighbour shortened later, can together make a face between
  // them worse than any check saw (on the bouton, two neighbours in a fold, both moving their whole
  // way, took a face from 2.0 to 1.1 degrees). So every moved vertex with a face whose smallest
  // angle is now below min(kAngleFloor, the smallest angle of the mesh before the step) gets the
  // moved corners of those faces put back, and the faces are settled again, until none is left: a
  // guarded step never lowers the mesh's smallest angle, nor takes it below kAngleFloor. Each round
  // puts at least one move back for good; with all back, the step is undone. (A floor of what each
  // vertex's own faces had put back a quarter of the bouton's moves and left single-TT and d001
  // with smaller angles after smooth 10 than the whole moves.)
  // What keeps this cheap: a face without a moved corner keeps its angles, and one that is no worse
  // than before the step, or not below kAngleFloor, is above the floor whatever the mesh's smallest
  // angle was. So one pass over the faces evaluates those with a moved corner (a contiguous pass:
  // cheaper than the faces around each moved vertex through the edges, and the refit above passes
  // over all faces anyway), and the pass that finds the smallest angle before the step is made only
  // when a face got worse than both (on the 100k jittered sphere, never).
  const double angle_floor_key = max_corner_cos_key(1, 1, 2 - 2 * std::cos(kAngleFloor));  // isosceles, apex kAngleFloor
  double floor_key = -1;  // max(angle_floor_key, the largest face_angle_key before the step): measured when first needed
  LargeVector<Index>& worse = worse_;  // rows of `moved` with a face below the floor
  for (;;) {
    LargeVector<Index>& got_worse = got_worse_;  // faces now worse than before the step and than the floor
    got_worse.clear();
    const std::int64_t nf = static_cast<std::int64_t>(m.capacity<2>());
#pragma omp parallel if (nf > kParallelMin)
    {
      std::vector<Index> local;
#pragma omp for schedule(dynamic, kBusyCoreChunk)
      for (std::int64_t k = 0; k < nf; ++k) {
        const FaceId f(static_cast<Index>(k));
        if (!m.alive(f)) continue;
        const Triangle& t = m.vertices(f);
        if (slot[t[0]] == kInvalidIndex && slot[t[1]] == kInvalidIndex && slot[t[2]] == kInvalidIndex) continue;
        const double key = face_angle_key(m, f, now);
        if (key > angle_floor_key + 1e-12 && key > face_angle_key(m, f, before) + 1e-12) local.push_back(f.index);
      }
#pragma omp critical
      got_worse.insert(got_worse.end(), local.begin(), local.end());
    }
    if (got_worse.empty()) break;
    if (floor_key < 0) {
      floor_key = angle_floor_key;
#pragma omp parallel for schedule(dynamic, kBusyCoreChunk) reduction(max : floor_key) if (nf > kParallelMin)
      for (std::int64_t k = 0; k < nf; ++k) {
        const FaceId f(static_cast<Index>(k));
        if (m.alive(f)) floor_key = std::max(floor_key, face_angle_key(m, f, before));
      }
    }
    // The rows whose vertex has a face below the floor, in order (the put-backs below change faces
    // that later rows look at, so the order is part of the result).
    worse.clear();
    for (Index f : got_worse) {
      if (face_angle_key(m, FaceId(f), now) <= floor_key + 1e-12) continue;
      for (Index v : m.vertices(FaceId(f)))
        if (slot[v] != kInvalidIndex && shortened[slot[v]] <= kHalvings) worse.push_back(slot[v]);
    }
    std::sort(worse.begin(), worse.end());
    worse.erase(std::unique(worse.begin(), worse.end()), worse.end());
    bool any = false;
    for (Index i : worse) {
      for_each_face_at(m, moved[i], [&](FaceId f, Index, Index) {
        if (face_angle_key(m, f, now) <= floor_key + 1e-12) return;
        for (Index v : m.vertices(f)) {
          const Index j = slot[v];
          if (j == kInvalidIndex || shortened[j] > kHalvings) continue;
          shortened[j] = kHalvings + 1;
          drift_[v] -= (position(m, v) - old[j]).norm();
          m.data(VertexId(v)).position = old[j];
          incident_faces(m, v, check);
          any = true;
        }
      });
    }
    if (!any) break;
    make_current();
    for (Index f : check) bvh_.grow(item_of_[f], face_box(m, f));
    settle_rounds();
  }
  // The vertices tested that kept their move start again from where they are (unless no step follows).
  const std::int64_t nt = last ? 0 : static_cast<std::int64_t>(tested.size());
#pragma omp parallel for schedule(dynamic, 32) if (nt > kParallelQueryMin)
  for (std::int64_t k = 0; k < nt; ++k) {
    const Index v = tested[k], i = slot[v];
    if (shortened[i] > kHalvings) continue;
    bool thin;
    clearance_[v] = clearance(m, v, now, kMeasureReach * step[i] / kCheckFraction, thin);
    thin_[v] = thin;
    drift_[v] = 0;
  }
  for (Index v : moved) slot[v] = kInvalidIndex;
  for (Index v : looked_at) tangle_state[v] = 0;
  return static_cast<std::size_t>(std::count_if(shortened.begin(), shortened.end(), [](std::uint8_t c) { return c > 0; }));
}

}  // namespace gamer::smooth_detail
