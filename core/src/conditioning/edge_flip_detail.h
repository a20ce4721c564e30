#pragma once
// Internal entry points of the flip pass, used by smooth_surface (which keeps the vertex classes and
// valences across iterations instead of recomputing them).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "conditioning/smooth_detail.h"
#include "gamer/conditioning/edge_flip.h"

namespace gamer::flip_detail {

// Throws MeshError naming the first invalid field; `where` prefixes the message.
void check_options(const EdgeFlipOptions& o, const std::string& where);

// Classes of every vertex slot (dead slots: kIsolated), from a CSR of the current mesh.
std::vector<std::uint8_t> classify_vertices(const SurfaceMesh& m, const smooth_detail::VertexFaces& vf);

// Number of edges at every vertex slot.
std::vector<Index> valences(const SurfaceMesh& m);

// Asked about every flip of edge (a, b) to (p, n) before it is made (allowed: false refuses it),
// and told the handles of the two removed and the two new faces after it is made. For a cap flip
// (cap_flip.h) apex is p or n, which moves to target (from `from`); otherwise kInvalidIndex.
struct FlipHooks {
  std::function<bool(Index a, Index b, Index p, Index n, Index apex, const Vec3& target)> allowed;
  std::function<void(FaceId old1, FaceId old2, FaceId new1, FaceId new2, Index apex, const Vec3& from)> flipped;
};

// One pass of independent flips; keeps `valence` up to date. Classes do not change under flips.
// cap_flips: caps at creases may go by cap flips (smooth_surface; flip_edges only flips).
EdgeFlipStats flip_pass(SurfaceMesh& m, const EdgeFlipOptions& o, const std::vector<bool>* mask,
                        const std::vector<std::uint8_t>& cls, std::vector<Index>& valence,
                        const FlipHooks* hooks = nullptr, bool cap_flips = false);

}  // namespace gamer::flip_detail
