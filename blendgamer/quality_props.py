"""Mesh Quality panel data (no behaviour): thresholds, curvature display settings on the scene
(Scene.gamer_quality) and the findings of the last checks on each object (Object.gamer_findings)."""
import bpy
from bpy.props import (CollectionProperty, EnumProperty, FloatProperty, IntProperty, PointerProperty,
                       StringProperty)
from bpy.types import PropertyGroup

from .compat import blend_relative_path_options
from .findings import select_active_finding

CHECK_ITEMS = (
    ('ALL', "All Checks", "Run every check below"),
    ('ANGLES', "Angles", "Faces with an angle below the minimum or above the maximum"),
    ('WAGON_WHEELS', "Wagon Wheels", "Vertices with at least N edges"),
    ('DEGENERATE', "Degenerate", "Edges shorter and faces thinner than the tolerance x mean edge length"),
    ('INTERSECTIONS', "Self-Intersections", "Faces that cross or touch a non-adjacent face (exact test)"),
    ('SOLID', "Solid", "Boundary, non-manifold and inconsistently wound edges, non-manifold vertices"),
)
METHOD_ITEMS = (
    ('mdsb', "MDSB", "Cotangent Laplacian and angle defect (Meyer, Desbrun, Schroeder, Barr 2003)"),
    ('jet', "Jets", "Least-squares fit of an osculating jet (Cazals, Pouget 2005)"),
)
QUANTITY_ITEMS = (
    ('mean', "Mean", "Mean curvature H = (k1 + k2) / 2 (positive where convex)"),
    ('gaussian', "Gaussian", "Gaussian curvature K = k1 k2"),
    ('k1', "k1", "Larger principal curvature"),
    ('k2', "k2", "Smaller principal curvature"),
    ('deviatoric', "Deviatoric", "(k1 - k2) / 2, zero where umbilic"),
)
SIGNED = {'mean', 'gaussian', 'k1', 'k2'}


class GAMerFinding(PropertyGroup):
    """One line of the findings list: a kind of problem and the elements that have it."""
    label: StringProperty(name="Finding", description="What was found", default="")
    check: StringProperty(name="Check", description="Which check found it", default="")
    domain: EnumProperty(name="Domain", description="Kind of the offending elements",
                         items=(('VERT', "Vertices", ""), ('EDGE', "Edges", ""), ('FACE', "Faces", "")),
                         default='VERT')
    count: IntProperty(name="Count", description="Number of offending elements", default=0, min=0)
    indices: StringProperty(name="Indices", description="Blender indices of the offending elements, "
                            "space separated", default="")


class GAMerFindings(PropertyGroup):
    items: CollectionProperty(type=GAMerFinding)
    active_index: IntProperty(name="Active Finding", description="Click a finding to select its "
                              "elements in Edit Mode", default=0, min=0, update=select_active_finding)
    summary: StringProperty(name="Summary", description="One line about the last checks", default="")


class GAMerQualitySettings(PropertyGroup):
    min_angle: FloatProperty(name="Min Angle", description="Faces with a smaller angle are reported (degrees)",
                             default=15.0, min=0.0, max=60.0)
    max_angle: FloatProperty(name="Max Angle", description="Faces with a larger angle are reported (degrees)",
                             default=150.0, min=60.0, max=180.0)
    wagon_wheel_valence: IntProperty(name="Wagon Wheel N", description="Vertices with at least this many "
                                     "edges are reported", default=8, min=3, max=1000)
    degeneracy_tolerance: FloatProperty(name="Degeneracy Tolerance", description="Edges shorter and faces "
                                        "thinner than this times the mean edge length are degenerate",
                                        default=1e-4, min=0.0, max=1.0, precision=6)
    report_path: StringProperty(name="Report", description="Path stem of the report files "
                                "(.json, .txt, _angles.png, ...); '//' is the .blend's folder",
                                default="//gamer_report", subtype='FILE_PATH',
                                options=blend_relative_path_options())
    curvature_method: EnumProperty(name="Method", description="Curvature estimator", items=METHOD_ITEMS,
                                   default='mdsb')
    curvature_quantity: EnumProperty(name="Quantity", description="What to store and show",
                                     items=QUANTITY_ITEMS, default='mean')
    smoothing_passes: IntProperty(name="Smoothing", description="Passes averaging k1 and k2 over the "
                                  "1-ring", default=0, min=0, max=100)
    range_mode: EnumProperty(name="Range", description="How the colour range is chosen",
                             items=(('PERCENTILE', "Percentiles", "Between two percentiles of the values"),
                                    ('FIXED', "Fixed", "Between a fixed minimum and maximum")),
                             default='PERCENTILE')
    percentile_low: FloatProperty(name="Low %", description="Lower percentile of the colour range",
                                  default=2.0, min=0.0, max=100.0)
    percentile_high: FloatProperty(name="High %", description="Upper percentile of the colour range",
                                   default=98.0, min=0.0, max=100.0)
    fixed_min: FloatProperty(name="Min", description="Lower end of the fixed colour range", default=-1.0)
    fixed_max: FloatProperty(name="Max", description="Upper end of the fixed colour range", default=1.0)
    histogram_path: StringProperty(name="Histogram File", description="If set, the histogram PNG is also "
                                   "saved here", default="", subtype='FILE_PATH',
                                   options=blend_relative_path_options())


_classes = (GAMerFinding, GAMerFindings, GAMerQualitySettings)


def register():
    for cls in _classes:
        bpy.utils.register_class(cls)
    bpy.types.Scene.gamer_quality = PointerProperty(type=GAMerQualitySettings)
    bpy.types.Object.gamer_findings = PointerProperty(type=GAMerFindings)


def unregister():
    del bpy.types.Object.gamer_findings
    del bpy.types.Scene.gamer_quality
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)
