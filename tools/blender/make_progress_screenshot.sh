#!/bin/sh
# Regenerates docs/images/conditioning-progress.png: a modal Smooth (60 iterations on an 81,920-face
# noisy sphere) in a real Blender window under xvfb-run, the status bar showing its progress; the
# run is then cancelled with Esc (xdotool). Needs the Debian packages xvfb and xdotool and a
# pygamer build on PYTHONPATH (default build/python).
# Usage: tools/blender/make_progress_screenshot.sh [OUT.png]
set -eu
SRC=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${1:-$SRC/docs/images/conditioning-progress.png}
export PYTHONPATH=${PYTHONPATH:-$SRC/build/python} GAMER_SOURCE_DIR=$SRC
JSON=$(mktemp --suffix=.json)
xvfb-run -a -s "-screen 0 1280x800x24" blender --factory-startup \
  -P "$SRC/tools/blender/live_window.py" -- smooth_cancel "$JSON" "$OUT" > /dev/null
grep -q '"errors": \[\]' "$JSON" && echo "SCREENSHOT $OUT"
rm -f "$JSON"
