"""File > Import > GAMer Batch Results (import_scene.gamer_batch_results): what a pygamer.batch run
made (docs/batch.md), loaded for a person to inspect.

The manifest's objects, or a subset (the N largest, a volume range, the errors), go into a new
collection named after the run's folder. Each meshed object comes in through the surface importer
(import_ops.import_surface), so its face markers (the labels it touches) are boundaries. A failed
object has no surface: it comes in as an empty box over its bounding box (from the voxel size and
origin in the run's summary.json) carrying the error message, so one can see where it is. Every
object carries its row's label, status, message, volume and genus as custom properties.
"""
import importlib
import json
import os

import bpy
from bpy.props import EnumProperty, FloatProperty, IntProperty, StringProperty
from bpy.types import Operator

from . import _pygamer, import_ops, mesh_io

SUBSETS = (
    ('ALL', "All", "Every object that was meshed"),
    ('LARGEST', "Largest", "The largest objects by volume"),
    ('VOLUME', "Volume Range", "The objects with a volume between the minimum and the maximum"),
    ('ERRORS', "Errors Only", "The objects that failed, as empty boxes over their bounding boxes"),
)
# Row columns kept as custom properties of each object (those a row may leave empty are skipped).
ROW_PROPERTIES = ("label", "status", "message", "volume", "area", "genus", "voxels")


def _tag(obj, row):
    for key in ROW_PROPERTIES:
        if row.get(key) is not None:
            obj[f"gamer_batch_{key}"] = row[key]


def _error_box(row, summary, collection):
    """An empty box over a failed object's bounding box (world units), or at the origin when the
    run's input was a folder of meshes (no bounding box)."""
    obj = bpy.data.objects.new(f"{row['name']} (error)", None)
    obj.empty_display_type = 'CUBE'
    source = summary.get("source", {})
    if row.get("bbox_lo") and "voxel_size_xyz" in source:
        size, origin = source["voxel_size_xyz"], source["origin_xyz"]
        # Voxel i spans origin + (i -+ 1/2) x size; the box runs from the first voxel's lower face
        # to the last one's upper face (bbox_hi is exclusive). A unit cube empty spans -1..1.
        lo = [origin[i] + (int(v) - 0.5) * size[i] for i, v in enumerate(row["bbox_lo"].split())]
        hi = [origin[i] + (int(v) - 0.5) * size[i] for i, v in enumerate(row["bbox_hi"].split())]
        obj.location = [(a + b) / 2 for a, b in zip(lo, hi)]
        obj.scale = [(b - a) / 2 for a, b in zip(lo, hi)]
    collection.objects.link(obj)
    return obj


def import_batch_results(context, manifest, subset='ALL', count=20, volume_min=0.0, volume_max=0.0):
    """Load the rows of `manifest` that `subset` selects into a new collection; returns (collection,
    objects). Raises OSError / ValueError (a missing manifest or surface file, an empty range),
    having added nothing."""
    pygamer = _pygamer.load()
    batch = importlib.import_module(f"{pygamer.__name__}.batch")   # the add-on's copy when it bundles one
    rows = batch.read_manifest(manifest)
    if rows and "status" not in rows[0]:
        raise ValueError(f"{manifest}: not a pygamer.batch manifest (it has no status column)")
    chosen = batch.select_rows(rows, largest=count if subset == 'LARGEST' else None,
                               volume_range=(volume_min, volume_max) if subset == 'VOLUME' else None,
                               errors_only=subset == 'ERRORS')
    summary_path = os.path.join(os.path.dirname(manifest), "summary.json")
    summary = {}
    if os.path.exists(summary_path):
        with open(summary_path, encoding="utf-8") as f:
            summary = json.load(f)
    run_name = os.path.basename(os.path.dirname(os.path.abspath(manifest)))
    collection = bpy.data.collections.new(f"Batch {run_name}")
    context.scene.collection.children.link(collection)
    added = []
    try:
        for row in chosen:
            if row["status"] == "error":
                obj = _error_box(row, summary, collection)
            else:
                obj, _, _ = import_ops.import_surface(_In(context, collection), row["surface"])
            _tag(obj, row)
            added.append(obj)
    except (OSError, ValueError, pygamer.MeshError, mesh_io.MeshIOError):
        for obj in added:
            data = obj.data
            bpy.data.objects.remove(obj)
            if data is not None:
                bpy.data.meshes.remove(data)
        bpy.data.collections.remove(collection)
        raise
    return collection, added


class _In:
    """The context import_surface reads (view layer, and the collection to add to)."""

    def __init__(self, context, collection):
        self.view_layer, self.collection = context.view_layer, collection


class GAMER_OT_import_batch_results(import_ops.GamerImport, Operator):
    """Load the objects of a pygamer.batch run (its manifest.csv), or a subset of them, to inspect
    what the batch did"""
    bl_idname = "import_scene.gamer_batch_results"
    bl_label = "Import Batch Results"
    report_name = "Import batch results"

    filename_ext = ".csv"
    filter_glob: StringProperty(default="*.csv", options={'HIDDEN'})
    subset: EnumProperty(name="Objects", items=SUBSETS, default='ALL',
                         description="Which of the manifest's objects to load")
    count: IntProperty(name="Count", description="How many of the largest objects", default=20,
                       min=1, max=100000)
    volume_min: FloatProperty(name="Minimum Volume", description="Smallest volume loaded (the "
                              "input's units cubed)", default=0.0, min=0.0)
    volume_max: FloatProperty(name="Maximum Volume", description="Largest volume loaded",
                              default=1.0e9, min=0.0)

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        layout.prop(self, "subset")
        if self.subset == 'LARGEST':
            layout.prop(self, "count")
        elif self.subset == 'VOLUME':
            layout.prop(self, "volume_min")
            layout.prop(self, "volume_max")

    def read_file(self, context, pygamer, name):
        collection, objects = import_batch_results(context, self.filepath, self.subset, self.count,
                                                   self.volume_min, self.volume_max)
        return f"{collection.name}: {len(objects)} objects from {name}"


def _menu_import(self, context):
    self.layout.operator(GAMER_OT_import_batch_results.bl_idname, text="GAMer Batch Results (manifest.csv)")


def register():
    bpy.utils.register_class(GAMER_OT_import_batch_results)
    bpy.types.TOPBAR_MT_file_import.append(_menu_import)


def unregister():
    bpy.types.TOPBAR_MT_file_import.remove(_menu_import)
    bpy.utils.unregister_class(GAMER_OT_import_batch_results)
