"""Check Topology on a mesh with known answers, inside Blender (imported by the scripts the
packaging tests run in Blender 3.4 and in bpy 4.5)."""
import bpy

FIELDS = ("n_vertices", "n_faces", "n_triangulated", "boundary_edges", "components",
          "euler_characteristic", "closed", "manifold")


def grid_report():
    """(operator result, the topology report stored on the object) for an open 3x3 grid of quads
    (conftest.GRID_TOPOLOGY has the answers)."""
    bpy.ops.wm.read_homefile(use_empty=True)
    verts = [(x, y, 0.0) for y in range(4) for x in range(4)]
    quads = [(y * 4 + x, y * 4 + x + 1, y * 4 + x + 5, y * 4 + x + 4)
             for y in range(3) for x in range(3)]
    me = bpy.data.meshes.new("grid")
    me.from_pydata(verts, [], quads)
    obj = bpy.data.objects.new("grid", me)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    result = sorted(bpy.ops.gamer.check_topology())
    report = obj.gamer.topology
    return result, {k: getattr(report, k) for k in FIELDS}
