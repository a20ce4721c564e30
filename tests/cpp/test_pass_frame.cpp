// conditioning/pass_frame.h: the mask check, the pass report and the restoring run that the
// conditioning operations share, alone and through each operation that uses them.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "conditioning/pass_frame.h"
#include "gamer/conditioning/edge_flip.h"
#include "gamer/conditioning/normal_smooth.h"
#include "gamer/conditioning/refine.h"
#include "gamer/conditioning/smooth.h"
#include "gamer/mesh/geometry.h"
#include "gamer/mesh/primitives.h"
#include "mesh_checks.h"

using namespace gamer;
using namespace gamer::testing;

namespace {

// The fields run_restoring and record_angles_before fill in, as the stats structs have them.
struct AngleStats {
  double min_angle_before = -1, max_angle_before = -1, min_angle_after = -1, max_angle_after = -1;
};

}  // namespace

TEST(PassFrame, ShortMaskNamesTheOperationAndBothCounts) {
  // A level-1 icosphere has 10 * 4 + 2 = 42 vertices, so 42 vertex handles.
  SurfaceMesh m = surface_from_arrays(icosphere(1));
  const SurfaceMesh before = m;
  const std::vector<bool> short_mask(3, true), full(42, true);
  EXPECT_NO_THROW(pass_frame::check_mask(m, nullptr, "op"));
  EXPECT_NO_THROW(pass_frame::check_mask(m, &full, "op"));
  const auto expect_refused = [&](const std::string& op, auto&& call) {
    try {
      call();
      ADD_FAILURE() << op << " took a mask of 3 entries for 42 vertices";
    } catch (const InvalidArgument& e) {
      EXPECT_EQ(std::string(e.what()), op + ": mask has 3 entries for 42 vertex handles");
    }
    EXPECT_TRUE(same_arrays(m, before)) << op << " changed the mesh before refusing";
  };
  expect_refused("op", [&] { pass_frame::check_mask(m, &short_mask, "op"); });
  expect_refused("smooth_surface", [&] { smooth_surface(m, {}, &short_mask); });
  expect_refused("normal_smooth", [&] { normal_smooth(m, {}, &short_mask); });
  expect_refused("flip_edges", [&] { flip_edges(m, {}, &short_mask); });
  expect_refused("refine", [&] { refine(m, &short_mask); });
}

TEST(PassFrame, ReportPassSaysWhichPassAndCancels) {
  std::vector<std::pair<double, std::string>> calls;
  const ProgressCallback go_on = [&](double f, const std::string& msg) {
    calls.emplace_back(f, msg);
    return true;
  };
  pass_frame::report_pass(go_on, 1, 4, "smooth_surface: iteration");
  pass_frame::report_pass(go_on, 4, 4, "smooth_surface: iteration");
  ASSERT_EQ(calls.size(), 2u);
  EXPECT_DOUBLE_EQ(calls[0].first, 0.25);
  EXPECT_EQ(calls[0].second, "smooth_surface: iteration 1 of 4");
  EXPECT_DOUBLE_EQ(calls[1].first, 1.0);
  EXPECT_EQ(calls[1].second, "smooth_surface: iteration 4 of 4");
  const ProgressCallback stop = [](double, const std::string&) { return false; };
  EXPECT_THROW(pass_frame::report_pass(stop, 1, 4, "x"), Cancelled);
  EXPECT_NO_THROW(pass_frame::report_pass(ProgressCallback(), 1, 4, "x"));  // no callback, no report
}

TEST(PassFrame, RunRestoringRecordsTheAnglesAfterTheRun) {
  SurfaceMesh m = surface_from_arrays(icosphere(2));
  AngleStats stats;
  const AngleRange before = pass_frame::record_angles_before(m, stats);
  EXPECT_EQ(stats.min_angle_before, before.min);
  EXPECT_EQ(stats.max_angle_before, before.max);
  EXPECT_GT(before.min, 0);
  // Pulling one vertex far out makes thin triangles: a smaller smallest angle than before.
  pass_frame::run_restoring(m, ProgressCallback(), stats, [&] { m.data(VertexId(0)).position *= 3.0; });
  const AngleRange after = angle_range_degrees(m);
  EXPECT_LT(after.min, before.min);
  EXPECT_EQ(stats.min_angle_after, after.min);
  EXPECT_EQ(stats.max_angle_after, after.max);
}

TEST(PassFrame, RunRestoringPutsTheInputBackOnlyWithAProgressCallback) {
  const SurfaceMesh input = surface_from_arrays(icosphere(1));
  const auto failing_run = [](SurfaceMesh& m) {
    return [&m] {
      m.data(VertexId(0)).position *= 3.0;
      throw std::runtime_error("pass failed");
    };
  };
  const ProgressCallback progress = [](double, const std::string&) { return true; };
  SurfaceMesh with = input;
  AngleStats stats;
  EXPECT_THROW(pass_frame::run_restoring(with, progress, stats, failing_run(with)), std::runtime_error);
  EXPECT_TRUE(same_arrays(with, input));
  EXPECT_EQ(stats.min_angle_after, -1);  // not recorded: the run did not finish
  // Without a callback nobody can cancel, so no copy is kept and the change stays.
  SurfaceMesh without = input;
  EXPECT_THROW(pass_frame::run_restoring(without, ProgressCallback(), stats, failing_run(without)), std::runtime_error);
  EXPECT_FALSE(same_arrays(without, input));
}
