"""The cut-away follows its plane: a depsgraph handler notices that the Empty has moved or turned
and starts a timer that cuts again (tet_cutaway_ops.refresh).

The handler runs on every depsgraph update of the session, so it only compares the plane's matrix
with the one of the last cut; the cut itself runs from the timer, outside the depsgraph evaluation
(changing a mesh from inside the handler would start another evaluation), and moves that come
faster than the cuts are merged. During a drag Blender may evaluate the moves without calling the
handler again (it is called at least when the drag starts), so the timer keeps looking at the
plane every POLL_SECONDS and stops once the plane has stood still for STILL_SECONDS. Nothing here
raises into Blender: a deleted plane or cut-away object only stops the updates, and refresh puts
what went wrong into the status line.
"""
import bpy
from bpy.app.handlers import persistent

from . import tet_cutaway_ops

POLL_SECONDS = 0.1
STILL_SECONDS = 1.0

_pending = {"scene": None, "still": 0.0}


def _following(scene):
    """The scene's plane when the cut-away follows it, else None."""
    settings = scene.gamer_cutaway
    if not settings.live or settings.cut_object is None:
        return None
    return settings.plane


def _cut_now():
    scene = bpy.data.scenes.get(_pending["scene"] or "")
    try:
        plane = None if scene is None else _following(scene)
        moved = plane is not None and tet_cutaway_ops.plane_has_moved(plane)
    except ReferenceError:     # the plane was freed while Python held it (undo, file load)
        plane, moved = None, False
    if moved:
        _pending["still"] = 0.0
        tet_cutaway_ops.refresh(scene)
        for window in bpy.context.window_manager.windows:
            for area in window.screen.areas:
                if area.type == 'VIEW_3D':
                    area.tag_redraw()     # the sidebar's status and counts
    else:
        _pending["still"] += POLL_SECONDS
    if plane is None or _pending["still"] >= STILL_SECONDS:
        _pending["scene"], _pending["still"] = None, 0.0
        return None                       # stopped until the handler sees the next move
    return POLL_SECONDS


@persistent
def on_depsgraph_update(scene, *_args):
    try:
        plane = _following(scene)
        if plane is None or not tet_cutaway_ops.plane_has_moved(plane):
            return
    except ReferenceError:
        return
    _pending["scene"], _pending["still"] = scene.name, 0.0
    if not bpy.app.timers.is_registered(_cut_now):
        bpy.app.timers.register(_cut_now, first_interval=0.0)


def register():
    if on_depsgraph_update not in bpy.app.handlers.depsgraph_update_post:
        bpy.app.handlers.depsgraph_update_post.append(on_depsgraph_update)


def unregister():
    while on_depsgraph_update in bpy.app.handlers.depsgraph_update_post:
        bpy.app.handlers.depsgraph_update_post.remove(on_depsgraph_update)
    if bpy.app.timers.is_registered(_cut_now):
        bpy.app.timers.unregister(_cut_now)
    _pending["scene"], _pending["still"] = None, 0.0
