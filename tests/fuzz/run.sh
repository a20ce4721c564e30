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
         "$data"/test_meshes/defects/trimesh_shared.stl "$data"/test_meshes/defects/trimesh_multibody.stl \
         "$data"/cell_meshes/neuropil_mesh_tools/meshalyzer_bad1.mesh "$data"/cell_meshes/neuropil_mesh_tools/meshalyzer_example1.mesh \
         "$data"/cell_meshes/neuropil_mesh_tools/meshheal_a023.mesh; do
  [ -f "$f" ] || continue
  case "$f" in *.off) b='\000';; *.obj) b='\001';; *.ply) b='\002';; *.mesh) b='\004';; *) b='\003';; esac
  { printf "$b"; cat "$f"; } > "$out/corpus/seed_$i"
  i=$((i + 1))
done
# a small VTK seed (the shared VTK files are large): ASCII POLYDATA with a strip and cell markers
printf '\005# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\nPOINTS 5 float\n0 0 0 1 0 0 1 1 0 0 1 0 2 2 2\nVERTICES 1 2\n1 4\nPOLYGONS 2 9\n4 0 1 2 3\n3 0 2 4\nTRIANGLE_STRIPS 1 6\n5 0 1 4 2 3\nPOINT_DATA 5\nSCALARS s float\nLOOKUP_TABLE default\n1 2 3 4 5\nCELL_DATA 4\nSCALARS marker int 1\nLOOKUP_TABLE default\n9 5 6 7\n' > "$out/corpus/seed_vtk"
"$out/fuzz_io" -max_total_time="$secs" -max_len=8192 -rss_limit_mb=2048 -timeout=5 "$out/corpus"
