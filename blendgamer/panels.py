"""The GAMer tab of the 3D viewport sidebar (layout only; no computation here)."""
import bpy
from bpy.types import Panel

from . import _pygamer, boundary_panel, conditioning_panel, domain_panel, info, tet_panel
from .panel_text import wrapped_labels


class GAMerPanelMixin:
    """Shared placement of every GAMer panel: 3D viewport, sidebar (N panel), "GAMer" tab."""
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = "GAMer"


def _placeholder(layout, *lines):
    col = layout.column(align=True)
    for i, line in enumerate(lines):
        col.label(text=line, icon='INFO' if i == 0 else 'BLANK1')


class GAMER_PT_surface_conditioning(GAMerPanelMixin, Panel):
    bl_label = "Surface Mesh Conditioning"
    bl_idname = "GAMER_PT_surface_conditioning"
    bl_order = 0

    def draw(self, context):
        conditioning_panel.draw_conditioning(self.layout, context)


class GAMER_PT_mesh_quality(GAMerPanelMixin, Panel):
    bl_label = "Mesh Quality"
    bl_idname = "GAMER_PT_mesh_quality"
    bl_order = 1

    def draw(self, context):
        layout = self.layout
        settings = context.scene.gamer
        col = layout.column()
        col.prop(settings, "ngon_handling")
        col.prop(settings, "select_offenders")
        op = col.operator("gamer.check_topology", icon='MESH_DATA')
        op.ngon_handling = settings.ngon_handling
        op.select_offenders = settings.select_offenders

        obj = context.active_object
        if obj is None:
            return
        report = obj.gamer.topology
        if report.error:
            box = layout.box()
            box.label(text="Last check failed:", icon='ERROR')
            box.label(text=report.error)
            return
        if not report.checked:
            layout.label(text="Not checked yet")
            return
        box = layout.box()
        box.label(text=f"Topology of '{report.mesh_name}'", icon='MESH_DATA')
        # (label, value, is a problem): problem rows are drawn in the alert colour (red).
        rows = (
            ("Vertices", str(report.n_vertices), False),
            ("Edges", str(report.n_edges), False),
            ("Triangles", str(report.n_faces), False),
            ("Components", str(report.components), False),
            ("Boundary edges", str(report.boundary_edges), report.boundary_edges > 0),
            ("Non-manifold edges", str(report.nonmanifold_edges), report.nonmanifold_edges > 0),
            ("Non-manifold verts", str(report.nonmanifold_vertices),
             report.nonmanifold_vertices > 0),
            ("Isolated verts", str(report.isolated_vertices), report.isolated_vertices > 0),
            ("Orientable", "yes" if report.orientable else "no", not report.orientable),
            ("Consistent winding", "yes" if report.consistently_oriented else
             f"no: {report.inconsistent_edges}", not report.consistently_oriented),
            ("Euler characteristic", str(report.euler_characteristic), False),
        )
        col = box.column(align=True)
        for label, value, problem in rows:
            split = col.split(factor=0.75)
            split.alert = problem
            split.label(text=label)
            split.label(text=value)
        if report.duplicate_faces:
            box.label(text=f"{report.duplicate_faces} duplicate faces ignored", icon='ERROR')
        if report.n_triangulated:
            box.label(text=f"{report.n_triangulated} n-gons triangulated", icon='INFO')


class GAMER_PT_boundary_marking(GAMerPanelMixin, Panel):
    bl_label = "Boundary Marking"
    bl_idname = "GAMER_PT_boundary_marking"
    bl_order = 2

    def draw(self, context):
        boundary_panel.draw_boundary_marking(self.layout, context)


class GAMER_PT_tetrahedralization(GAMerPanelMixin, Panel):
    bl_label = "Tetrahedralization"
    bl_idname = "GAMER_PT_tetrahedralization"
    bl_order = 3

    def draw(self, context):
        domain_panel.draw_domains(self.layout, context)
        self.layout.operator("gamer.add_enclosing_domain", icon='CUBE')
        tet_panel.draw_tet_settings(self.layout, context)


class GAMER_PT_info(GAMerPanelMixin, Panel):
    bl_label = "Info"
    bl_idname = "GAMER_PT_info"
    bl_order = 4

    def draw(self, context):
        layout = self.layout
        col = layout.column(align=True)
        col.label(text="BlendGAMer " + ".".join(map(str, info.ADDON_VERSION)))
        version = _pygamer.version()
        if version is None:
            col.label(text="pygamer: not available", icon='ERROR')
            # Why, in full (for a module built for another Python: both versions and the
            # download that fits); every operator fails with the same text.
            wrapped_labels(layout, context, _pygamer.error(), alert=True)
        else:
            col.label(text=f"pygamer {version}")
        layout.label(text="Please cite GAMer:")
        for citation in info.CITATIONS:
            box = layout.box()
            wrapped_labels(box, context, citation["text"])
            box.operator("wm.url_open", text="Open DOI", icon='URL').url = citation["url"]


_classes = (GAMER_PT_surface_conditioning, GAMER_PT_mesh_quality, GAMER_PT_boundary_marking,
            GAMER_PT_tetrahedralization, GAMER_PT_info)


# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
