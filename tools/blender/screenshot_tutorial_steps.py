"""The step machinery of the tutorial screenshot scripts (not a test; pytest collects test_*.py only).

A tutorial script builds a Tour: a queue of steps that run one after another from a timer in a real
Blender window (xvfb-run), because panels, menus and the progress bar only draw between timer calls:

    tour = Tour(out_dir)
    tour.call(import_molecule)      # a function run with the 3D viewport as context
    tour.panel(0)                   # only the first GAMer panel open (Surface Mesh Conditioning)
    tour.shot("01-import")          # window screenshot, cropped, saved as out_dir/01-import.png
    tour.start()

The screen is prepared once: the Timeline becomes an Info editor (it lists the operator calls, so
the options of each step are in the picture) and the sidebar's GAMer tab is clicked
(screenshot_common). Each shot is cropped to the left part of the window (3D viewport with
sidebar, Info editor, top bar), which leaves out the Outliner and Properties columns.
"""
import os
import sys
import time
import struct
import traceback
import zlib

import bpy
import numpy as np
from mathutils import Vector

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import screenshot_common as shot  # noqa: E402

# Measured in Blender 3.4 at UI scale 1: a collapsed GAMer panel takes 29 px of the sidebar
# (header and gap), the first header's centre is 14 px below the top of the sidebar.
PANEL_PITCH = 29
FIRST_HEADER = 14
TIMEOUT = 1800            # s: a hung step must not leave Blender running
# The colours of the tutorials' two boundaries: the surface's and the enclosing box's.
SURFACE_COLOUR, BOX_COLOUR = (0.9, 0.35, 0.1, 1.0), (0.15, 0.45, 0.9, 1.0)
# The GAMer panels in their sidebar order (the index Tour.panel takes).
CONDITIONING, QUALITY, MARKING, TETRAHEDRALIZATION = range(4)


def write_png(path, rgb):
    """Writes an (h, w, 3) uint8 array (top row first) as an indexed-colour PNG: colours are
    rounded to 5 bits per channel, the 256 most frequent become the palette and every other colour
    takes its nearest palette entry. Screenshots are mostly flat UI colours and grey shading, so
    this is hard to tell from the original and a quarter to a third of the size of a true-colour
    PNG."""
    h, w, _ = rgb.shape
    coarse = (rgb & 0xF8) | 0x04
    colours, inverse, counts = np.unique(coarse.reshape(-1, 3), axis=0, return_inverse=True,
                                         return_counts=True)
    palette = colours[np.argsort(-counts)[:256]]
    dist = ((colours[:, None, :].astype(np.int32) - palette[None, :, :]) ** 2).sum(axis=2)
    index = dist.argmin(axis=1).astype(np.uint8)[inverse.ravel()].reshape(h, w)
    raw = np.concatenate([np.zeros((h, 1), dtype=np.uint8), index], axis=1).tobytes()

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff))
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 3, 0, 0, 0)) +
                chunk(b"PLTE", palette.astype(np.uint8).tobytes()) +
                chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def read_png(path):
    """(h, w, 3) uint8 array, top row first, of a PNG Blender wrote (loaded through bpy)."""
    img = bpy.data.images.load(path)
    w, h = img.size
    px = np.empty(w * h * 4, dtype=np.float32)
    img.pixels.foreach_get(px)
    bpy.data.images.remove(img)
    return (np.round(px.reshape(h, w, 4)[::-1, :, :3] * 255)).astype(np.uint8)


def region(area, kind):
    return next(r for r in area.regions if r.type == kind)


def events(win, items):
    """Feeds (type, value, x, y, ctrl) events to the window, one per 20 ms (a generator for Tour)."""
    for kind, value, x, y, ctrl in items:
        win.event_simulate(kind, value, x=x, y=y, ctrl=ctrl)
        yield 0.02


def click(x, y, ctrl=False):
    return [('MOUSEMOVE', 'NOTHING', x, y, ctrl), ('LEFTMOUSE', 'PRESS', x, y, ctrl),
            ('LEFTMOUSE', 'RELEASE', x, y, ctrl)]


class Tour:
    """A queue of steps; each is a generator function yielding the seconds to wait before its next
    part (so one step can feed events, wait for a modal operator, ...)."""

    def __init__(self, out_dir, crop_right=True):
        self.out_dir = os.path.abspath(out_dir)
        os.makedirs(self.out_dir, exist_ok=True)
        self.crop_right = crop_right
        self.steps = []
        self.failed = []
        self._started = time.time()

    # --- building the queue -------------------------------------------------------------------
    def step(self, gen_fn):
        self.steps.append(gen_fn)

    def call(self, fn, *args, **kwargs):
        """fn(*args) with window, 3D viewport area and its main region as context."""
        def gen():
            win, area, reg = shot.view3d()
            with bpy.context.temp_override(window=win, area=area, region=reg):
                fn(*args, **kwargs)
            yield 0.3
        self.step(gen)

    def wait(self, seconds):
        def gen():
            yield seconds
        self.step(gen)

    def wait_until(self, condition, timeout=900, poll=1.0):
        def gen():
            t0 = time.time()
            while not condition() and time.time() - t0 < timeout:
                yield poll
        self.step(gen)

    def panel(self, index):
        """Only the index-th GAMer panel open: Ctrl+click on the first header collapses every other
        panel and opens it, a plain click closes it too, then Ctrl+click on the wanted header
        (all headers are stacked at PANEL_PITCH now) opens that one alone."""
        def gen():
            win, area, _ = shot.view3d()
            ui = region(area, 'UI')
            x, top = ui.x + 70, ui.y + ui.height - FIRST_HEADER
            seq = click(x, top, ctrl=True) + click(x, top)
            seq += click(x, top - index * PANEL_PITCH, ctrl=True)
            seq += [('MOUSEMOVE', 'NOTHING', 10, 10, False)]
            yield from events(win, seq)
            yield 0.5
        self.step(gen)

    def scroll(self, wheel_steps):
        """Scrolls the sidebar down by mouse-wheel steps (for the bottom of a long panel)."""
        def gen():
            win, area, _ = shot.view3d()
            ui = region(area, 'UI')
            x, y = ui.x + 70, ui.y + ui.height // 2
            seq = [('MOUSEMOVE', 'NOTHING', x, y, False)]
            seq += [('WHEELDOWNMOUSE', 'PRESS', x, y, False)] * wheel_steps
            seq += [('MOUSEMOVE', 'NOTHING', 10, 10, False)]
            yield from events(win, seq)
            yield 0.5
        self.step(gen)

    def shot(self, name):
        """Redraws, takes the window screenshot and saves it cropped as out_dir/name.png."""
        def gen():
            yield 0.5
            win, area, _ = shot.view3d()
            bpy.ops.wm.redraw_timer(type='DRAW_WIN_SWAP', iterations=1)
            raw = os.path.join(self.out_dir, name + ".raw.png")
            with bpy.context.temp_override(window=win, area=area):
                bpy.ops.screen.screenshot(filepath=raw)
            rgb = read_png(raw)
            os.remove(raw)
            if self.crop_right:
                rgb = rgb[:, :area.x + area.width]
            out = os.path.join(self.out_dir, name + ".png")
            write_png(out, rgb)
            print("SCREENSHOT", out, f"{os.path.getsize(out) // 1024} kB")
        self.step(gen)

    # --- running ------------------------------------------------------------------------------
    def _prepare(self):
        """Timeline -> Info editor (it lists the operator calls of the steps); sidebar shown."""
        win, area, _ = shot.view3d()
        for a in win.screen.areas:
            if a.type == 'DOPESHEET_EDITOR':
                a.type = 'INFO'
        area.spaces.active.show_region_ui = True
        yield 0.5

    def _driver(self):
        yield from self._prepare()
        done = []
        bpy.app.timers.register(shot._click_gamer_tab(lambda: done.append(True)), first_interval=0.1)
        while not done:
            yield 0.5
        for gen_fn in self.steps:
            try:
                yield from gen_fn()
            except Exception:               # keep going: the other pictures are still wanted
                traceback.print_exc()
                self.failed.append(getattr(gen_fn, "__name__", "step"))

    def start(self):
        driver = self._driver()

        def tick():
            if time.time() - self._started > TIMEOUT:
                print("TOUR TIMEOUT")
                bpy.ops.wm.quit_blender()
                return None
            try:
                return next(driver)
            except StopIteration:
                print("TOUR DONE", "failed steps:", self.failed or "none")
                bpy.ops.wm.quit_blender()
                return None
        bpy.app.timers.register(tick, first_interval=1.5)


def start_tutorial():
    """(the Tour into OUT_DIR, INPUT, TET_DIR) of a tutorial script run with the arguments
    OUT_DIR INPUT TET_DIR, the add-on registered."""
    out, source, tet_dir = shot.arguments()[:3]
    shot.start_addon()
    return Tour(out), source, tet_dir


def select_only(*objs, active=None):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    for o in objs:
        o.select_set(True)
    bpy.context.view_layer.objects.active = active or (objs[0] if objs else None)


VIEW_ROTATION = (0.82, 0.42, 0.18, 0.35)   # quaternion: looking down obliquely from +x, -y


def frame(*objs, active=None):
    """Points the 3D view along VIEW_ROTATION at the centre of the objects' world bounding box, at
    a distance that fits the box, and leaves `active` (default objs[0]) as the only selected,
    active object. Call with the 3D viewport as context."""
    bpy.context.view_layer.update()
    corners = np.array([tuple(o.matrix_world @ Vector(c)) for o in objs for c in o.bound_box])
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    r3d = bpy.context.space_data.region_3d
    r3d.view_perspective = 'PERSP'
    r3d.view_rotation = VIEW_ROTATION
    r3d.view_location = Vector((lo + hi) / 2)
    r3d.view_distance = 0.8 * float(np.linalg.norm(hi - lo))
    clip(bpy.context.space_data, r3d.view_distance)
    select_only(active or objs[0])


def clip(space, distance):
    """Clipping range around the viewing distance: Blender's fixed 0.01..1000 cuts off cell
    meshes in nm, and a far larger range leaves the depth buffer too coarse to draw the mesh."""
    space.clip_start = distance / 1000.0
    space.clip_end = distance * 100.0


def wireframe_look(space):
    """Solid shading with every edge drawn, so the triangles (and their quality) show."""
    space.shading.type = 'SOLID'
    space.shading.show_xray = False
    space.overlay.show_wireframes = True
    space.overlay.wireframe_threshold = 1.0
    space.overlay.wireframe_opacity = 0.6


# --- scene actions shared by the tutorials (call them through Tour.call) ----------------------

def empty_scene():
    """No startup objects, instant view changes, the wireframe look."""
    bpy.context.preferences.view.smooth_view = 0
    for obj in list(bpy.data.objects):                # the startup cube, camera and light
        bpy.data.objects.remove(obj)
    wireframe_look(bpy.context.space_data)


def open_import_menu():
    """File > Import, opened at the top left (a menu opens under the mouse)."""
    win = bpy.context.window
    win.event_simulate('MOUSEMOVE', 'NOTHING', x=40, y=win.height - 40)
    bpy.ops.wm.call_menu(name="TOPBAR_MT_file_import")


def close_menu():
    win = bpy.context.window
    win.event_simulate('ESC', 'PRESS', x=150, y=win.height - 40)
    win.event_simulate('ESC', 'RELEASE', x=150, y=win.height - 40)


def check_mesh(obj):
    """Mesh Quality: Check Topology, then Run All Checks of Quality Checks."""
    select_only(obj)
    bpy.ops.gamer.check_topology()
    bpy.ops.gamer.quality_check(check='ALL')


def enclosing_box(obj, margin, edge_length, marker, boundary_name):
    """Add Enclosing Domain around obj: a box, relative margin, the given edge length and marker;
    its boundary renamed; drawn as wire and framed with obj inside. Returns the box."""
    if obj.mode != 'OBJECT':
        bpy.ops.object.mode_set(mode='OBJECT')
    select_only(obj)
    bpy.ops.gamer.add_enclosing_domain(shape='BOX', relative=True, margin=margin,
                                      edge_length=edge_length, auto_marker=False, marker=marker)
    box = bpy.context.active_object
    box.display_type = 'WIRE'
    box.gamer.boundaries[0].name = boundary_name
    # Only edges between faces at an angle are drawn from now on: the box shows as its outline
    # (its flat faces' thousands of edges would hide what is inside), curved surfaces keep theirs.
    bpy.context.space_data.overlay.wireframe_threshold = 0.9
    frame(box, obj, active=box)
    return box


def mark_all_faces(obj, name, marker, colour):
    """Boundary Marking: + (a new boundary), its name, marker value and colour, then in Edit Mode
    select all faces, Assign, Show Marker Colours, and deselect all (the selection colour would
    hide the marker colours). Leaves obj in Edit Mode."""
    select_only(obj)
    bpy.ops.gamer.boundary_add()
    b = obj.gamer.boundaries[-1]
    b.name, b.marker, b.color = name, marker, colour
    bpy.ops.object.mode_set(mode='EDIT')
    bpy.ops.mesh.select_all(action='SELECT')
    bpy.ops.gamer.boundary_assign()
    bpy.ops.gamer.show_marker_colors()
    bpy.ops.mesh.select_all(action='DESELECT')


def add_domains(outer, hole):
    """Both objects selected, + (Add Selected) in the domain list, the inner one made a hole and
    highlighted in the list."""
    if bpy.context.object is not None and bpy.context.object.mode != 'OBJECT':
        bpy.ops.object.mode_set(mode='OBJECT')
    select_only(outer, hole, active=outer)
    bpy.ops.gamer.domain_add_selected()
    hole.gamer.domain.is_hole = True
    bpy.context.scene.gamer.active_domain_index = bpy.data.objects.find(hole.name)
    select_only(hole)


def tet_settings(folder, name, formats):
    """Export box of the Tetrahedralization panel: the format checkboxes (property names of
    Scene.gamer.tet), folder and name."""
    tet = bpy.context.scene.gamer.tet
    for prop in ("write_dolfin", "write_xdmf", "write_vtu", "write_gmsh", "write_tetgen",
                 "write_comsol", "write_mcell"):
        setattr(tet, prop, prop in formats)
    tet.output_dir = os.path.abspath(folder)
    tet.file_name = name


def queue_tetrahedralize(tour, running_shot, done_shot):
    """Queues the Tetrahedralize button with a screenshot while TetGen runs (unless running_shot
    is None: the protein's run ends before a software-OpenGL redraw of its scene does) and one of
    the status line afterwards (the sidebar scrolled to the bottom of the Tetrahedralization
    panel)."""
    tour.call(start_tetrahedralize)
    if running_shot is not None:
        tour.wait(1.0)
        tour.scroll(8)
        tour.shot(running_shot)
    tour.wait_until(tetrahedralize_finished, timeout=1200)
    tour.wait(1.0)
    tour.scroll(8)
    tour.shot(done_shot)


def start_tetrahedralize():
    """The Tetrahedralize button: the modal run (worker thread, progress, Esc cancels)."""
    from blendgamer import tet_ops
    tet_ops.last_result = None
    bpy.ops.gamer.tetrahedralize('INVOKE_DEFAULT')


def tetrahedralize_finished():
    from blendgamer import tet_ops
    return tet_ops.last_result is not None or bpy.context.scene.gamer.tet.status_error


def show_result(hide, boundaries):
    """Hides the input objects, names the markers of the loaded boundary faces of the result with
    boundaries ((name, marker, colour), ...; + in Boundary Marking, then the value typed in: faces
    that already carry a value take the new boundary's colour), shows the colours in X-ray (so the
    inner surface shows through the outer one) and frames the result, active but not selected
    (the selection colour would cover the marker colours)."""
    from blendgamer import tet_ops
    result = bpy.data.objects[tet_ops.last_result["object"]]
    for obj in hide:
        obj.hide_set(True)
    select_only(result)
    for name, marker, colour in boundaries:
        bpy.ops.gamer.boundary_add()
        b = result.gamer.boundaries[-1]
        b.name, b.marker, b.color = name, marker, colour
    bpy.ops.gamer.show_marker_colors()
    frame(result)
    result.select_set(False)
    bpy.context.space_data.shading.show_xray = True
    bpy.context.space_data.shading.xray_alpha = 0.5
