"""Headless batch jobs that drive the add-on's own operators, the way a user's clicks do.

    blender -b --factory-startup --python-exit-code 1 -P blendgamer/batch.py -- JOB [options]

Jobs:
  check-topology INPUT [--output DIR]
      Imports a surface mesh (.off .obj .ply .stl) as an object, runs GAMer > Mesh Quality >
      Check Topology on it, prints the report, and writes DIR/topology.json and DIR/<name>.blend.
  import-molecule INPUT [--method ses|sas|gaussian] [--spacing A] [--probe-radius A]
                  [--hetatm] [--chains AB] [--enclose box|sphere] [--output DIR]
      Runs File > Import > Molecule as GAMer surface on a .pdb/.pqr/.cif file (and optionally
      GAMer > Tetrahedralization > Add Enclosing Domain around it), prints a JSON summary, and
      writes DIR/surface.json and DIR/<name>.blend.
  cell-workflow SURFACE [--output DIR] [...]
      The cell workflow, meshing by the add-on's operators, then the dolfinx solve (workflow_cell.py).

The add-on is taken from the folder this file is in (an installed add-on or a source checkout);
pygamer from the add-on's bundled copy or from sys.path (PYTHONPATH=build/python in a checkout).
Exit status is non-zero on any failure, with the reason on stderr. The last line names the output
folder.
"""
import argparse
import json
import pathlib
import sys


def _enable_addon():
    """Imports and registers the add-on this file belongs to; returns the package module."""
    import importlib
    import addon_utils
    here = pathlib.Path(__file__).resolve().parent
    name = here.name
    loaded, enabled = addon_utils.check(name)
    if enabled:
        return importlib.import_module(name)
    if str(here.parent) not in sys.path:
        sys.path.insert(0, str(here.parent))
    package = importlib.import_module(name)
    package.register()
    return package


def _package_module(name):
    """A module of the add-on this file belongs to, imported without registering the add-on."""
    import importlib
    here = pathlib.Path(__file__).resolve().parent
    if str(here.parent) not in sys.path:
        sys.path.insert(0, str(here.parent))
    package = importlib.import_module(here.name)
    if not hasattr(package, "__addon_enabled__"):   # imported, not enabled: as addon_utils marks it
        package.__addon_enabled__ = False
    return importlib.import_module(f"{here.name}.{name}")


def _import_surface(path, package):
    import bpy
    pygamer = package._pygamer.load()
    mesh = pygamer.read(path)
    obj = package.mesh_io.new_object(pathlib.Path(path).stem, mesh.vertices, mesh.faces, mesh.markers)
    for other in bpy.context.view_layer.objects:
        other.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj
    return obj


def _operator_result(result, what):
    if 'FINISHED' not in result:
        raise SystemExit(f"{what} did not finish: {sorted(result)}")


def job_check_topology(args):
    import bpy
    package = _enable_addon()
    obj = _import_surface(args.input, package)
    _operator_result(bpy.ops.gamer.check_topology(), "Check Topology")
    report = obj.gamer.topology
    summary = {key: getattr(report, key) for key in report.__annotations__}
    out = pathlib.Path(args.output).resolve()
    out.mkdir(parents=True, exist_ok=True)
    (out / "topology.json").write_text(json.dumps(summary, indent=2, sort_keys=True) + "\n")
    bpy.ops.wm.save_as_mainfile(filepath=str(out / f"{obj.name}.blend"))
    print(json.dumps(summary, indent=2, sort_keys=True))
    print(f"GAMer batch check-topology: outputs in {out}")


def _summary(obj, package):
    pygamer = package._pygamer.load()
    arrays = package.mesh_io.read_mesh(obj, world=True)
    topo = pygamer.SurfaceMesh.from_arrays(arrays.vertices, arrays.faces).topology()
    import numpy as np
    V, F = arrays.vertices, arrays.faces
    volume = float(np.einsum("ij,ij->i", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])).sum() / 6)
    return {"object": obj.name, "vertices": len(V), "faces": len(F), "volume": volume,
            "closed": bool(topo["closed"]), "manifold": bool(topo["manifold"]),
            "consistently_oriented": bool(topo["consistently_oriented"]),
            "components": int(topo["components"]),
            "markers": sorted(int(m) for m in set(arrays.markers.tolist()))}


def job_import_molecule(args):
    import bpy
    package = _enable_addon()
    for other in list(bpy.data.objects):     # the startup scene's cube, camera and light
        bpy.data.objects.remove(other)
    opts = dict(filepath=str(pathlib.Path(args.input).resolve()), method=args.method.upper(),
                spacing=args.spacing, probe_radius=args.probe_radius, hetatm=args.hetatm,
                chains=args.chains)
    _operator_result(bpy.ops.import_scene.gamer_molecule(**opts), "Import molecule")
    obj = bpy.context.active_object
    summary = {"surface": _summary(obj, package)}
    if args.enclose:
        _operator_result(bpy.ops.gamer.add_enclosing_domain(shape=args.enclose.upper()),
                         "Add Enclosing Domain")
        summary["domain"] = _summary(bpy.context.active_object, package)
    out = pathlib.Path(args.output).resolve()
    out.mkdir(parents=True, exist_ok=True)
    (out / "surface.json").write_text(json.dumps(summary, indent=2, sort_keys=True) + "\n")
    bpy.ops.wm.save_as_mainfile(filepath=str(out / f"{obj.name}.blend"))
    print(json.dumps(summary, indent=2, sort_keys=True))
    print(f"GAMer batch import-molecule: outputs in {out}")


def main(argv):
    parser = argparse.ArgumentParser(prog="blender -b -P blendgamer/batch.py --", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    jobs = parser.add_subparsers(dest="job", required=True)
    check = jobs.add_parser("check-topology", help="import a surface mesh and run Check Topology")
    check.add_argument("input", help="surface mesh file (.off .obj .ply .stl)")
    check.add_argument("--output", default="gamer-output", help="output folder (default: gamer-output)")
    check.set_defaults(run=job_check_topology)
    mol = jobs.add_parser("import-molecule", help="mesh a molecule through the import operator")
    mol.add_argument("input", help="structure file (.pdb .ent .pqr .cif .mmcif)")
    mol.add_argument("--method", choices=("ses", "sas", "gaussian"), default="ses")
    mol.add_argument("--spacing", type=float, default=0.5, help="grid spacing in A (default 0.5)")
    mol.add_argument("--probe-radius", type=float, default=1.4, help="probe radius in A (1.4)")
    mol.add_argument("--hetatm", action="store_true", help="also read HETATM records")
    mol.add_argument("--chains", default="", help="chain ids to keep, e.g. AB (default: all)")
    mol.add_argument("--enclose", choices=("box", "sphere"), default=None,
                     help="also add an enclosing domain around the surface")
    mol.add_argument("--output", default="gamer-output", help="output folder (default: gamer-output)")
    mol.set_defaults(run=job_import_molecule)
    _package_module("workflow_cell").add_job(jobs)
    args = parser.parse_args(argv)
    try:
        args.run(args)
    except (OSError, ValueError, RuntimeError) as e:  # pygamer's FileError/MeshError included
        print(f"GAMer batch {args.job}: error: {e}", file=sys.stderr)
        raise SystemExit(1) from None


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
