"""Before/after pictures and numbers for docs/conditioning-guide.md (not a test). For every case
it copies the input mesh, runs the add-on's conditioning operator with the case's values, measures
the result (vertices, faces, smallest angle, volume change against the case's input) and saves a
picture of the same close-up of the mesh (flat shading, every edge drawn) into OUT_DIR/<case>.png.
At the end it prints the numbers as the rows of the guide's tables ("TABLE ..." lines).

    xvfb-run -a -s "-screen 0 1280x1080x24" blender --factory-startup --enable-event-simulate \
        -P screenshot_tutorial_conditioning.py -- OUT_DIR d001_dendrite.obj

(`tools/blender/make_tutorial_screenshots.sh conditioning` does this.) The mesh is the serial-section EM
dendrite d001 (shared/data/cell_meshes, µm); the close-up is one spine: the vertex farthest from
the dendrite's long axis, looked at from the side.
"""
import os
import sys

import bpy
import numpy as np
from mathutils import Vector

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import screenshot_common as shot  # noqa: E402
import screenshot_tutorial_steps as steps  # noqa: E402

OUT, MESH = shot.arguments()[:2]
blendgamer = shot.start_addon()
from blendgamer import _pygamer, mesh_io  # noqa: E402

CROP = (560, 420)          # px of the centre of the viewport kept per picture
tour = steps.Tour(OUT, crop_right=False)
bases = {}                 # name -> object (hidden) that cases start from
rows = []                  # (group, case, label, numbers)
view = {}


def volume(V, F):
    """Enclosed volume of a closed, outward triangle mesh (divergence theorem)."""
    P = V[F]
    return float(np.einsum("ij,ij->i", P[:, 0], np.cross(P[:, 1], P[:, 2])).sum() / 6.0)


def measure(obj):
    a = mesh_io.read_mesh(obj)
    P = a.vertices[a.faces]
    angles = []
    for i in range(3):
        u, w = P[:, (i + 1) % 3] - P[:, i], P[:, (i + 2) % 3] - P[:, i]
        angles.append(np.arctan2(np.linalg.norm(np.cross(u, w), axis=1), (u * w).sum(axis=1)))
    angles = np.degrees(np.stack(angles, axis=1))
    return {"vertices": len(a.vertices), "faces": len(a.faces), "min_angle": float(angles.min()),
            "below_10": int((angles.min(axis=1) < 10).sum()), "volume": volume(a.vertices, a.faces),
            "boundary_edges": boundary_edges(a.faces)}


def boundary_edges(F):
    e = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    _, counts = np.unique(e, axis=0, return_counts=True)
    return int((counts == 1).sum())


def setup_view():
    """Empty scene, the look (flat, edges), the d001 dendrite as base 'raw', the close-up."""
    bpy.context.preferences.view.smooth_view = 0
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    space = bpy.context.space_data
    steps.wireframe_look(space)
    space.overlay.wireframe_opacity = 0.8
    space.overlay.show_floor = space.overlay.show_axis_x = space.overlay.show_axis_y = False
    space.overlay.show_text = False
    space.show_gizmo = False
    space.show_region_ui = space.show_region_toolbar = False
    space.shading.light = 'STUDIO'
    pygamer = _pygamer.load()
    mesh = pygamer.read(MESH)
    raw = mesh_io.new_object("base raw", mesh.vertices, mesh.faces, mesh.markers)
    V = np.asarray(mesh.vertices)
    centre = V.mean(axis=0)
    X = V - centre
    axis = np.linalg.svd(X[::10], full_matrices=False)[2][0]       # the dendrite's long axis
    radial = X - np.outer(X @ axis, axis)
    tip = int(np.argmax(np.linalg.norm(radial, axis=1)))           # the tip of the longest spine
    out = radial[tip] / np.linalg.norm(radial[tip])
    side = np.cross(axis, out)
    target = V[tip] - 0.45 * out
    view.update(target=target, eye=side + 0.35 * axis + 0.2 * out, tip=V[tip], out=out)
    hide(raw)
    bases["raw"] = raw


def hide(obj):
    obj.hide_set(True)
    obj.hide_render = True


def look():
    r3d = bpy.context.space_data.region_3d
    r3d.view_perspective = 'PERSP'
    r3d.view_location = Vector(view["target"])
    r3d.view_rotation = Vector(view["eye"]).normalized().to_track_quat('Z', 'Y')
    r3d.view_distance = 1.6
    steps.clip(bpy.context.space_data, r3d.view_distance)


def make_base(name, source, op=None, **options):
    """A hidden base object: a copy of `source` after op(**options)."""
    obj = copy_of(bases[source], "base " + name)
    if op is not None:
        getattr(bpy.ops.gamer, op)(**options)
    hide(obj)
    bases[name] = obj


def make_holed_base():
    """The raw dendrite smoothed, with two holes cut near the spine: faces within 0.05 and 0.12 µm
    of two surface points (a small and a large hole for Fill Holes)."""
    src = bases["smoothed"]
    a = mesh_io.read_mesh(src)
    V, F = a.vertices, a.faces
    keep = np.ones(len(F), dtype=bool)
    centroids = V[F].mean(axis=1)
    for offset, radius in ((0.25, 0.05), (0.6, 0.12)):
        point = view["tip"] - offset * view["out"]
        near = V[np.argmin(np.linalg.norm(V - point, axis=1))]
        keep &= np.linalg.norm(centroids - near, axis=1) > radius
    used, inverse = np.unique(F[keep].ravel(), return_inverse=True)
    obj = mesh_io.new_object("base holed", V[used], inverse.reshape(-1, 3).astype(np.int32))
    hide(obj)
    bases["holed"] = obj


def copy_of(base, name):
    obj = base.copy()
    obj.data = base.data.copy()
    obj.name = name
    bpy.context.scene.collection.objects.link(obj)
    obj.hide_set(False)
    steps.select_only(obj)
    return obj


def case(group, name, label, source, ops=(), reference=None):
    """Queues one case: copy of `source`, the operators (op id, options) in order, measure, shoot.
    The volume change is against `reference` (default `source`)."""
    def run():
        keep = {o.name for o in bases.values()}
        for obj in [o for o in bpy.data.objects if o.name not in keep]:
            bpy.data.objects.remove(obj)
        obj = copy_of(bases[source], name)
        for op, options in ops:
            getattr(bpy.ops.gamer, op)(**options)
            if op == "fill_holes":
                bpy.ops.gamer.show_marker_colors()
                bpy.context.space_data.shading.color_type = 'VERTEX'
        if not any(op == "fill_holes" for op, _ in ops):
            bpy.context.space_data.shading.color_type = 'MATERIAL'
        before = measure(bases[reference or source])
        after = measure(obj)
        after["volume_change"] = 100.0 * (after["volume"] - before["volume"]) / before["volume"]
        rows.append((group, name, label, after))
        steps.select_only()            # unselected: edges drawn dark, not in the selection colour
        look()
    tour.call(run)
    tour.shot(name)
    tour.call(crop_last, name)


def crop_last(name):
    """Keeps the CROP-sized centre of the viewport's drawing region of the last picture."""
    win, area, reg = shot.view3d()
    path = os.path.join(tour.out_dir, name + ".png")
    rgb = steps.read_png(path)
    cx = reg.x + reg.width // 2
    cy = win.height - (reg.y + reg.height // 2)        # image rows count from the top
    w, h = CROP
    steps.write_png(path, np.ascontiguousarray(rgb[cy - h // 2:cy + h // 2, cx - w // 2:cx + w // 2]))


def print_tables():
    for group, name, label, n in rows:
        change = "open" if n["boundary_edges"] else f"{n['volume_change']:+.2f} %"
        print(f"TABLE {group} | ![{label}](images/conditioning/{name}.png) | {label} | "
              f"{n['vertices']:,} | {n['min_angle']:.1f}° | {n['below_10']:,} | {change} | "
              f"{n['boundary_edges']} |")


tour.call(setup_view)
tour.call(make_base, "smoothed", "raw", "smooth_surface", iterations=10)
tour.call(make_holed_base)

RAW = "the EM mesh as read"
case("smooth", "raw", RAW, "raw")
for it in (2, 6, 20, 50):
    case("smooth", f"smooth-it{it}", f"Smooth, Iterations {it}", "raw",
         [("smooth_surface", {"iterations": it})])
for angle in (60, 30):
    case("ridges", f"ridges-{angle}", f"Smooth 6, Preserve Ridges, Ridge Angle {angle}°", "raw",
         [("smooth_surface", {"iterations": 6, "preserve_ridges": True, "ridge_angle": angle})])
for rings in (1, 4):
    case("rings", f"rings-{rings}", f"Smooth 6, LST Rings {rings}", "raw",
         [("smooth_surface", {"iterations": 6, "rings": rings})])
SMOOTHED = "Smooth 10 (the input of the coarsening cases)"
case("dense", "smoothed", SMOOTHED, "smoothed")
for rate in (1.2, 1.6, 2.5):
    case("dense", f"dense-rate{rate}", f"Coarse Dense, Rate {rate}", "smoothed",
         [("coarsen_dense", {"rate": rate})])
for weight in (5, 20):
    case("dense", f"dense-weight{weight}", f"Coarse Dense, Rate 1.6, Weight {weight}", "smoothed",
         [("coarsen_dense", {"weight": weight})])
case("dense", "dense-it3", "Coarse Dense, Rate 1.6, Iterations 3", "smoothed",
     [("coarsen_dense", {"iterations": 3})])
for rate in (0.016, 0.1, 0.3):
    case("flat", f"flat-rate{rate}", f"Coarse Flat, Rate {rate}", "smoothed",
         [("coarsen_flat", {"rate": rate})])
for k in (0.0, 1.0, 4.0):
    case("normal", f"normal-k{k:g}", f"Normal Smooth, Anisotropy k {k:g}", "raw",
         [("normal_smooth", {"anisotropy": k})])
# An open mesh has no volume: the hole cases are compared with the smoothed mesh before the cut.
case("holes", "holed", "two holes cut into the smoothed mesh", "holed", reference="smoothed")
case("holes", "holes-20", "Fill Holes, Max Hole Edges 20", "holed",
     [("fill_holes", {"max_hole_edges": 20})], reference="smoothed")
case("holes", "holes-1000-m7", "Fill Holes, Max Hole Edges 1000, Marker 7", "holed",
     [("fill_holes", {"max_hole_edges": 1000, "marker": 7})], reference="smoothed")
for it in (1, 2):
    case("refine", f"refine-{it}", f"Refine, Iterations {it}", "smoothed",
         [("refine", {"iterations": it})])
tour.call(print_tables)
tour.start()
