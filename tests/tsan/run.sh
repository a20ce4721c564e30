#!/bin/sh
# ThreadSanitizer run of the OpenMP kernels. GCC's libgomp is not built with TSan, so its barriers and
# reductions look like races; this builds the core with clang-14 against LLVM's libomp (Debian
# libomp-14-dev), whose OMPT tool libarcher tells TSan about OpenMP's synchronisation. The drivers
# are the GoogleTest tests that run each kernel with 1 and 2 threads and compare (smoothing, normal
# smoothing, edge flips, coarsening, curvature, quality, intersection search, BVH, contouring,
# molecular surfaces): the target tsan_kernels (tests/CMakeLists.txt). Exits 66 when TSan reports a race.
# Usage: tests/tsan/run.sh [BUILD_DIR] [GTEST_OPTIONS...]   (default build/tsan)
set -e
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${1:-$root/build/tsan}
[ $# -gt 0 ] && shift
data=${GAMER_DATA_DIR:-$root/../shared/data}
archer=/usr/lib/llvm-14/lib/libarcher.so
[ -f "$archer" ] || { echo "tsan: $archer not found (Debian package libomp-14-dev)"; exit 2; }
CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$out" -DGAMER_BUILD_PYTHON=OFF -DGAMER_BUILD_BENCHMARKS=OFF \
  -DGAMER_TSAN_KERNELS=ON -DGAMER_DATA_DIR="$data" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS=-fsanitize=thread -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread > /dev/null
cmake --build "$out" -j2 --target tsan_kernels
OMP_NUM_THREADS=2 OMP_TOOL_LIBRARIES="$archer" ARCHER_OPTIONS=verbose=1 TSAN_OPTIONS="exitcode=66 suppressions=$here/suppressions.txt" \
  GAMER_DATA_DIR="$data" "$out/tests/tsan_kernels" "$@"
