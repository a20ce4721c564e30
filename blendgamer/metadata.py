"""Versioned add-on metadata: schema version, migration chain, load_post / save_pre handlers.

Scene.gamer.schema_version and Object.gamer.schema_version hold the layout version of the data
(SCHEMA_VERSION is the current one; 0 = never stamped: no data of this add-on, or a file of the
original BlendGAMer 2). On every file load (persistent load_post handler) migrate_file():
1. if any scene or object carries a schema newer than SCHEMA_VERSION, nothing is written at all:
   the warning is kept in memory only (read_only_reason(); panels show it, operators refuse) and
   printed;
2. otherwise every scene, then every object, is upgraded step by step through SCENE_STEPS /
   OBJECT_STEPS (step v turns schema v into v + 1) and stamped; each step is idempotent.
What changed is stored as one readable line in Scene.gamer.migration_log, printed to the console
and reported (INFO) through the gamer.report operator.
save_pre stamps unstamped scenes / objects with SCHEMA_VERSION (never in a newer file). The file
that is already open when the add-on is enabled is migrated once from a timer.
Policy and layout: docs/metadata.md. A schema change adds a step here and a fixture in
tests/blender/fixtures/.
"""
import bpy
from bpy.app.handlers import persistent
from bpy.props import EnumProperty, StringProperty
from bpy.types import Operator

from . import migrate_blendgamer2

SCHEMA_VERSION = 1

_state = {"newer": None}       # runtime only: never written to the file


def read_only_reason():
    """Why this file must not be modified by the add-on (newer schema), or None."""
    return _state["newer"]


def poll_writable(cls):
    """Operator poll helper: False (with the reason as poll message) in a read-only file."""
    reason = read_only_reason()
    if reason:
        cls.poll_message_set(reason)
        return False
    return True


def stamp(obj=None, scene=None):
    """Marks an object (and the scene) as holding data in the current schema."""
    if _state["newer"]:
        return
    scene = scene if scene is not None else bpy.context.scene
    for block in (obj, scene):
        if block is not None and block.gamer.schema_version < SCHEMA_VERSION:
            block.gamer.schema_version = SCHEMA_VERSION


# ---- migration steps (v -> v + 1) --------------------------------------------------------------

def _scene_0_to_1(scene, log):
    """Schema 0 -> 1: a BlendGAMer 2 scene's settings and domains (nothing for a new scene)."""
    if migrate_blendgamer2.has_legacy_scene(scene):
        migrate_blendgamer2.migrate_scene(scene, log)


def _object_0_to_1(obj, log, cache):
    """Schema 0 -> 1: a BlendGAMer 2 object's boundaries and face markers."""
    if migrate_blendgamer2.has_legacy_object(obj):
        if "colors" not in cache:
            cache["colors"] = migrate_blendgamer2._material_colors()
        migrate_blendgamer2.migrate_object(obj, log, cache["colors"])


SCENE_STEPS = {0: _scene_0_to_1}
OBJECT_STEPS = {0: _object_0_to_1}
assert sorted(SCENE_STEPS) == list(range(SCHEMA_VERSION))
assert sorted(OBJECT_STEPS) == list(range(SCHEMA_VERSION))


_OBJECT_DATA = ("topology", "boundaries", "active_boundary_index", "domain")


def _has_object_data(obj):
    """The object holds data of this add-on or of BlendGAMer 2 (so it gets a schema stamp)."""
    if migrate_blendgamer2.legacy_group(obj) is not None:
        return True
    g = obj.gamer
    return any(g.is_property_set(name) for name in _OBJECT_DATA)


def migrate_file():
    """Upgrades every scene and object of bpy.data; returns the log lines (empty: nothing to do)."""
    _state["newer"] = None
    newer = [(kind, b.name, b.gamer.schema_version)
             for kind, coll in (("scene", bpy.data.scenes), ("object", bpy.data.objects))
             for b in coll if b.gamer.schema_version > SCHEMA_VERSION]
    if newer:
        kind, name, version = newer[0]
        _state["newer"] = (
            f"this file was written by a newer GAMer add-on (metadata schema {version} on {kind} "
            f"'{name}', this add-on knows up to {SCHEMA_VERSION}): GAMer data is shown read-only "
            "and not changed; update the add-on to edit it")
        return [f"WARNING: {_state['newer']}"]
    log = []
    for scene in bpy.data.scenes:
        v0 = scene.gamer.schema_version
        legacy = migrate_blendgamer2.has_legacy_scene(scene)
        for v in range(v0, SCHEMA_VERSION):
            SCENE_STEPS[v](scene, log)
            scene.gamer.schema_version = v + 1
        if v0 < SCHEMA_VERSION and (legacy or v0 > 0):
            log.append(f"scene '{scene.name}': schema {v0} -> {SCHEMA_VERSION}")
    cache = {}
    for obj in bpy.data.objects:
        v0 = obj.gamer.schema_version
        if v0 >= SCHEMA_VERSION or not _has_object_data(obj):
            continue
        for v in range(v0, SCHEMA_VERSION):
            OBJECT_STEPS[v](obj, log, cache)
            obj.gamer.schema_version = v + 1
    if log:
        line = "; ".join(log)
        for scene in bpy.data.scenes:
            scene.gamer.migration_log = line
    return log


def _report(lines):
    for line in lines:
        print(f"GAMer metadata: {line}")
    if not lines:
        return
    summary = lines[0] if len(lines) == 1 else f"{lines[0]} (+{len(lines) - 1} more, see the " \
        "console or Scene.gamer.migration_log)"
    level = 'WARNING' if lines[0].startswith("WARNING") else 'INFO'
    try:
        bpy.ops.gamer.report(level=level, message=f"GAMer: {summary}")
    except Exception as exc:   # no usable context (e.g. during startup): the print suffices
        print(f"GAMer metadata: report not shown ({exc})")


@persistent
def on_load_post(*_args):
    _report(migrate_file())


def migrate_open_file():
    """Migrates the file that is open when the add-on is enabled (load_post only sees later loads);
    run once from a timer, as registration cannot touch bpy.data."""
    try:
        _report(migrate_file())
    except Exception as exc:       # never break the session over it; the next load retries
        print(f"GAMer metadata: migration of the open file failed: {exc}")
    return None                    # do not repeat


@persistent
def on_save_pre(*_args):
    if _state["newer"]:
        return
    for scene in bpy.data.scenes:
        if scene.gamer.schema_version < SCHEMA_VERSION:
            scene.gamer.schema_version = SCHEMA_VERSION
    for obj in bpy.data.objects:
        if obj.gamer.schema_version < SCHEMA_VERSION and _has_object_data(obj):
            obj.gamer.schema_version = SCHEMA_VERSION


class GAMER_OT_report(Operator):
    """Show a GAMer message in the status bar and the Info log (used outside operators)"""
    bl_idname = "gamer.report"
    bl_label = "GAMer Message"
    bl_options = {'INTERNAL'}

    level: EnumProperty(items=(('INFO', "Info", ""), ('WARNING', "Warning", ""),
                               ('ERROR', "Error", "")), default='INFO')
    message: StringProperty(default="")

    def execute(self, context):
        self.report({self.level}, self.message)
        return {'FINISHED'}


def register():
    bpy.utils.register_class(GAMER_OT_report)
    if on_load_post not in bpy.app.handlers.load_post:
        bpy.app.handlers.load_post.append(on_load_post)
    if on_save_pre not in bpy.app.handlers.save_pre:
        bpy.app.handlers.save_pre.append(on_save_pre)
    if not bpy.app.timers.is_registered(migrate_open_file):
        bpy.app.timers.register(migrate_open_file, first_interval=0.0)


def unregister():
    if bpy.app.timers.is_registered(migrate_open_file):
        bpy.app.timers.unregister(migrate_open_file)
    for handlers, fn in ((bpy.app.handlers.load_post, on_load_post),
                         (bpy.app.handlers.save_pre, on_save_pre)):
        while fn in handlers:
            handlers.remove(fn)
    bpy.utils.unregister_class(GAMER_OT_report)
    _state["newer"] = None
