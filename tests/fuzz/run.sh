#!/bin/sh
# Builds the libFuzzer harness with clang (Debian package clang-14) and runs it for SECONDS (default 60)
# on seeds made from the small test meshes. Usage: tests/fuzz/run.sh [SECONDS] [BUILD_DIR]
set -e
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
secs=${1:-60}
out=${2:-$root/build/fuzz}
data=${GAMER_DATA_DIR:-$root/../shared/data}
mkdir -p "$out/corpus"
clang++-14 -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I "$root/core/include" -I /usr/include/eigen3 \
  "$root"/core/src/io_*.cpp "$here/fuzz_io.cpp" -o "$out/fuzz_io"
i=0
for f in "$data"/test_meshes/gamer_small/*.off "$data"/test_meshes/defects/*.obj "$data"/test_meshes/defects/*.off \
         "$data"/test_meshes/defects/trimesh_shared.stl "$data"/test_meshes/defects/trimesh_multibody.stl; do
  [ -f "$f" ] || continue
  case "$f" in *.off) b='\000';; *.obj) b='\001';; *.ply) b='\002';; *) b='\003';; esac
  { printf "$b"; cat "$f"; } > "$out/corpus/seed_$i"
  i=$((i + 1))
done
"$out/fuzz_io" -max_total_time="$secs" -max_len=8192 -rss_limit_mb=2048 -timeout=5 "$out/corpus"
