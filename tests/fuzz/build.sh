#!/bin/sh
# Builds the libFuzzer harnesses fuzz_io (surface readers) and fuzz_readers (molecule and volume
# readers) into OUT with clang-14 (Debian package clang-14), under ASan and UBSan.
# Usage: tests/fuzz/build.sh OUT
set -e
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=$1
mkdir -p "$out/obj"
flags="-std=c++17 -O1 -g -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
       -I $root/core/include -I $root/core/src -I /usr/include/eigen3 -I $here"
src=$root/core/src
sources="$(ls "$src"/io/*.cpp) $src/molecules/molecule_pdb.cpp $src/molecules/molecule_pqr.cpp
         $src/molecules/molecule_mmcif.cpp $src/molecules/molecule_radii.cpp $src/volumes/volume_mrc.cpp
         $src/volumes/volume_tiff.cpp $src/volumes/volume_npy_raw.cpp $here/checked_readers.cpp
         $here/fuzz_io.cpp $here/fuzz_readers.cpp"
# two compilers at a time (the machines have 2 cores)
echo $sources | tr ' ' '\n' | xargs -P 2 -I{} sh -c \
  'clang++-14 '"$(echo $flags)"' -c "$1" -o "$2/obj/$(basename "$1" .cpp).o"' _ {} "$out"
objs=$(ls "$out"/obj/*.o | grep -v -e /fuzz_io.o -e /fuzz_readers.o)
clang++-14 -fsanitize=fuzzer,address,undefined $objs "$out/obj/fuzz_io.o" -o "$out/fuzz_io"
clang++-14 -fsanitize=fuzzer,address,undefined $objs "$out/obj/fuzz_readers.o" -o "$out/fuzz_readers"
