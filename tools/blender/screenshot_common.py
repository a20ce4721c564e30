"""What the screenshot scripts share (not a test): the add-on from the source tree in a real
Blender window, the main 3D viewport, a click on the sidebar's GAMer tab, and the screenshot.

A script imports it from its own folder, registers its scene set-up and calls run():

    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import screenshot_common as shot
    shot.run(setup, out=shot.arguments()[0])
"""
import os
import sys
import tempfile

import bpy

SOURCE = os.environ.get("GAMER_SOURCE_DIR") or os.path.dirname(
    os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def arguments():
    """The script's own arguments (after --)."""
    return sys.argv[sys.argv.index("--") + 1:]


def fold_panels_above_tetrahedralization():
    """Starts the GAMer panels above Tetrahedralization collapsed (as a user would fold them), so
    the whole Tetrahedralization panel fits on screen. Call before start_addon()."""
    if SOURCE not in sys.path:
        sys.path.insert(0, SOURCE)
    from blendgamer import panels
    for cls in (panels.GAMER_PT_surface_conditioning, panels.GAMER_PT_mesh_quality,
                panels.GAMER_PT_boundary_marking):
        cls.bl_options = {'DEFAULT_CLOSED'}


def start_addon():
    """Registers blendgamer from the source tree; returns the package."""
    if SOURCE not in sys.path:
        sys.path.insert(0, SOURCE)
    import blendgamer
    blendgamer.register()
    bpy.context.preferences.view.show_splash = False   # the splash would swallow the events
    return blendgamer


def view3d():
    """(window, the largest 3D viewport area, its WINDOW region)."""
    win = bpy.context.window_manager.windows[0]
    area = max((a for a in win.screen.areas if a.type == 'VIEW_3D'), key=lambda a: a.width * a.height)
    return win, area, next(r for r in area.regions if r.type == 'WINDOW')


def sidebar_view():
    """(window, the main 3D viewport) with the viewport's sidebar shown, where a set-up works."""
    win, area, _ = view3d()
    area.spaces.active.show_region_ui = True
    return win, area


def sphere_for_cube(name, subdivisions, radius, location=(0.0, 0.0, 0.0)):
    """Removes the factory-startup cube and adds an ico sphere named `name` (then active);
    returns the sphere. Call it inside a temp_override of the viewport."""
    bpy.data.objects.remove(bpy.data.objects["Cube"])
    return ico_sphere(name, subdivisions, radius, location)


def ico_sphere(name, subdivisions, radius, location=(0.0, 0.0, 0.0)):
    """An ico sphere named `name`, the active object."""
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=subdivisions, radius=radius, location=location)
    obj = bpy.context.active_object
    obj.name = name
    return obj


def cell_with_organelle(cell, organelle, organelle_volume):
    """cell and organelle as the two domains of a cell (the organelle region 2 with the volume
    constraint organelle_volume), written to a temporary folder as 'cell'; returns Scene.gamer.tet."""
    for o in (cell, organelle):
        o.select_set(True)
    bpy.ops.gamer.domain_add_selected()
    d = organelle.gamer.domain
    d.region_marker, d.use_volume_constraint, d.volume_constraint = 2, True, organelle_volume
    tet = bpy.context.scene.gamer.tet
    tet.output_dir, tet.file_name = tempfile.mkdtemp(prefix="cell_"), "cell"
    return tet


def _simulate(win, events, then):
    """Feeds (type, value, x, y) events to the window (needs --enable-event-simulate), then `then`."""
    def step():
        if not events:
            bpy.app.timers.register(then, first_interval=1.0)
            return None
        kind, value, x, y = events.pop(0)
        win.event_simulate(kind, value, x=x, y=y)
        return 0.02
    return step


def _click_gamer_tab(then, scroll=0):
    """Selects the GAMer tab: Blender 3.4 has no Python API for the active sidebar tab. The tabs
    (Item, Tool, View, GAMer) stack down the sidebar's right edge with GAMer last, so clicking down
    that column every 8 px leaves GAMer active (clicks below the tabs do nothing). Window
    coordinates count from the bottom left. Then `scroll` turns of the mouse wheel over the
    sidebar scroll it down, as a user does to reach a panel at the bottom."""
    def drive():
        win, area, _ = view3d()
        area.spaces.active.show_region_ui = True
        ui = next(r for r in area.regions if r.type == 'UI')
        x, top = ui.x + ui.width - 9, ui.y + ui.height
        events = []
        for dy in range(60, 330, 8):
            events += [('MOUSEMOVE', 'NOTHING', x, top - dy), ('LEFTMOUSE', 'PRESS', x, top - dy),
                       ('LEFTMOUSE', 'RELEASE', x, top - dy)]
        middle = (ui.x + ui.width // 2, ui.y + ui.height // 2)
        events += [('MOUSEMOVE', 'NOTHING', *middle)]
        events += [('WHEELDOWNMOUSE', 'PRESS', *middle)] * scroll
        events += [('MOUSEMOVE', 'NOTHING', 10, 10)]
        bpy.app.timers.register(_simulate(win, events, then), first_interval=0.2)
        return None
    return drive


def _shoot(out):
    def shoot():
        win, area, _ = view3d()
        with bpy.context.temp_override(window=win, area=area):
            bpy.ops.screen.screenshot(filepath=out)
        print("SCREENSHOT", out)
        bpy.ops.wm.quit_blender()
        return None
    return shoot


def run(setup, out, gamer_tab=True, sidebar_scroll=0):
    """Runs setup() once the window exists, opens the GAMer tab (unless gamer_tab is False) and
    scrolls the sidebar down by sidebar_scroll wheel turns, then saves the screenshot to out and
    quits."""
    shoot = _shoot(os.path.abspath(out))
    bpy.app.timers.register(setup, first_interval=1.0)
    bpy.app.timers.register(_click_gamer_tab(shoot, sidebar_scroll) if gamer_tab else shoot,
                            first_interval=2.5 if gamer_tab else 5.0)
