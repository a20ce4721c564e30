#!/bin/sh
# The short fixed-seed fuzz run of ctest (test fuzz.readers): builds the harnesses into OUT (build.sh),
# then runs every reader RUNS inputs with -seed=1 from a fresh corpus (the seeds and the regression
# files), so a run is repeatable. Exits 77 (ctest: skipped) when clang++-14 is missing.
# Usage: tests/fuzz/ci.sh OUT [RUNS]
set -e
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=$1
runs=${2:-20000}
data=${GAMER_DATA_DIR:-$root/../shared/data}
if ! command -v clang++-14 > /dev/null; then
  echo "fuzz.readers skipped: clang++-14 not found (Debian package clang-14, listed in .ci/packages.txt)"
  exit 77
fi
"$here/build.sh" "$out"
rm -rf "$out/seeds" "$out/ci-corpus"
/usr/bin/python3 "$here/make_seeds.py" "$data" "$out/seeds"
# -max_total_time bounds a reader on a slow machine; -runs ends it on a normal one
options="-seed=1 -runs=$runs -max_total_time=30 -max_len=4096 -rss_limit_mb=2048 -timeout=5"
for r in pdb pqr mmcif mrc tiff npy raw; do
  mkdir -p "$out/ci-corpus/$r" "$here/regressions/$r"
  echo "== $r"
  GAMER_FUZZ_READER=$r "$out/fuzz_readers" $options -artifact_prefix="$out/ci-corpus/$r-" \
    "$out/ci-corpus/$r" "$out/seeds/$r" "$here/regressions/$r"
done
mkdir -p "$out/ci-corpus/io"
echo "== surface readers (fuzz_io)"
"$out/fuzz_io" $options -artifact_prefix="$out/ci-corpus/io-" "$out/ci-corpus/io" "$out/seeds/io"
