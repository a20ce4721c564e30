"""A SMART model on a mesh GAMer made, using the membrane curvature GAMer wrote next to it.

    build/venv/smart/bin/python docs/examples/smart_model.py MESH.xml CURVATURE.xdmf|.xml \\
        [--cytosol 1] [--membrane 2] [--k 1.0] [--dt 0.05] [--steps 4]

SMART (fenics-smart 2.3, Spatial Modeling Algorithms for Reactions and Transport) reads the DOLFIN XML
mesh, its compartments from mesh.domains() and the curvature file through its own ParentMesh. The
model: a membrane species R whose initial density is the local mean curvature ("curv", 1/um), released
into the cytosol as a volume species A by R -> A at rate k:

    dR/dt = -k R on the membrane,  R(0) = curv;   dA/dt = D lap A in the cytosol, D dA/dn = k R there.

Prints one JSON line: the times, the total of R over the membrane (molecules) and of A over the
cytosol (uM um^3) at each of them, and the membrane's area. Backward Euler makes the total of R
exactly (1 + k dt)^-n times its start, the start is the integral of the curvature (1/r x area on a
sphere of radius r), and every molecule R loses is in A (1 uM um^3 = 602.214 molecules).

Two adjustments to Debian 12's FEniCS, both outside SMART's code: Debian's dolfin (2019.2.0.dev0)
names the submesh constructor MeshView.create, which later dolfin renamed create_meshview (the name
SMART 2.2 and later call), so the old name is given the new one; and SMART's model tables (printed
when print_verbose_info is on) fail with Debian's pandas 1.5 and Pint 0.19 ("object of type 'float'
has no len()"), so they are turned off. docs/exports.md has the details.
"""
import argparse
import json

import dolfin
from smart import config, mesh, model
from smart.model_assembly import Compartment, Parameter, Reaction, Species, sbmodel_from_locals
from smart.units import unit

if not hasattr(dolfin, "create_meshview"):
    dolfin.create_meshview = dolfin.MeshView.create


def build(cytosol, membrane, k):
    um, sec, uM, molecule = unit.um, unit.sec, unit.uM, unit.molecule
    objects = [
        Compartment("Cyto", 3, um, cytosol),
        Compartment("Membrane", 2, um, membrane),
        Species("A", 0.0, uM, 1.0, um**2 / sec, "Cyto"),
        Species("R", "curv", molecule / um**2, 0.0, um**2 / sec, "Membrane"),   # R(0) = curvature
        Parameter("k", k, 1 / sec),
        Reaction("release", ["R"], ["A"], param_map={"on": "k"}, reaction_type="mass_action_forward"),
    ]
    return sbmodel_from_locals(objects)


def totals(m):
    """(total R over the membrane, total A over the cytosol) of the current solution."""
    out = []
    for name in ("R", "A"):
        u = m.sc[name].u["u"]
        out.append(dolfin.assemble(u * dolfin.dx(u.function_space().mesh())))
    return out


def run(mesh_xml, curvature, cytosol=1, membrane=2, k=1.0, dt=0.05, steps=4):
    pc, sc, cc, rc = build(cytosol, membrane, k)
    parent = mesh.ParentMesh(str(mesh_xml), "xml", "parent_mesh", curvature=str(curvature))
    conf = config.Config()
    conf.flags.update({"print_verbose_info": False})
    conf.solver.update({"final_t": dt * steps, "initial_dt": dt, "time_precision": 6})
    m = model.Model(pc, sc, cc, rc, conf, parent)
    m.initialize()
    surface = m.sc["R"].u["u"].function_space().mesh()
    r, a = totals(m)
    result = {"t": [float(m.t)], "R": [r], "A": [a],
              "membrane_area": dolfin.assemble(dolfin.Constant(1.0) * dolfin.dx(surface))}
    while m.t < m.final_t:
        m.monolithic_solve()
        r, a = totals(m)
        result["t"].append(float(m.t))
        result["R"].append(r)
        result["A"].append(a)
    return result


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("mesh", help="DOLFIN XML mesh with its markers (pygamer.write_tet's dolfin_xml)")
    p.add_argument("curvature", help="the curvature next to it (<stem>_curvature.xdmf or .xml)")
    p.add_argument("--cytosol", type=int, default=1, help="cell marker of the cytosol (default 1)")
    p.add_argument("--membrane", type=int, default=2, help="face marker of the membrane (default 2)")
    p.add_argument("--k", type=float, default=1.0, help="release rate, 1/s (default 1)")
    p.add_argument("--dt", type=float, default=0.05, help="time step, s (default 0.05)")
    p.add_argument("--steps", type=int, default=4, help="time steps (default 4)")
    a = p.parse_args()
    print(json.dumps(run(a.mesh, a.curvature, a.cytosol, a.membrane, a.k, a.dt, a.steps)))


if __name__ == "__main__":
    main()
