#pragma once
// The chunk of the dynamic schedules of the loops over every vertex or face.
#include <cstdint>

namespace gamer {

// A static schedule gives each thread the same share up front, so when another process holds one
// of the cores, the thread there finishes its share at half speed or less and the other waits for
// it: smoothing took 0.59 s on 2 threads against 0.30 s on 1 (issue 21). Dynamic chunks let the
// thread that runs take the work the other cannot; results do not change, every element is written
// by one iteration whichever thread runs it. 2,048 elements are some tens of microseconds of work,
// far more than taking a chunk costs.
constexpr std::int64_t kBusyCoreChunk = 2048;

}  // namespace gamer
