#!/bin/sh
# Regenerates the pictures of docs/tutorial-protein.md, docs/tutorial-cell.md and
# docs/conditioning-guide.md: Blender in a virtual X server (xvfb-run, Debian package xvfb) runs
# the real operators (tools/blender/screenshot_tutorial_*.py) and saves one screenshot per step
# (the conditioning run also prints the numbers of the guide's tables as "TABLE" lines, and every run
# the operators' Info/Warning reports the docs' transcripts are copied from). Exits 1, naming the
# log, when a step of a tour failed: its pictures are then wrong (git checkout restores them).
# Needs a pygamer build on PYTHONPATH (default build/python). On a loaded 2-core machine each
# tutorial takes several minutes (software OpenGL).
# Usage: tools/blender/make_tutorial_screenshots.sh [protein|cell|conditioning ...]   (default: all)
set -eu
SRC=$(cd "$(dirname "$0")/../.." && pwd)
export PYTHONPATH=${PYTHONPATH:-$SRC/build/python} GAMER_SOURCE_DIR=$SRC
DATA=${GAMER_DATA_DIR:-$SRC/../shared/data}  # as tests/CMakeLists.txt
TMP=${TMPDIR:-/tmp}
for which in ${*:-protein cell conditioning}; do
  case $which in
    protein) args="$SRC/docs/images/tutorial-protein $SRC/docs/examples/data/2jho.pdb $TMP/gamer-tutorial-protein" ;;
    cell) args="$SRC/docs/images/tutorial-cell $SRC/docs/examples/data/single-TT.off $TMP/gamer-tutorial-cell" ;;
    conditioning) args="$SRC/docs/images/conditioning $DATA/cell_meshes/d001_dendrite.obj" ;;
    *) echo "unknown picture set '$which' (protein, cell or conditioning)" >&2; exit 2 ;;
  esac
  log=$(mktemp)
  # shellcheck disable=SC2086
  xvfb-run -a -s "-screen 0 1280x1080x24" blender --factory-startup --enable-event-simulate \
    -P "$SRC/tools/blender/screenshot_tutorial_$which.py" -- $args > "$log" 2>&1 || true
  grep -E "SCREENSHOT|TOUR|TABLE|^Info: |^Warning: |Error|error" "$log" | grep -v "Draw window" || true  # Info: the transcripts
  # A failed step still leaves a (wrong) picture behind: say so, with a status git-checkout can act on.
  if ! grep -q "TOUR DONE failed steps: none" "$log"; then
    echo "$which: the tour did not finish cleanly (whole log: $log); restore the pictures with git checkout" >&2
    exit 1
  fi
  rm -f "$log"
done
