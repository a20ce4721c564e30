#!/bin/sh
# Regenerates docs/images/addon-sidebar.png: Blender in a virtual X server (xvfb-run, Debian
# package xvfb) with a simulated mouse click on the GAMer tab of the sidebar.
# Needs a pygamer build on PYTHONPATH (default build/python).
# Usage: tools/blender/make_screenshot.sh [OUT.png]
set -eu
SRC=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${1:-$SRC/docs/images/addon-sidebar.png}
export PYTHONPATH=${PYTHONPATH:-$SRC/build/python} GAMER_SOURCE_DIR=$SRC
xvfb-run -a -s "-screen 0 1400x1450x24" blender --factory-startup --enable-event-simulate \
  -P "$SRC/tools/blender/screenshot_sidebar.py" -- "$OUT" | grep SCREENSHOT
