#!/bin/sh
# Builds the libFuzzer harnesses (build.sh; clang-14) and runs fuzz_io, the surface readers with their
# write -> read round trips, for SECONDS (default 60) on seeds made from the small test meshes
# (make_seeds.py). The molecule and volume readers: run_readers.sh.
# Usage: tests/fuzz/run.sh [SECONDS] [BUILD_DIR]
set -e
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
secs=${1:-60}
out=${2:-$root/build/fuzz}
data=${GAMER_DATA_DIR:-$root/../shared/data}
"$here/build.sh" "$out"
rm -rf "$out/seeds"
/usr/bin/python3 "$here/make_seeds.py" "$data" "$out/seeds"
mkdir -p "$out/corpus/io"
"$out/fuzz_io" -max_total_time="$secs" -max_len=8192 -rss_limit_mb=2048 -timeout=5 "$out/corpus/io" "$out/seeds/io"
