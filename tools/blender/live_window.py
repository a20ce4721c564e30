"""Modal runs of the GAMer operators in a real Blender window, Esc sent as a real key press.

Not collected by pytest inside Blender: tests/python/test_blender_live_window.py starts it as

    xvfb-run -a -s "-screen 0 1280x800x24" blender --factory-startup -P live_window.py -- \
        SCENARIO OUT.json [SCREENSHOT.png]

SCENARIO is smooth_cancel, tet_cancel, smooth_finish, smooth_redo_panel or smooth_file_load. The script builds the scene, invokes the
operator with INVOKE_DEFAULT (as the panel button does) from a timer with a window / area / region
override, waits until the worker thread reports progress, then (for *_cancel) presses Esc with
xdotool (XTEST: the key goes through X and Blender's GHOST like a user's), waits for the modal run
to end and writes what it saw to OUT.json; the test asserts on that. With SCREENSHOT it also saves
the window while the progress shows in the status bar.
"""
import hashlib
import json
import os
import subprocess
import sys
import time

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import screenshot_common as shot  # noqa: E402

SCENARIO, OUT = shot.arguments()[:2]
SCREENSHOT = shot.arguments()[2] if len(shot.arguments()) > 2 else None
TIME_LIMIT = 60.0  # seconds; the script gives up (and says so in OUT) after this

result = {"scenario": SCENARIO, "modal_results": [], "errors": []}
started = time.monotonic()


def finish():
    result["seconds"] = round(time.monotonic() - started, 2)
    with open(OUT, "w") as f:
        json.dump(result, f, indent=1)
    bpy.ops.wm.quit_blender()


def watchdog():
    """Whatever went wrong (even in a timer that died), Blender does not stay open."""
    result["errors"].append(f"watchdog: no result after {TIME_LIMIT + 20} s")
    finish()


bpy.app.timers.register(watchdog, first_interval=TIME_LIMIT + 20, persistent=True)
try:
    shot.start_addon()
    from blendgamer import _pygamer, mesh_io, smooth_ops, tet_ops  # noqa: E402
    pygamer = _pygamer.load()
except Exception as exc:  # noqa: B902 - e.g. pygamer not on PYTHONPATH: say so, quit
    result["errors"].append(f"start: {type(exc).__name__}: {exc}")
    finish()


def record_modal(cls):
    """Wraps cls.modal so the JSON gets every value it returned and the running job."""
    original = cls.modal

    def modal(self, context, event):
        result["job_seen"] = True
        state["job"] = self._job or state.get("job")
        out = original(self, context, event)
        result["modal_results"].append(sorted(out))
        return out
    cls.modal = modal


def mesh_state(obj):
    """sha256 of the vertex coordinates, face corners and face markers, and the counts."""
    me = obj.data
    co = np.empty(3 * len(me.vertices), dtype=np.float32)
    me.vertices.foreach_get("co", co)
    loops = np.empty(len(me.loops), dtype=np.int32)
    me.loops.foreach_get("vertex_index", loops)
    markers = mesh_io.read_markers(me)
    digest = hashlib.sha256(co.tobytes() + loops.tobytes() + np.asarray(markers, np.int32).tobytes())
    return {"sha256": digest.hexdigest(), "vertices": len(me.vertices), "faces": len(me.polygons),
            "marker_counts": {str(k): int(v) for k, v in zip(*np.unique(markers, return_counts=True))}}


def noisy_sphere(subdivisions, name="sphere"):
    """Blender's icosphere (radius 1) with 3 % radial noise and markers 7 (z > 0.2) / 3."""
    win, area, region = shot.view3d()
    with bpy.context.temp_override(window=win, area=area, region=region):
        bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=subdivisions, radius=1.0)
    obj = bpy.context.active_object
    obj.name = name
    a = mesh_io.read_mesh(obj)
    rng = np.random.default_rng(7)
    V = a.vertices * (1 + 0.03 * rng.standard_normal((len(a.vertices), 1)))
    z = V[a.faces].mean(axis=1)[:, 2]
    mesh_io.write_mesh(obj, V, a.faces, np.where(z > 0.2, 7, 3).astype(np.int32))
    return obj


def override():
    win, area, region = shot.view3d()
    return bpy.context.temp_override(window=win, area=area, region=region, screen=win.screen)


def press_escape():
    """A real key press: pointer into the window (X focus follows it), then Escape via XTEST."""
    win = bpy.context.window_manager.windows[0]
    subprocess.run(["xdotool", "mousemove", str(win.width // 2), str(win.height // 2),
                    "sleep", "0.1", "key", "Escape"], check=True, timeout=10)
    result["escape_sent_at_fraction"] = state["job"].fraction


state = {}


def wait_then(condition, then, interval=0.1):
    """Calls then() once condition() holds (a timer that survives loading a file); gives up
    after TIME_LIMIT."""
    def step():
        try:
            if condition():
                then()
                return None
        except Exception as exc:  # noqa: B902 - written to the JSON for the test to show
            result["errors"].append(f"{type(exc).__name__}: {exc}")
            finish()
            return None
        if time.monotonic() - started > TIME_LIMIT:
            result["errors"].append(f"gave up after {TIME_LIMIT} s")
            finish()
            return None
        return interval
    bpy.app.timers.register(step, first_interval=interval, persistent=True)


def running():
    """The worker has reported progress (so pygamer is inside its loop); for a screenshot, a
    third of the run, so the bar shows."""
    job = state.get("job")
    return job is not None and job.fraction > (0.3 if SCREENSHOT else 0.0)


def modal_ended():
    return bool(result["modal_results"]) and result["modal_results"][-1] != ["RUNNING_MODAL"]


def screenshot_and_escape():
    job = state["job"]
    result["status_line"] = job.status_line()
    result["status_bar_replaced"] = hasattr(bpy.types.STATUSBAR_HT_header, "_draw_orig") and \
        bpy.types.STATUSBAR_HT_header.draw is not bpy.types.STATUSBAR_HT_header._draw_orig
    if SCREENSHOT:
        for area in bpy.context.window_manager.windows[0].screen.areas:
            area.tag_redraw()
        win, area, _ = shot.view3d()
        with bpy.context.temp_override(window=win, area=area):
            bpy.ops.screen.screenshot(filepath=SCREENSHOT)
    press_escape()


def child_processes():
    """Command lines of the processes whose parent is this Blender."""
    me, out = str(os.getpid()), []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            with open(f"/proc/{pid}/stat") as f:
                parent = f.read().rsplit(")", 1)[1].split()[1]
            if parent == me:
                with open(f"/proc/{pid}/cmdline", "rb") as f:
                    out.append(f.read().replace(b"\0", b" ").decode(errors="replace").strip())
        except OSError:  # the process ended meanwhile
            continue
    return out


def status_bar_restored():
    header = bpy.types.STATUSBAR_HT_header
    return header.draw is getattr(header, "_draw_orig", header.draw)


# ---- scenarios -----------------------------------------------------------------------------

def smooth_cancel():
    if SCREENSHOT:  # only the sphere, filling the view
        for o in list(bpy.data.objects):
            bpy.data.objects.remove(o)
    obj = noisy_sphere(7 if SCREENSHOT else 6)   # 81,920 / 20,480 faces
    result["before"] = mesh_state(obj)
    record_modal(smooth_ops.GAMER_OT_smooth_surface)
    with override():
        if SCREENSHOT:
            bpy.ops.view3d.view_selected()
        iterations = 60 if SCREENSHOT else 1000
        result["invoke"] = sorted(bpy.ops.gamer.smooth_surface('INVOKE_DEFAULT', iterations=iterations))

    def done():
        result["after"] = mesh_state(obj)
        result["status_bar_restored"] = status_bar_restored()
        result["last_operator"] = bpy.context.window_manager.operators[-1].bl_idname \
            if bpy.context.window_manager.operators else None
        finish()
    wait_then(running, lambda: (screenshot_and_escape(), wait_then(modal_ended, done)))


def tet_cancel(tmp=os.path.dirname(os.path.abspath(OUT))):
    obj = noisy_sphere(5, "cell")
    obj.gamer.domain.is_domain = True
    tet = bpy.context.scene.gamer.tet
    tet.use_max_volume, tet.max_volume = True, 2e-6   # millions of tets: TetGen needs many seconds
    tet.output_dir, tet.file_name, tet.load_result = os.path.join(tmp, "tet_out"), "cell", True
    result["tet_formats"] = tet_ops.chosen_formats(tet)
    result["before"] = mesh_state(obj)
    result["objects_before"] = sorted(o.name for o in bpy.data.objects)
    result["collections_before"] = sorted(c.name for c in bpy.data.collections)
    record_modal(tet_ops.GAMER_OT_tetrahedralize)
    with override():
        result["invoke"] = sorted(bpy.ops.gamer.tetrahedralize('INVOKE_DEFAULT'))

    def tetgen_running():  # TetGen started (the core reports 0.1) and has run for a second
        job = state.get("job")
        if job is None or job.fraction < 0.1:
            return False
        return time.monotonic() - state.setdefault("tetgen_seen", time.monotonic()) > 1.0

    def done():
        result["after"] = mesh_state(obj)
        result["objects_after"] = sorted(o.name for o in bpy.data.objects)
        result["collections_after"] = sorted(c.name for c in bpy.data.collections)
        result["status"], result["status_error"] = tet.status, tet.status_error
        result["files"] = sorted(os.listdir(tet.output_dir)) if os.path.isdir(tet.output_dir) else []
        result["status_bar_restored"] = status_bar_restored()
        result["child_processes"] = child_processes()  # TetGen's child was stopped
        finish()
    wait_then(tetgen_running, lambda: (screenshot_and_escape(), wait_then(modal_ended, done)))


def smooth_file_load():
    """Loading a file while a modal run goes on: Blender calls the operator's cancel(), which
    stops the worker and restores the status bar; the new file has no trace of the run."""
    obj = noisy_sphere(6)
    result["before"] = mesh_state(obj)
    record_modal(smooth_ops.GAMER_OT_smooth_surface)
    with override():
        result["invoke"] = sorted(bpy.ops.gamer.smooth_surface('INVOKE_DEFAULT', iterations=1000))

    def load():
        result["workers_before"] = workers()
        with override():
            bpy.ops.wm.read_homefile()
        result["workers_after"] = workers()
        result["job_cancelled"] = state["job"].cancel
        result["job_error"] = type(state["job"].error).__name__
        result["status_bar_restored"] = status_bar_restored()
        result["objects_after"] = sorted(o.name for o in bpy.data.objects)
        finish()
    wait_then(running, load)


def workers():
    """Names of the live background_job worker threads."""
    import threading
    return sorted(t.name for t in threading.enumerate() if t.name.startswith("gamer "))


def smooth_finish(redo_panel=False):
    """A modal run to the end equals pygamer's result; then either undo gives the mesh back and
    redo the result again, or (redo_panel) the redo panel's edit re-executes like pygamer. Both in
    one run is not possible: an undo clears the redo panel (window_manager.operators)."""
    obj = noisy_sphere(6)
    with override():
        bpy.ops.ed.undo_push(message="sphere")
    result["before"] = mesh_state(obj)
    a = mesh_io.read_mesh(obj)

    def reference(iterations):
        """pygamer's result on the arrays the operator reads, as Blender stores it (float32)."""
        mesh = pygamer.SurfaceMesh.from_arrays(a.vertices, a.faces, a.markers)
        pygamer.smooth_surface(mesh, iterations=iterations)
        return mesh.vertices.astype(np.float32), mesh.faces, mesh.markers

    def same(ref):
        b = mesh_io.read_mesh(bpy.data.objects["sphere"])  # undo replaces the object: look it up
        return bool(np.array_equal(b.vertices.astype(np.float32), ref[0]) and
                    np.array_equal(b.faces, ref[1]) and np.array_equal(b.markers, ref[2]))

    record_modal(smooth_ops.GAMER_OT_smooth_surface)
    with override():
        result["invoke"] = sorted(bpy.ops.gamer.smooth_surface('INVOKE_DEFAULT', iterations=30))

    def done():
        wm = bpy.context.window_manager
        result["modal_equals_pygamer"] = same(reference(30))
        result["last_operator"] = wm.operators[-1].bl_idname if wm.operators else None
        result["status_bar_restored"] = status_bar_restored()
        if redo_panel:
            # The redo panel: Blender undoes the run and calls execute with the edited properties.
            wm.operators[-1].properties.iterations = 12
            with override():
                result["redo_panel"] = sorted(bpy.ops.ed.undo_redo())
            result["redo_panel_equals_pygamer"] = same(reference(12))
        else:
            with override():
                bpy.ops.ed.undo()
            result["after_undo"] = mesh_state(bpy.data.objects["sphere"])
            with override():
                bpy.ops.ed.redo()
            result["redo_equals_modal"] = same(reference(30))
        finish()
    wait_then(modal_ended, done)


def smooth_redo_panel():
    smooth_finish(redo_panel=True)


def start():
    try:
        globals()[SCENARIO]()
    except Exception as exc:  # noqa: B902 - written to the JSON for the test to show
        result["errors"].append(f"{SCENARIO}: {type(exc).__name__}: {exc}")
        finish()


bpy.app.timers.register(start, first_interval=1.0)
