"""File > Import operators: surface meshes, molecules and volumes as GAMer surfaces
(docs/blender-import.md).

import_scene.gamer_surface   "Surface mesh as GAMer (.off .obj .ply .stl .mesh .vtk)"
import_scene.gamer_molecule  "Molecule as GAMer surface (.pdb/.pqr/.cif)"
import_scene.gamer_volume    "Volume as GAMer surface (.mrc/.map/.tif/.tiff/.npy)"

Thin: the dialog's options go to pygamer.read / molecular_surface / volume_surface /
label_surfaces (whose C++ defaults the property defaults repeat; tests/blender/
test_import_molecule.py checks they agree), the result becomes a new mesh object through
mesh_io.new_object, progress goes to the window manager's progress indicator. Coordinates are the
file's (Angstrom for molecules, the volume's unit for volumes): the object sits at the world origin
with an identity transform, so several imports of one structure line up. On any failure an ERROR
report names the file (and line) and nothing is added to the scene.

The surface importer exists because Blender's own importers cannot carry GAMer's face markers
(3.4 has no OFF importer at all; OBJ/PLY/STL drop markers): each marker value in the file becomes
a boundary in the object's boundary list, so it shows in the Boundary Marking panel.
"""
import os

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, FloatVectorProperty, \
    IntProperty, StringProperty
from bpy.types import Operator
from bpy_extras.io_utils import ImportHelper

from . import _pygamer, fix_hints, markers, mesh_io, metadata
from .optional_props import optional_value, property_mixin
from .typed_values import typed, typed3

MOLECULE_METHODS = (
    ('SES', "Solvent Excluded (SES)",
     "Connolly surface: where a probe sphere rolling over the atoms cannot reach"),
    ('SAS', "Solvent Accessible (SAS)", "Surface traced by the probe centre (atoms inflated by "
     "the probe radius)"),
    ('GAUSSIAN', "Gaussian", "Blobby surface: level set of a sum of Gaussians, one per atom"),
)

VOLUME_MODES = (
    ('ISOVALUE', "Grey Level", "Contour grey levels at the isovalue (interpolated surface)"),
    ('THRESHOLD', "Threshold Mask", "Binarize at the isovalue, then mesh the mask (enclosed "
     "volume = voxel count x voxel volume)"),
    ('MASK', "Binary Mask", "Inside where the value is not 0 (segmented volumes)"),
    ('LABELS', "Labels", "One closed surface per integer label (one object each); touching "
     "labels share their interface triangles"),
)


class _Progress:
    """pygamer progress callback -> window_manager.progress_*; never cancels."""

    def __init__(self, context):
        self.wm = context.window_manager
        self.last = ""

    def __enter__(self):
        self.wm.progress_begin(0.0, 1.0)
        return self

    def __call__(self, fraction, message):
        self.wm.progress_update(float(fraction))
        self.last = message
        return True

    def __exit__(self, *exc):
        self.wm.progress_end()
        return False


def _select_only(context, objects):
    for other in context.view_layer.objects:
        other.select_set(False)
    for obj in objects:
        obj.select_set(True)
    if objects:
        context.view_layer.objects.active = objects[0]


def _add_objects(context, parts):
    """Creates one object per (name, mesh) and selects them; on failure removes what it added."""
    added = []
    try:
        for name, mesh in parts:
            markers = mesh.markers
            obj = mesh_io.new_object(name, mesh.vertices, mesh.faces,
                                     markers if markers.any() else None,
                                     collection=context.collection)
            added.append(obj)
    except Exception:
        for obj in added:
            me = obj.data
            bpy.data.objects.remove(obj)
            bpy.data.meshes.remove(me)
        raise
    _select_only(context, added)
    return added


def _errors(pygamer):
    return (pygamer.MeshError, OSError, ValueError, TypeError, mesh_io.MeshIOError)


def _cavity_text(stats):
    cav = stats.get("cavity_volumes") or []
    if not cav:
        return "no cavities"
    return f"{len(cav)} cavit{'y' if len(cav) == 1 else 'ies'} " \
        f"({', '.join(f'{c:.4g}' for c in cav[:3])}{', ...' if len(cav) > 3 else ''})"


def keep_cavities_property(default):
    """The Keep Cavities option of the molecule and volume dialogs (their pygamer defaults differ)."""
    return BoolProperty(name="Keep Cavities", description="Keep the surfaces of internal cavities "
                        "(off: fill them); their volumes are reported either way", default=default)


class GamerImport(ImportHelper):
    """What the File > Import operators (and batch_import_ops) share: pygamer is loaded, the file read by read_file,
    every failure reported as an ERROR "<report_name>: <what and where>" with nothing added to
    the scene, success as one INFO line; dialogs lay out with split properties in boxes. Each adds
    to the scene, so each can be undone."""
    bl_options = {'REGISTER', 'UNDO'}
    report_name = ""   # "Import surface", ...

    def read_file(self, context, pygamer, name):
        """Imports self.filepath (file name `name`); returns the INFO line. Raises what
        _errors(pygamer) lists, having added nothing."""
        raise NotImplementedError

    def execute(self, context):
        try:
            pygamer = _pygamer.load()
        except _pygamer.PygamerUnavailable as exc:
            return self._fail(exc)
        try:
            message = self.read_file(context, pygamer, os.path.basename(self.filepath))
        except _errors(pygamer) as exc:
            return self._fail(exc)
        self.report({'INFO'}, message)
        return {'FINISHED'}

    def _fail(self, exc):
        self.report({'ERROR'}, f"{self.report_name}: {fix_hints.in_blender(str(exc))}")
        return {'CANCELLED'}

    def dialog_box(self, title, icon):
        """A new box headed `title` in the dialog, laid out with split properties."""
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        box = layout.box()
        box.label(text=title, icon=icon)
        return box


SURFACE_EXTENSIONS = (".off", ".obj", ".ply", ".stl", ".mesh", ".vtk")


def add_marker_boundaries(obj, names=None):
    """Adds a boundary to obj's boundary list for every non-zero face marker v the mesh carries
    and no listed boundary has, named names[v] (OBJ group names) or "Marker <v>", colours cycling
    through the Add Boundary palette, and writes the display colours; returns the values added,
    ascending."""
    names = names or {}
    bnds = obj.gamer.boundaries
    listed = {b.applied_marker for b in bnds}
    values = sorted(int(v) for v in set(mesh_io.read_markers(obj.data).tolist())
                    if v != 0 and v not in listed)
    for value in values:
        b = bnds.add()
        b.applied_marker = value          # first, so the marker update sees no change
        b.marker = value
        b.name = names.get(value) or f"Marker {value}"
        b.color = markers.PALETTE[(len(bnds) - 1) % len(markers.PALETTE)]
    if values:
        markers.update_marker_colors(obj)
        metadata.stamp(obj)
    return values


# What the reader's report says it repaired or skipped (report key -> words for the INFO line).
_READER_NOTES = (("polygons_triangulated", "polygons triangulated"),
                 ("welded_vertices", "vertices welded"),
                 ("degenerate_faces_dropped", "degenerate faces dropped"),
                 ("missing_vertex_faces_dropped", "faces with missing vertices dropped"),
                 ("duplicate_faces_dropped", "duplicate faces dropped"),
                 ("non_surface_cells_skipped", "non-surface cells skipped"),
                 ("unrecognized_lines_skipped", "unrecognized lines skipped"))


def import_surface(context, filepath, groups_as_markers=True):
    """Reads a surface mesh file with pygamer.read into a new object of context.collection (file
    coordinates, identity transform), selected and active, with one boundary per marker value.
    Returns (object, marker values, what the reader repaired: list of str); raises pygamer's
    FileError / MeshError (or ValueError) with the reader's file:line message, having added
    nothing."""
    pygamer = _pygamer.load()
    mesh, report = pygamer.read(filepath, groups_as_markers=groups_as_markers,
                                return_report=True)
    if mesh.n_faces == 0:
        raise ValueError(f"{filepath}: no triangles in the file; nothing imported")
    stem = os.path.splitext(os.path.basename(filepath))[0]
    obj, = _add_objects(context, [(stem, mesh)])
    names = dict(zip(report.get("group_markers", []), report.get("group_names", [])))
    notes = [f"{report[key]} {words}" for key, words in _READER_NOTES if report.get(key)]
    return obj, add_marker_boundaries(obj, names), notes


class GAMER_OT_import_surface(GamerImport, Operator):
    """Import a triangle surface mesh (OFF, OBJ, PLY, STL, Medit MESH, VTK) with its face
    markers, each marker value as a boundary"""
    bl_idname = "import_scene.gamer_surface"
    bl_label = "Import Surface Mesh as GAMer"
    report_name = "Import surface"

    filename_ext = ".off"
    filter_glob: StringProperty(default=";".join(f"*{e}" for e in SURFACE_EXTENSIONS),
                                options={'HIDDEN'})

    groups_as_markers: BoolProperty(
        name="OBJ Groups as Markers", description="OBJ files: each group (g / usemtl) becomes "
        "a marker 1, 2, ... and a boundary (off: OBJ faces are unmarked)", default=True)

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        layout.prop(self, "groups_as_markers", text="OBJ Groups")

    def read_file(self, context, pygamer, name):
        with _Progress(context):      # the reader has no progress callback: begin/end only
            obj, values, notes = import_surface(context, self.filepath, self.groups_as_markers)
        me = obj.data
        marked = (f"boundaries for markers {', '.join(str(v) for v in values)}" if values
                  else "no markers")
        return (f"{obj.name}: {len(me.vertices)} vertices, {len(me.polygons)} triangles from "
                f"{name}, {marked}" + (f" ({', '.join(notes)})" if notes else ""))


class GAMER_OT_import_molecule(GamerImport, Operator):
    """Import a PDB, PQR or mmCIF structure as a closed molecular surface mesh (Angstrom)"""
    bl_idname = "import_scene.gamer_molecule"
    bl_label = "Import Molecule as GAMer Surface"
    report_name = "Import molecule"

    filename_ext = ".pdb"
    filter_glob: StringProperty(default="*.pdb;*.ent;*.pqr;*.cif;*.mmcif", options={'HIDDEN'})

    method: EnumProperty(name="Surface", description="Which molecular surface to build",
                         items=MOLECULE_METHODS, default='SES')
    spacing: FloatProperty(
        name="Grid Spacing", description="Grid spacing in Angstrom, used exactly (smaller: finer "
        "mesh, more time and memory)", default=0.5, min=0.05, soft_min=0.2, max=10.0,
        soft_max=3.0, precision=2, step=10)
    probe_radius: FloatProperty(
        name="Probe Radius", description="Radius of the solvent probe in Angstrom (SES and SAS; "
        "1.4 = water)", default=1.4, min=0.0, max=20.0, soft_max=5.0, precision=2, step=10)
    blobbyness: FloatProperty(
        name="Blobbyness", description="Gaussian decay (Gaussian surface; negative, closer to 0 "
        "is blobbier)", default=-0.2, min=-10.0, max=-0.001, precision=3, step=5)
    isovalue: FloatProperty(
        name="Isovalue", description="Gaussian density level of the surface (1.0: an isolated "
        "atom gives its van der Waals sphere)", default=1.0, min=0.001, max=100.0, soft_max=5.0,
        precision=3, step=10)
    keep_cavities: keep_cavities_property(default=False)
    chains: StringProperty(
        name="Chains", description="Chain ids to keep, e.g. \"AB\" or \"A,B\" (empty: all "
        "chains)", default="")
    hetatm: BoolProperty(
        name="HETATM Records", description="Also read HETATM records (ligands, ions)",
        default=False)
    water: BoolProperty(
        name="Waters", description="With HETATM records: also keep water molecules",
        default=False)
    hydrogens: BoolProperty(
        name="Hydrogens", description="Keep hydrogen atoms", default=True)
    model: IntProperty(
        name="Model", description="Which MODEL to read, counted from 1 (0: all models)",
        default=1, min=0, max=100000)

    def draw(self, context):
        box = self.dialog_box("Surface", 'MESH_ICOSPHERE')
        box.prop(self, "method", text="Type")
        box.prop(self, "spacing")
        col = box.column()
        col.active = self.method != 'GAUSSIAN'
        col.prop(self, "probe_radius")
        col = box.column()
        col.active = self.method == 'GAUSSIAN'
        col.prop(self, "blobbyness")
        col.prop(self, "isovalue")
        box.prop(self, "keep_cavities")
        box = self.dialog_box("Atoms", 'FILE_TEXT')
        box.prop(self, "chains")
        box.prop(self, "model")
        box.prop(self, "hetatm")
        row = box.row()
        row.active = self.hetatm
        row.prop(self, "water")
        box.prop(self, "hydrogens")

    def surface_options(self):
        """The pygamer.molecular_surface keyword arguments of this dialog."""
        return dict(method=self.method.lower(), spacing=typed(self.spacing),
                    probe_radius=typed(self.probe_radius), blobbyness=typed(self.blobbyness),
                    isovalue=typed(self.isovalue), keep_cavities=self.keep_cavities,
                    hetatm=self.hetatm, water=self.water, hydrogens=self.hydrogens,
                    model=self.model, chains=self.chains.strip() or None)

    def read_file(self, context, pygamer, name):
        with _Progress(context) as progress:
            mesh, stats = pygamer.molecular_surface(self.filepath, progress=progress,
                                                    **self.surface_options())
        obj, = _add_objects(context, [(os.path.splitext(name)[0], mesh)])
        return (f"{obj.name}: {self.method} surface of {stats['atoms']} atoms from {name}, "
                f"{mesh.n_vertices} vertices, {mesh.n_faces} triangles, volume "
                f"{stats['volume']:.6g} A^3, area {stats['area']:.6g} A^2, {_cavity_text(stats)} "
                f"{'kept' if self.keep_cavities else 'filled'}, grid {stats['spacing']:g} A, "
                f"{stats['seconds']:.2f} s")


def _file_override(key, label, value):
    """{"override_<key>": checkbox "Override <label>", key: value}: value is used instead of the
    file's <label> when the checkbox is on."""
    return optional_value(f"override_{key}", f"Override {label}",
                          f"Use the {label.lower()} below instead of the file's", key, value)


# override_voxel_size + voxel_size, override_origin + origin.
_VolumeGeometryOverrides = property_mixin("VolumeGeometryOverrides", {
    **_file_override("voxel_size", "Voxel Size", FloatVectorProperty(
        name="Voxel Size", description="Voxel size (x, y, z) in the length unit of the mesh",
        size=3, default=(1.0, 1.0, 1.0), min=1e-9, soft_min=1e-4, precision=4)),
    **_file_override("origin", "Origin", FloatVectorProperty(
        name="Origin", description="Position (x, y, z) of the first voxel's centre",
        size=3, default=(0.0, 0.0, 0.0), precision=4, subtype='TRANSLATION')),
})


class GAMER_OT_import_volume(GamerImport, _VolumeGeometryOverrides, Operator):
    """Import a volume (MRC/CCP4 map, TIFF stack, NumPy array) as closed surface mesh(es) in the
    volume's units"""
    bl_idname = "import_scene.gamer_volume"
    bl_label = "Import Volume as GAMer Surface"
    report_name = "Import volume"

    filename_ext = ".mrc"
    filter_glob: StringProperty(default="*.mrc;*.map;*.ccp4;*.rec;*.st;*.tif;*.tiff;*.npy",
                                options={'HIDDEN'})

    mode: EnumProperty(name="Mode", description="How the volume's values define the inside",
                       items=VOLUME_MODES, default='ISOVALUE')
    isovalue: FloatProperty(
        name="Isovalue", description="Grey level of the surface (Grey Level) or threshold "
        "(Threshold Mask), in the file's value units", default=0.5, soft_min=-1e6, soft_max=1e6,
        precision=3)
    inside_above: BoolProperty(
        name="Inside Above", description="The inside is at or above the isovalue (off: at or "
        "below; dark objects on a bright background)", default=True)
    smooth_sigma: FloatProperty(
        name="Pre-smoothing", description="Gaussian pre-smoothing, standard deviation in the "
        "volume's length unit (0: none; not for labels)", default=0.0, min=0.0, soft_max=10.0,
        precision=3, step=10)
    keep_cavities: keep_cavities_property(default=True)
    labels: StringProperty(
        name="Labels", description="Labels to mesh, e.g. \"1 3 4\" (empty: every non-zero "
        "label)", default="")

    def draw(self, context):
        box = self.dialog_box("Surface", 'MESH_ICOSPHERE')
        box.prop(self, "mode")
        col = box.column()
        col.active = self.mode in ('ISOVALUE', 'THRESHOLD')
        col.prop(self, "isovalue")
        col.prop(self, "inside_above")
        col = box.column()
        col.active = self.mode != 'LABELS'
        col.prop(self, "smooth_sigma")
        col.prop(self, "keep_cavities")
        row = box.row()
        row.active = self.mode == 'LABELS'
        row.prop(self, "labels")
        box = self.dialog_box("Voxels", 'LIGHTPROBE_GRID')
        box.prop(self, "override_voxel_size")
        row = box.row()
        row.active = self.override_voxel_size
        row.prop(self, "voxel_size", text="")
        box.prop(self, "override_origin")
        row = box.row()
        row.active = self.override_origin
        row.prop(self, "origin", text="")

    def read_options(self):
        """The voxel-size / origin overrides as pygamer keyword arguments."""
        return dict(spacing=typed3(self.voxel_size) if self.override_voxel_size else None,
                    origin=typed3(self.origin) if self.override_origin else None)

    def surface_options(self):
        """The pygamer.volume_surface keyword arguments of this dialog (not for labels)."""
        return dict(mode=self.mode.lower(), isovalue=typed(self.isovalue),
                    inside_above=self.inside_above, smooth_sigma=typed(self.smooth_sigma),
                    keep_cavities=self.keep_cavities, **self.read_options())

    def label_list(self):
        text = self.labels.replace(",", " ").split()
        try:
            return [int(t) for t in text] or None
        except ValueError:
            raise ValueError(f"labels must be integers separated by spaces or commas, got "
                             f"'{self.labels}'") from None

    def read_file(self, context, pygamer, name):
        stem = os.path.splitext(name)[0]
        if self.mode == 'LABELS':
            # An image without labels (or with one labelled voxel) is refused by pygamer itself,
            # with what to check.
            meshes, stats = pygamer.label_surfaces(self.filepath, self.label_list(),
                                                   **self.read_options())
            parts = [(f"{stem}_label{k}", m) for k, m in sorted(meshes.items())]
        else:
            with _Progress(context) as progress:
                mesh, stats = pygamer.volume_surface(self.filepath, progress=progress,
                                                     **self.surface_options())
            if mesh.n_faces == 0:
                raise ValueError(
                    f"{self.filepath}: no voxel is inside at this setting (mode "
                    f"{self.mode.lower()}, isovalue {self.isovalue:g}); nothing imported")
            parts = [(stem, mesh)]
        objects = _add_objects(context, parts)
        dims = "x".join(str(d) for d in stats["dims"])
        spacing = ", ".join(f"{s:g}" for s in stats["spacing"])
        faces = sum(len(o.data.polygons) for o in objects)
        what = (f"{len(objects)} label surfaces" if self.mode == 'LABELS' else
                f"volume {stats['volume']:.6g}, {stats['inside_voxels']} voxels inside "
                f"({stats['voxel_volume']:.6g}), {_cavity_text(stats)}")
        return (f"{objects[0].name}: {name} ({dims} voxels of {spacing}), {faces} triangles, "
                f"{what}")


def _menu_import(self, context):
    self.layout.operator(GAMER_OT_import_surface.bl_idname,
                         text="Surface mesh as GAMer (.off .obj .ply .stl .mesh .vtk)")
    self.layout.operator(GAMER_OT_import_molecule.bl_idname,
                         text="Molecule as GAMer surface (.pdb/.pqr/.cif)")
    self.layout.operator(GAMER_OT_import_volume.bl_idname,
                         text="Volume as GAMer surface (.mrc/.map/.tif/.tiff/.npy)")


_classes = (GAMER_OT_import_surface, GAMER_OT_import_molecule, GAMER_OT_import_volume)


def register():
    for cls in _classes:
        bpy.utils.register_class(cls)
    bpy.types.TOPBAR_MT_file_import.append(_menu_import)


def unregister():
    bpy.types.TOPBAR_MT_file_import.remove(_menu_import)
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)
