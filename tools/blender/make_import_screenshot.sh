#!/bin/sh
# Regenerates docs/images/import-molecule.png: 2JHO imported with File > Import > Molecule as GAMer
# surface (SES, 0.5 A) plus Add Enclosing Domain, in Blender under a virtual X server (xvfb-run,
# Debian package xvfb).
# Usage: tools/blender/make_import_screenshot.sh [OUT.png] [PDB]
set -eu
SRC=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${1:-$SRC/docs/images/import-molecule.png}
PDB=${2:-${GAMER_DATA_DIR:-$SRC/../shared/data}/proteins/2jho.pdb}
export PYTHONPATH=${PYTHONPATH:-$SRC/build/python} GAMER_SOURCE_DIR=$SRC
xvfb-run -a -s "-screen 0 1280x800x24" blender --factory-startup \
  -P "$SRC/tools/blender/screenshot_import.py" -- "$OUT" "$PDB" | grep SCREENSHOT
