#pragma once
// What the conditioning operations do around their passes (internal): the check of a vertex mask,
// the progress report after each pass, and for the smoothings the input put back when a pass throws
// and the angle range before and after.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gamer/conditioning/smooth.h"
#include "gamer/error.h"
#include "gamer/mesh/surface_mesh.h"
#include "gamer/types.h"

namespace gamer::pass_frame {

// InvalidArgument when a vertex mask (one flag per vertex handle) is too short for the mesh;
// `what` names the operation.
inline void check_mask(const SurfaceMesh& mesh, const std::vector<bool>* mask, const std::string& what) {
  if (mask && mask->size() < mesh.capacity<0>())
    throw InvalidArgument(what + ": mask has " + std::to_string(mask->size()) + " entries for " +
                          std::to_string(mesh.capacity<0>()) + " vertex handles");
}

// Reports that pass `done` of `total` is over, as "<what> <done> of <total>"; throws Cancelled when
// the callback says stop.
inline void report_pass(const ProgressCallback& progress, int done, int total, const std::string& what) {
  if (progress && !progress(double(done) / total, what + " " + std::to_string(done) + " of " + std::to_string(total)))
    throw Cancelled();
}

// The angle range of the mesh into stats.min_angle_before and max_angle_before.
template <class Stats>
AngleRange record_angles_before(const SurfaceMesh& mesh, Stats& stats) {
  const AngleRange before = angle_range_degrees(mesh);
  stats.min_angle_before = before.min;
  stats.max_angle_before = before.max;
  return before;
}

// Runs passes(), which changes mesh, then records the angle range after it in stats. With a progress
// callback (which may cancel) it keeps a copy of the mesh and puts it back when passes() throws, so a
// cancelled or failed run leaves the caller's mesh as it was; without one, no copy is made.
template <class Stats, class Passes>
void run_restoring(SurfaceMesh& mesh, const ProgressCallback& progress, Stats& stats, Passes&& passes) {
  std::optional<SurfaceMesh> backup;
  if (progress) backup = mesh;
  try {
    passes();
  } catch (...) {
    if (backup) mesh = std::move(*backup);
    throw;
  }
  const AngleRange after = angle_range_degrees(mesh);
  stats.min_angle_after = after.min;
  stats.max_angle_after = after.max;
}

}  // namespace gamer::pass_frame
