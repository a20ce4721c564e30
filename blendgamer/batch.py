"""Headless batch jobs that drive the add-on's own operators, the way a user's clicks do.

    blender -b --factory-startup --python-exit-code 1 -P blendgamer/batch.py -- JOB [options]

Jobs:
  check-topology INPUT [--output DIR]
      Imports a surface mesh (.off .obj .ply .stl .mesh .vtk) as an object, runs GAMer > Mesh Quality >
      Check Topology on it, prints the report, and writes DIR/topology.json and DIR/<name>.blend.
  import-molecule INPUT [--method ses|sas|gaussian] [--spacing A] [--probe-radius A]
                  [--hetatm] [--chains AB] [--enclose box|sphere] [--output DIR]
      Runs File > Import > Molecule as GAMer surface on a .pdb/.pqr/.cif file (and optionally
      GAMer > Tetrahedralization > Add Enclosing Domain around it), prints a JSON summary, and
      writes DIR/surface.json and DIR/<name>.blend.
  protein-workflow INPUT [--spacing A] [--smooth-iterations N] [--coarsen-iterations N]
                   [--margin F] [--box-edge-length A] [--output DIR]
      The seed's protein workflow (Fig. 4) through the add-on's operators: molecular surface,
      conditioning, boundary markers, enclosing box, domains, Tetrahedralize with XDMF, DOLFIN
      XML, VTU and MSH files, surface and tetrahedra quality reports with PNG plots,
      DIR/<name>.blend and DIR/summary.json (blendgamer/workflow_protein.py,
      docs/workflow-protein.md).
  cell-workflow SURFACE [--output DIR] [--tubule-component K] [--steps N ...]
      The seed's cell workflow (Figs. 1 and 3): the organelle surface meshed into a marked cytosol
      by the add-on's operators, then the dolfinx reaction-diffusion solve with its balance check
      (blendgamer/workflow_cell.py, docs/workflow-cell.md).

Jobs with more than a few steps live in their own module of the add-on (JOB_MODULES below), each
with HELP, add_arguments(parser) and run(args) (called with the add-on enabled).

The add-on is taken from the folder this file is in (an installed add-on, an installed extension,
or a source checkout); pygamer from the add-on's bundled copy, or from sys.path (the extension's
installed wheel, or PYTHONPATH=build/python in a checkout).
Exit status is non-zero on any failure, with the reason on stderr. The last line names the output
folder.
"""
import argparse
import importlib
import json
import pathlib
import sys


# Subcommand -> module of the add-on package that implements it.
JOB_MODULES = {
    "protein-workflow": "workflow_protein",
    "cell-workflow": "workflow_cell",
}


def _package_name():
    """The add-on package this file belongs to. Already imported under any name (an installed
    extension is bl_ext.REPO.blendgamer): that name, so the jobs drive the enabled add-on instead of
    registering a second copy; otherwise the folder's name, importable (its parent on sys.path)."""
    here = pathlib.Path(__file__).resolve().parent
    for name, module in list(sys.modules.items()):
        init = getattr(module, "__file__", None)
        if init and pathlib.Path(init).resolve() == here / "__init__.py":
            return name
    if str(here.parent) not in sys.path:
        sys.path.insert(0, str(here.parent))
    return here.name


def _enable_addon():
    """Registers the add-on this file belongs to; returns the package module. An add-on of that
    name enabled in this Blender is already imported, with __addon_enabled__ set (what
    addon_utils.check looks at): then it is used as it is."""
    name = _package_name()
    package = sys.modules.get(name)
    if package is not None and getattr(package, "__addon_enabled__", False):
        return package
    package = importlib.import_module(name)
    package.register()
    return package


def _import_surface(path, package):
    """File > Import > Surface mesh as GAMer, without the file browser (same object, same
    boundaries per marker)."""
    import bpy
    obj, _, _ = package.import_ops.import_surface(bpy.context, str(path))
    return obj


def _operator_result(result, what):
    if 'FINISHED' not in result:
        raise SystemExit(f"{what} did not finish: {sorted(result)}")


def _write_outputs(args, obj, summary, json_name, job):
    """The job's outputs in args.output: the summary as json_name, the scene as <object>.blend;
    the summary and where they are printed."""
    import bpy
    text = json.dumps(summary, indent=2, sort_keys=True)
    out = pathlib.Path(args.output).resolve()
    out.mkdir(parents=True, exist_ok=True)
    (out / json_name).write_text(text + "\n")
    bpy.ops.wm.save_as_mainfile(filepath=str(out / f"{obj.name}.blend"))
    print(text)
    print(f"GAMer batch {job}: outputs in {out}")


def size_field_properties(gradation, max_size=None):
    """The keywords of bpy.ops.gamer.tetrahedralize for a size field at `gradation` from the local
    boundary edge lengths, capped at max_size (None: none); no size field when gradation is None."""
    if gradation is None:
        return {"use_size_field": False}
    return {"use_size_field": True, "use_surface_size": False, "gradation": gradation,
            "use_max_size": max_size is not None, **({"max_size": max_size} if max_size is not None else {})}


def job_check_topology(args):
    import bpy
    package = _enable_addon()
    obj = _import_surface(args.input, package)
    _operator_result(bpy.ops.gamer.check_topology(), "Check Topology")
    report = obj.gamer.topology
    summary = {key: getattr(report, key) for key in report.__annotations__}
    _write_outputs(args, obj, summary, "topology.json", "check-topology")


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
    _write_outputs(args, obj, summary, "surface.json", "import-molecule")


def _module_job(module):
    def run(args):
        _enable_addon()
        module.run(args)
    return run


def main(argv):
    parser = argparse.ArgumentParser(prog="blender -b -P blendgamer/batch.py --", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    jobs = parser.add_subparsers(dest="job", required=True)
    check = jobs.add_parser("check-topology", help="import a surface mesh and run Check Topology")
    check.add_argument("input", help="surface mesh file (.off .obj .ply .stl .mesh .vtk)")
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
    for job, module_name in JOB_MODULES.items():
        module = importlib.import_module(f"{_package_name()}.{module_name}")
        sub = jobs.add_parser(job, help=module.HELP)
        module.add_arguments(sub)
        sub.set_defaults(run=_module_job(module))
    args = parser.parse_args(argv)
    try:
        args.run(args)
    except (OSError, ValueError, RuntimeError) as e:  # pygamer's FileError/MeshError included
        print(f"GAMer batch {args.job}: error: {e}", file=sys.stderr)
        raise SystemExit(1) from None


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
