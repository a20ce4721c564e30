// TetGen in a forked child process, so that its crashes, exit() calls and memory cannot take the
// caller (Python, Blender) down (tetgen_child.cpp). Internal.
#pragma once

#include <functional>
#include <string>

#include "gamer/tetrahedralization/tetrahedralize.h"
#include "tetrahedralization/tet_plc.h"

namespace gamer {

// Runs TetGen with `switches` on `plc` in a forked child and reads its answer into r. `while_child_runs`
// is called in the caller right after the fork (the geometric checks run there, concurrently with
// TetGen); if it throws, the child is killed. plc is released once the child has its copy.
void run_isolated(Plc& plc, const std::string& switches, const TetOptions& opt, const ProgressCallback& progress,
                  TetResult& r, const std::function<void()>& while_child_runs);

}  // namespace gamer
