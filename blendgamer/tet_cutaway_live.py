"""The cut-away follows its plane: a depsgraph handler notices that the Empty has moved or turned
and a one-shot timer cuts again (tet_cutaway_ops.refresh).

The handler runs on every depsgraph update of the session, so it only compares the plane's matrix
with the one of the last cut; the cut itself runs from the timer, outside the depsgraph evaluation
(changing a mesh from inside the handler would start another evaluation), and several moves while
one cut is pending give one cut. Nothing here raises into Blender: a deleted plane or cut-away
object only stops the updates, and refresh puts what went wrong into the status line.
"""
import bpy
from bpy.app.handlers import persistent

from . import tet_cutaway_ops

_pending = {"scene": None}


def _cut_now():
    scene = bpy.data.scenes.get(_pending["scene"] or "")
    _pending["scene"] = None
    if scene is not None:
        tet_cutaway_ops.refresh(scene)
        for window in bpy.context.window_manager.windows:
            for area in window.screen.areas:
                if area.type == 'VIEW_3D':
                    area.tag_redraw()     # the sidebar's status and counts
    return None                           # one shot


@persistent
def on_depsgraph_update(scene, *_args):
    try:
        settings = scene.gamer_cutaway
        plane = settings.plane
        if (not settings.live or plane is None or settings.cut_object is None
                or not tet_cutaway_ops.plane_has_moved(plane)):
            return
    except ReferenceError:         # the plane was freed while Python held it (undo, file load)
        return
    _pending["scene"] = scene.name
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
    _pending["scene"] = None
