#!/bin/sh
# Fuzzes the molecule and volume readers, one after the other: builds the harnesses (build.sh), writes
# the seeds (make_seeds.py), then runs fuzz_readers on each reader with the libFuzzer options given,
# starting from the seeds and the reader's regression files. The corpus grows in OUT/corpus/<reader>,
# crashes go to OUT/artifacts/<reader>/ (keep them as tests/fuzz/regressions/<reader>/<what>).
# Usage: tests/fuzz/run_readers.sh OUT "READERS" LIBFUZZER_OPTIONS...
#   e.g. nice -n 10 tests/fuzz/run_readers.sh build/fuzz "pdb pqr mmcif mrc tiff npy raw" -runs=1000000
set -e
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=$1
readers=$2
shift 2
data=${GAMER_DATA_DIR:-$root/../shared/data}
"$here/build.sh" "$out"
rm -rf "$out/seeds"
/usr/bin/python3 "$here/make_seeds.py" "$data" "$out/seeds"
for r in $readers; do
  mkdir -p "$out/corpus/$r" "$out/artifacts/$r" "$here/regressions/$r"
  echo "== $r"
  GAMER_FUZZ_READER=$r "$out/fuzz_readers" -max_len=4096 -rss_limit_mb=2048 -timeout=5 \
    -artifact_prefix="$out/artifacts/$r/" "$@" "$out/corpus/$r" "$out/seeds/$r" "$here/regressions/$r"
done
