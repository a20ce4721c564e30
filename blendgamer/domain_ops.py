"""Domain list operators (Tetrahedralization panel): gamer.domain_add_selected, gamer.domain_remove,
gamer.domain_remove_all. The list is every mesh object of the scene with
Object.gamer.domain.is_domain; the settings themselves are edited on the object
(domain_props.GAMerDomain)."""
import bpy
from bpy.types import Operator

from . import metadata, polls
from .domain_props import scene_domains


def active_domain_object(context):
    """The object highlighted in the domain list (Scene.gamer.active_domain_index indexes
    bpy.data.objects, as the UIList over that collection does), if it is a domain."""
    i = context.scene.gamer.active_domain_index
    if 0 <= i < len(bpy.data.objects):
        obj = bpy.data.objects[i]
        if obj.type == 'MESH' and obj.gamer.domain.is_domain and \
                context.scene.objects.get(obj.name) is not None:
            return obj
    return None


def _make_domains(scene, objects):
    """Makes each mesh object of `objects` that is not a domain yet a domain, in name order; it keeps
    its region marker unless a domain of the scene has it (then one more than the largest in use).
    Returns (the names of the new domains, the names of the objects that are not meshes)."""
    used = {o.gamer.domain.region_marker for o in scene_domains(scene)}
    added, skipped = [], []
    for obj in sorted(objects, key=lambda o: o.name):
        if obj.type != 'MESH':
            skipped.append(obj.name)
            continue
        d = obj.gamer.domain
        if d.is_domain:
            continue
        if d.region_marker in used:
            d.region_marker = max(used) + 1
        used.add(d.region_marker)
        d.is_domain = True
        metadata.stamp(obj)
        added.append(obj.name)
    return added, skipped


def _added_text(added, skipped):
    """The report of Add Selected: how many domains were added, which, and which objects were skipped."""
    msg = f"{len(added)} domain(s) added" + (f": {', '.join(added)}" if added else "")
    if skipped:
        msg += f"; not meshes, skipped: {', '.join(skipped)}"
    return msg


class _DomainListOperator:
    """What the domain list's operators share: undo, and a poll that needs a writable file and
    what `requires` names: (a test of the context, the poll message when it fails)."""
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        test, reason = cls.requires
        return metadata.poll_writable(cls) and polls.check(cls, test(context), reason)


class GAMER_OT_domain_add_selected(_DomainListOperator, Operator):
    """Make the selected mesh objects tetrahedralization domains (each new domain gets an unused
    region marker)"""
    bl_idname = "gamer.domain_add_selected"
    bl_label = "Add Selected"
    requires = (lambda context: any(o.type == 'MESH' for o in context.selected_objects),
                "Select one or more mesh objects")

    def execute(self, context):
        added, skipped = _make_domains(context.scene, context.selected_objects)
        if added:
            context.scene.gamer.active_domain_index = bpy.data.objects.find(added[-1])
        self.report({'INFO'}, _added_text(added, skipped))
        return {'FINISHED'}


class GAMER_OT_domain_remove(_DomainListOperator, Operator):
    """Remove the highlighted object from the domain list (its settings are kept on the object)"""
    bl_idname = "gamer.domain_remove"
    bl_label = "Remove Domain"
    requires = (lambda context: active_domain_object(context) is not None,
                "No domain highlighted in the list")

    def execute(self, context):
        obj = active_domain_object(context)
        obj.gamer.domain.is_domain = False
        self.report({'INFO'}, f"'{obj.name}' is no longer a domain")
        return {'FINISHED'}


class GAMER_OT_domain_remove_all(_DomainListOperator, Operator):
    """Remove every object of the scene from the domain list (their settings are kept)"""
    bl_idname = "gamer.domain_remove_all"
    bl_label = "Remove All Domains"
    requires = (lambda context: bool(scene_domains(context.scene)), "The scene has no domains")

    def execute(self, context):
        objs = scene_domains(context.scene)
        for obj in objs:
            obj.gamer.domain.is_domain = False
        self.report({'INFO'}, f"{len(objs)} domain(s) removed")
        return {'FINISHED'}


_classes = (GAMER_OT_domain_add_selected, GAMER_OT_domain_remove, GAMER_OT_domain_remove_all)


# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
