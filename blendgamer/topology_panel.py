"""Layout of the Mesh Quality panel's own rows: Check Topology and the topology of the last check,
problems in the alert colour (the panel class is in panels.py; its sub-panels in quality_panels.py)."""


def draw_mesh_quality(layout, context):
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
