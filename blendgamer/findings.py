"""Selecting the elements of a Mesh Quality finding (a row of Object.gamer_findings)."""
import bmesh
import numpy as np

from . import mesh_io

_DOMAIN_MODE = {'VERT': (True, False, False), 'EDGE': (False, True, False), 'FACE': (False, False, True)}


def _indices(finding):
    return np.array([int(x) for x in finding.indices.split()], dtype=np.int64)


def select_finding(context, obj, finding):
    """Selects exactly the finding's elements (and nothing else). In Edit Mode through bmesh; in
    Object Mode through the mesh flags, which Edit Mode shows when entered."""
    idx = _indices(finding)
    context.tool_settings.mesh_select_mode = _DOMAIN_MODE[finding.domain]
    me = obj.data
    if obj.mode == 'EDIT':
        bm = bmesh.from_edit_mesh(me)
        bm.select_mode = {finding.domain}
        for seq in (bm.verts, bm.edges, bm.faces):
            for elem in seq:
                elem.select = False
        seq = {'VERT': bm.verts, 'EDGE': bm.edges, 'FACE': bm.faces}[finding.domain]
        seq.ensure_lookup_table()
        for i in idx:
            if not seq[int(i)].hide:
                seq[int(i)].select_set(True)
        bm.select_flush_mode()
        bmesh.update_edit_mesh(me)
        return
    masks = {d: np.zeros(n, dtype=bool) for d, n in
             (('VERT', len(me.vertices)), ('EDGE', len(me.edges)), ('FACE', len(me.polygons)))}
    masks[finding.domain][idx] = True
    if finding.domain == 'EDGE':
        masks['VERT'][mesh_io.edge_vertices(obj)[idx].ravel()] = True
    elif finding.domain == 'FACE':
        for p in idx:
            masks['VERT'][list(me.polygons[int(p)].vertices)] = True
    mesh_io.write_selection(obj, masks['VERT'], masks['EDGE'], masks['FACE'])


def select_active_finding(self, context):
    """Update callback of GAMerFindings.active_index: clicking a row selects its elements."""
    obj = context.active_object
    if obj is not None and obj.type == 'MESH' and 0 <= self.active_index < len(self.items):
        select_finding(context, obj, self.items[self.active_index])
