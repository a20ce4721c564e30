"""Headless batch jobs that drive the add-on's own operators, the way a user's clicks do.

    blender -b --factory-startup --python-exit-code 1 -P blendgamer/batch.py -- JOB [options]

Jobs:
  check-topology INPUT [--output DIR]
      Imports a surface mesh (.off .obj .ply .stl) as an object, runs GAMer > Mesh Quality >
      Check Topology on it, prints the report, and writes DIR/topology.json and DIR/<name>.blend.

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


def main(argv):
    parser = argparse.ArgumentParser(prog="blender -b -P blendgamer/batch.py --", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    jobs = parser.add_subparsers(dest="job", required=True)
    check = jobs.add_parser("check-topology", help="import a surface mesh and run Check Topology")
    check.add_argument("input", help="surface mesh file (.off .obj .ply .stl)")
    check.add_argument("--output", default="gamer-output", help="output folder (default: gamer-output)")
    check.set_defaults(run=job_check_topology)
    args = parser.parse_args(argv)
    try:
        args.run(args)
    except (OSError, ValueError, RuntimeError) as e:  # pygamer's FileError/MeshError included
        print(f"GAMer batch {args.job}: error: {e}", file=sys.stderr)
        raise SystemExit(1) from None


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
