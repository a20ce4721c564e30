"""Migration of files written by the original BlendGAMer 2 (2.0.x) into this add-on's scheme.

BlendGAMer 2 layout (facts from /work/shared/data/README.md "reference/blendgamer/" and the
expected.json files beside the fixtures; docs/metadata.md has the mapping table):
* scene['gamer']: 'gamer_version' (str(tuple), e.g. "(2, 0, 3)"), 'boundary_id_counter',
  'surfmesh_improvement_properties' (conditioning; 'surfmesh_procs' in files older than the
  rename), 'mesh_quality_properties', 'tet_group' (tet settings and 'domain_list').
* object['gamer']['markers']['boundary_list'][i]: 'boundary_id', 'boundary_name', 'marker'
  (the value exported as face marker), 'name' (= str(boundary_id)); 'active_bnd_index'.
* mesh attribute 'marker' (FACE, INT): the face's BOUNDARY ID (0 = unmarked), not its marker.
* colour: Material.diffuse_color of the material whose ['gamer']['boundary_id'] is the id
  (named '<id>_mat').
* tet domain: 'object_pointer' (ID, 2.0.7+) or 'object_name' (older), 'marker', 'is_hole',
  'constrain_vol', 'vol_constraint', 'region_point' (ID of an Empty).
* Only assigned keys are stored (absent = RNA default, RNA_DEFAULTS below from the 2.0.8 schema);
  booleans are int 0/1, floats 32-bit.

Nothing of the original is deleted or changed: scene['gamer'] keys, object['gamer']['markers'],
the materials and the 'marker' attribute stay readable. New data: Object.gamer.boundaries, the
'gamer_marker' attribute (marker VALUES), Object.gamer.domain, Scene.gamer.blendgamer2 (the
conditioning / quality / tetrahedralization settings, effective values, until this add-on has
equivalents: SETTING_TARGETS maps a setting to its equivalent once it exists).
Running the migration again gives the same result (boundaries are matched by marker value).
"""
import re

import bmesh
import bpy
import numpy as np
from bpy.props import BoolProperty, FloatProperty, IntProperty, StringProperty
from bpy.types import PropertyGroup

from . import markers

LEGACY_KEY = "gamer"
LEGACY_MARKER_ATTRIBUTE = "marker"
LATEST_KNOWN = (2, 0, 8)

# Keys BlendGAMer 2 uses inside scene['gamer'] / object['gamer']: this add-on must never register
# properties with these names on Scene.gamer / Object.gamer (tests/blender/test_migration.py).
RESERVED_SCENE_KEYS = frozenset((
    "initialized", "matplotlib_found", "gamer_version", "boundary_id_counter", "versionerror",
    "surfmesh_improvement_properties", "mesh_quality_properties", "tet_group", "surfmesh_procs"))
RESERVED_OBJECT_KEYS = frozenset(("markers", "curvatures"))

# (legacy group, key, kind, RNA default of BlendGAMer 2.0.8)
#   -> Scene.gamer.blendgamer2.<prefix>_<key>
_F32 = lambda x: float(np.float32(x))  # noqa: E731  (defaults as the 32-bit values stored)
SETTINGS = (
    ("conditioning", "dense_rate", 'FLOAT', 1.0),
    ("conditioning", "dense_iter", 'INT', 1),
    ("conditioning", "flat_rate", 'FLOAT', _F32(0.016)),
    ("conditioning", "flat_iter", 'INT', 1),
    ("conditioning", "smooth_iter", 'INT', 10),
    ("conditioning", "preserve_ridges", 'BOOL', False),
    ("conditioning", "normSmoothAniso", 'FLOAT', 1.0),
    ("conditioning", "rings", 'INT', 2),
    ("conditioning", "autocorrect_normals", 'BOOL', True),
    ("conditioning", "verbose", 'BOOL', False),
    ("conditioning", "advanced_options", 'BOOL', False),
    ("quality", "n_wagon_edges", 'INT', 8),
    ("quality", "min_angle", 'INT', 15),
    ("quality", "compute_betti", 'BOOL', False),
    ("quality", "intersect_epsilon", 'FLOAT', _F32(1e-5)),
    ("quality", "export_path", 'STRING', "//"),
    ("quality", "export_filebase", 'STRING', "meshquality"),
    ("quality", "show_extras", 'BOOL', False),
    ("tet", "min_dihedral", 'FLOAT', 10.0),
    ("tet", "max_aspect_ratio", 'FLOAT', _F32(1.3)),
    ("tet", "ho_mesh", 'BOOL', False),
    ("tet", "dolfin", 'BOOL', False),
    ("tet", "paraview", 'BOOL', False),
    ("tet", "comsol", 'BOOL', False),
    ("tet", "export_mean_curvature", 'BOOL', False),
    ("tet", "export_path", 'STRING', "//"),
    ("tet", "export_filebase", 'STRING', "gamertetmesh"),
)
_GROUPS = {"conditioning": ("surfmesh_improvement_properties", "surfmesh_procs"),
           "quality": ("mesh_quality_properties",),
           "tet": ("tet_group",)}
# Equivalent settings of this add-on: "<prefix>_<key>" -> dotted path below the Scene. BlendGAMer's
# conditioning settings have no stored equivalent (our conditioning options live in the operators'
# redo panels), so they stay in Scene.gamer.blendgamer2 only. A path that does not resolve is skipped.
SETTING_TARGETS = {
    "tet_min_dihedral": "gamer.tet.min_dihedral_angle",
    "tet_max_aspect_ratio": "gamer.tet.max_radius_edge_ratio",  # BlendGAMer passed it as TetGen's q
    "tet_ho_mesh": "gamer.tet.second_order",
    "tet_dolfin": "gamer.tet.write_dolfin",
    "tet_paraview": "gamer.tet.write_vtu",
    "tet_comsol": "gamer.tet.write_comsol",
    "tet_export_path": "gamer.tet.output_dir",
    "tet_export_filebase": "gamer.tet.file_name",
    "quality_n_wagon_edges": "gamer_quality.wagon_wheel_valence",
    "quality_min_angle": "gamer_quality.min_angle",
}


def _assign_target(scene, path, value):
    """Sets scene.<path> (dotted) to value; False when the path does not exist."""
    *owners, attr = path.split(".")
    target = scene
    for name in owners:
        target = getattr(target, name, None)
        if target is None:
            return False
    if not hasattr(target, attr):
        return False
    setattr(target, attr, value)
    return True
# Domain defaults of BlendGAMer 2.0.8 (GAMerTetDomainPropertyGroup).
DOMAIN_DEFAULTS = {"marker": -1, "is_hole": False, "constrain_vol": False, "vol_constraint": 10.0}
BOUNDARY_DEFAULTS = {"boundary_id": -1, "boundary_name": "Boundary", "marker": 1}
DEFAULT_COLOR = (0.8, 0.8, 0.8, 1.0)


def setting_name(prefix, key):
    return f"{prefix}_{key}"


def _prop(kind, key, default):
    desc = f"BlendGAMer 2 setting '{key}' (effective value read from the file)"
    if kind == 'FLOAT':
        return FloatProperty(name=key, description=desc, default=default)
    if kind == 'INT':
        return IntProperty(name=key, description=desc, default=default, min=-(2**31 - 1),
                           max=2**31 - 1)
    if kind == 'BOOL':
        return BoolProperty(name=key, description=desc, default=default)
    return StringProperty(name=key, description=desc, default=default)


class GAMerBlendGAMer2Settings(PropertyGroup):
    """Settings imported from a BlendGAMer 2 file (Scene.gamer.blendgamer2)."""
    __annotations__ = {
        "imported": BoolProperty(name="Imported", default=False,
                                 description="This scene was migrated from BlendGAMer 2"),
        "source_version": StringProperty(name="BlendGAMer 2 Version", default="",
                                         description="scene['gamer']['gamer_version'] as found"),
        "conditioning_source": StringProperty(
            name="Conditioning Group", default="",
            description="Which BlendGAMer 2 group the conditioning settings came from"),
        **{setting_name(p, k): _prop(kind, k, d) for p, k, kind, d in SETTINGS},
    }


# ---- reading the legacy data -------------------------------------------------------------------

def legacy_group(id_block):
    """The ID-property group id_block['gamer'] (BlendGAMer 2's storage), or None."""
    try:
        g = id_block.get(LEGACY_KEY)
    except TypeError:
        return None
    return g if hasattr(g, "keys") else None


def parse_version(text):
    """'(2, 0, 3)' or '2.0.3' -> (2, 0, 3); None if there are no numbers."""
    nums = re.findall(r"\d+", str(text))
    return tuple(int(n) for n in nums) if nums else None


def has_legacy_scene(scene):
    g = legacy_group(scene)
    return g is not None and "gamer_version" in g.keys()


def _legacy_boundaries(obj):
    g = legacy_group(obj)
    if g is None:
        return None
    markers = g.get("markers")
    if markers is None or not hasattr(markers, "keys"):
        return None
    return markers


def has_legacy_object(obj):
    m = _legacy_boundaries(obj)
    return m is not None and len(m.get("boundary_list", ())) > 0


def _material_colors():
    """boundary id -> RGBA from the materials BlendGAMer 2 made (['gamer']['boundary_id'])."""
    out = {}
    for mat in bpy.data.materials:
        g = legacy_group(mat)
        if g is not None and "boundary_id" in g.keys():
            out.setdefault(int(g["boundary_id"]), tuple(mat.diffuse_color))
    return out


def _read_face_int(obj, name):
    """A FACE INT attribute as (len(polygons),) int32 (bmesh in Edit Mode), or None if absent."""
    me = obj.data
    if obj.data.is_editmode:
        bm = bmesh.from_edit_mesh(me)
        layer = bm.faces.layers.int.get(name)
        if layer is None:
            return None
        return np.fromiter((f[layer] for f in bm.faces), dtype=np.int32, count=len(bm.faces))
    attr = me.attributes.get(name)
    if attr is None or attr.domain != 'FACE' or attr.data_type != 'INT':
        return None
    buf = np.empty(len(me.polygons), dtype=np.int32)
    attr.data.foreach_get("value", buf)
    return buf


# ---- migration ---------------------------------------------------------------------------------

def migrate_object(obj, log, colors=None):
    """Boundaries and face markers of one object; returns the number of boundaries migrated."""
    legacy = _legacy_boundaries(obj)
    if legacy is None or obj.type != 'MESH':
        return 0
    colors = _material_colors() if colors is None else colors
    entries = list(legacy.get("boundary_list", ()))
    g = obj.gamer
    id_to_value, value_pos = {}, {}
    used = {b.applied_marker for b in g.boundaries}
    for pos, e in enumerate(entries):
        bid = int(e.get("boundary_id", BOUNDARY_DEFAULTS["boundary_id"]))
        if bid < 0 and str(e.get("name", "")).isdigit():
            bid = int(e["name"])
        name = str(e.get("boundary_name", BOUNDARY_DEFAULTS["boundary_name"]))
        value = int(e.get("marker", BOUNDARY_DEFAULTS["marker"]))
        if value == 0:
            new = 1
            while new in used or new in value_pos:
                new += 1
            log.append(f"{obj.name}: boundary '{name}' had marker 0, which here means unmarked; "
                       f"it gets marker {new}")
            value = new
        if value in value_pos:
            first = value_pos[value]
            log.append(f"{obj.name}: boundaries '{entries[first].get('boundary_name', '')}' and "
                       f"'{name}' share marker {value}; merged into the first")
            id_to_value[bid] = value
            continue
        value_pos[value] = pos
        id_to_value[bid] = value
        color = colors.get(bid)
        if color is None:
            log.append(f"{obj.name}: no material for boundary id {bid} ('{name}'); grey colour")
            color = DEFAULT_COLOR
        b = markers.boundary_by_marker(obj, value)
        if b is None:
            b = g.boundaries.add()
            b.applied_marker = value
            b.marker = value
        b.name = name
        b.color = color
        used.add(value)
    active = int(legacy.get("active_bnd_index", 0))
    if 0 <= active < len(entries):
        bid = int(entries[active].get("boundary_id", -1))
        for i, b in enumerate(g.boundaries):
            if b.applied_marker == id_to_value.get(bid):
                g.active_boundary_index = i

    ids = _read_face_int(obj, LEGACY_MARKER_ATTRIBUTE)
    n_faces = len(ids) if ids is not None else len(obj.data.polygons)
    if ids is not None:
        values = np.zeros(len(ids), dtype=np.int32)
        known = np.zeros(len(ids), dtype=bool)
        for bid, value in id_to_value.items():
            hit = ids == bid
            values[hit] = value
            known |= hit
        orphan = (ids != 0) & ~known
        if orphan.any():
            log.append(f"{obj.name}: {int(orphan.sum())} faces carry boundary ids "
                       f"{sorted(set(ids[orphan].tolist()))} that no boundary has; left unmarked")
        markers.write_face_markers(obj, values)
        n_marked = int(np.count_nonzero(values))
    else:
        n_marked = 0
        log.append(f"{obj.name}: no '{LEGACY_MARKER_ATTRIBUTE}' face attribute; faces unmarked")
    markers.update_marker_colors(obj)
    log.append(f"{obj.name}: {len(value_pos)} boundaries migrated "
               f"({', '.join(f'{b.name}={b.applied_marker}' for b in g.boundaries)}); "
               f"{n_marked} of {n_faces} faces marked")
    return len(value_pos)


def _value(group, key, kind, default):
    if group is None or key not in group.keys():
        return default
    v = group[key]
    if kind == 'BOOL':
        return bool(v)
    if kind == 'INT':
        return int(v)
    if kind == 'FLOAT':
        return float(v)
    return str(v)


def migrate_scene(scene, log):
    """Settings and tetrahedralization domains of one scene. Returns the number of domains."""
    legacy = legacy_group(scene)
    if legacy is None:
        return 0
    version_text = str(legacy.get("gamer_version", ""))
    version = parse_version(version_text)
    if version is not None and version > LATEST_KNOWN:
        log.append(f"BlendGAMer {version_text} is newer than the last known layout "
                   f"{LATEST_KNOWN}; migrated as if it were {LATEST_KNOWN}")
    imp = scene.gamer.blendgamer2
    imp.imported = True
    imp.source_version = version_text
    groups = {}
    for prefix, names in _GROUPS.items():
        groups[prefix] = None
        for name in names:
            grp = legacy.get(name)
            if grp is not None and hasattr(grp, "keys"):
                groups[prefix] = grp
                if prefix == "conditioning":
                    imp.conditioning_source = name
                break
    n_set = 0
    for prefix, key, kind, default in SETTINGS:
        value = _value(groups[prefix], key, kind, default)
        setattr(imp, setting_name(prefix, key), value)
        target = SETTING_TARGETS.get(setting_name(prefix, key))
        if target:
            _assign_target(scene, target, value)
        n_set += 1

    n_dom = 0
    tet = groups["tet"]
    for i, d in enumerate(tet.get("domain_list", ()) if tet is not None else ()):
        obj = d.get("object_pointer")
        if not isinstance(obj, bpy.types.Object):
            obj = bpy.data.objects.get(str(d.get("object_name", "")))
        if obj is None:
            log.append(f"tet domain {d.get('domain_id', i)}: its object is missing; skipped")
            continue
        dom = obj.gamer.domain
        dom.is_domain = True
        dom.is_hole = _value(d, "is_hole", 'BOOL', DOMAIN_DEFAULTS["is_hole"])
        dom.region_marker = _value(d, "marker", 'INT', DOMAIN_DEFAULTS["marker"])
        dom.use_volume_constraint = _value(d, "constrain_vol", 'BOOL',
                                           DOMAIN_DEFAULTS["constrain_vol"])
        dom.volume_constraint = _value(d, "vol_constraint", 'FLOAT',
                                       DOMAIN_DEFAULTS["vol_constraint"])
        point = d.get("region_point")
        if isinstance(point, bpy.types.Object):
            if point.type == 'EMPTY':
                dom.region_point = point
            else:
                log.append(f"domain '{obj.name}': region point '{point.name}' is a "
                           f"{point.type.lower()}, not an Empty; its location is not used")
        n_dom += 1
    cond = imp.conditioning_source or "none"
    log.append(f"BlendGAMer {version_text} scene '{scene.name}': {n_set} settings "
               f"(conditioning from '{cond}'), {n_dom} tet domain(s) migrated")
    return n_dom


_classes = (GAMerBlendGAMer2Settings,)


# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
