#!/bin/sh
# Regenerates docs/images/tet-cutaway-dihedral.png and tet-cutaway-region.png: Blender in a virtual
# X server (xvfb-run, Debian package xvfb) runs Tetrahedralize with Cut-Away After Run, turns the
# cut plane and lets the live update cut again (tools/blender/screenshot_tet_cutaway.py; its CUT
# line shows the cut followed the plane). Needs a pygamer build on PYTHONPATH (default
# build/python). On a loaded 2-core machine each picture takes a few minutes (software OpenGL).
# Usage: tools/blender/make_cutaway_screenshots.sh
set -eu
SRC=$(cd "$(dirname "$0")/../.." && pwd)
export PYTHONPATH=${PYTHONPATH:-$SRC/build/python} GAMER_SOURCE_DIR=$SRC
for mode in MIN_DIHEDRAL REGION; do
  case $mode in
    MIN_DIHEDRAL) out=$SRC/docs/images/tet-cutaway-dihedral.png ;;
    REGION) out=$SRC/docs/images/tet-cutaway-region.png ;;
  esac
  xvfb-run -a -s "-screen 0 1400x1900x24" blender --factory-startup --enable-event-simulate \
    -P "$SRC/tools/blender/screenshot_tet_cutaway.py" -- "$out" $mode | grep -E "SCREENSHOT|CUT|Error|error"
done
