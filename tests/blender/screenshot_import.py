"""Opens File > Import > Molecule as GAMer surface in a real Blender window and saves a screenshot
of the import dialog (for docs/images/import-molecule.png). Not a test: make_import_screenshot.sh
runs it in a virtual X server (xvfb-run):

    blender --factory-startup -P screenshot_import.py -- OUT.png PDB
"""
import os
import sys

import bpy

argv = sys.argv[sys.argv.index("--") + 1:]
OUT, PDB = argv[0], argv[1]
SRC = os.environ.get("GAMER_SOURCE_DIR") or os.path.dirname(
    os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, SRC)
import blendgamer  # noqa: E402

blendgamer.register()
prefs = bpy.context.preferences
prefs.view.show_splash = False
prefs.view.filebrowser_display_type = 'SCREEN'     # the browser fills the main window


def open_dialog():
    win = bpy.context.window_manager.windows[0]
    area = max(win.screen.areas, key=lambda a: a.width * a.height)
    with bpy.context.temp_override(window=win, area=area):
        bpy.ops.import_scene.gamer_molecule('INVOKE_DEFAULT', filepath=PDB)
    return None


def shoot():
    win = bpy.context.window_manager.windows[-1]
    area = max(win.screen.areas, key=lambda a: a.width * a.height)
    with bpy.context.temp_override(window=win, area=area):
        bpy.ops.screen.screenshot(filepath=OUT)
    print("SCREENSHOT", OUT)
    bpy.ops.wm.quit_blender()
    return None


bpy.app.timers.register(open_dialog, first_interval=1.0)
bpy.app.timers.register(shoot, first_interval=3.5)
