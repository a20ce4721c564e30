"""The seed paper's test problem on a GAMer mesh, solved with FEniCSx (dolfinx 0.5.2, Debian python3-dolfinx).

    du/dt = D lap(u) - u / tau   in the cytosol Omega,   u(x, 0) = 0,
    D du/dn = J_in               on the marked membrane Gamma (inward flux),
    D du/dn = 0                  on the rest of the boundary.

Backward Euler in time, P1 elements in space, a direct solver (MUMPS when PETSc has it). Testing
with v = 1 (which is in the P1 space) gives the discrete balance exactly, up to the linear solver's
round-off:

    (int u^{n+1} - int u^n) / dt = J_in |Gamma| - (1/tau) int u^{n+1}

so `solve` checks it at every step and reports the largest relative residual.

Usage as a script:
    /usr/bin/python3 reaction_diffusion.py MESH.xdmf --marker 30 --out results/ \
        [--D 1 --tau 1 --J 1 --dt 0.05 --steps 10]
MESH.xdmf holds the mesh ("mesh") and facet tags ("facet_tags"), as pygamer's XDMF writer stores them.
"""
import argparse
import json
import pathlib

import numpy as np
import ufl
from mpi4py import MPI
from petsc4py import PETSc

from dolfinx import fem, io
import dolfinx.fem.petsc


def read_mesh(path, mesh_name="mesh", facet_tags_name="facet_tags"):
    """(mesh, facet_tags) from an XDMF file."""
    with io.XDMFFile(MPI.COMM_WORLD, str(path), "r") as xdmf:
        domain = xdmf.read_mesh(name=mesh_name)
        domain.topology.create_connectivity(domain.topology.dim - 1, domain.topology.dim)
        facets = xdmf.read_meshtags(domain, name=facet_tags_name)
    return domain, facets


def solve(domain, facet_tags, membrane_marker, D=1.0, tau=1.0, J_in=1.0, dt=0.05, steps=10,
          out_dir=None, snapshot_every=None, on_snapshot=None):
    """Run the problem; returns a dict with times, total amounts, balance residuals, membrane area and the
    mean concentration on the membrane at the last step (membrane_mean).

    Snapshot steps: every snapshot_every-th step (default steps // 4) and the last one.
    out_dir: when given, the solution at t = 0 and at every snapshot step is written to
    out_dir/solution.xdmf and a summary to out_dir/balance.json.
    on_snapshot: when given, called as on_snapshot(t, u) at every snapshot step (u is the dolfinx
    Function, overwritten by the next step: copy what you keep).
    """
    if membrane_marker not in set(np.unique(facet_tags.values).tolist()):
        raise ValueError(f"no facet carries marker {membrane_marker}; markers present: "
                         f"{sorted(set(facet_tags.values.tolist()))}")
    V = fem.FunctionSpace(domain, ("Lagrange", 1))
    u, v = ufl.TrialFunction(V), ufl.TestFunction(V)
    u_old = fem.Function(V)  # zero initial condition
    u_new = fem.Function(V, name="u")
    ds = ufl.Measure("ds", domain=domain, subdomain_data=facet_tags)
    dx = ufl.dx(domain=domain)
    k, Dc, tc, J = (fem.Constant(domain, PETSc.ScalarType(x)) for x in (dt, D, tau, J_in))
    a = fem.form(u * v * dx + k * Dc * ufl.dot(ufl.grad(u), ufl.grad(v)) * dx + k / tc * u * v * dx)
    L = fem.form(u_old * v * dx + k * J * v * ds(membrane_marker))
    A = dolfinx.fem.petsc.assemble_matrix(a)
    A.assemble()
    b = dolfinx.fem.petsc.create_vector(L)
    solver = PETSc.KSP().create(domain.comm)
    solver.setOperators(A)
    solver.setType("preonly")
    solver.getPC().setType("lu")
    if PETSc.Sys.hasExternalPackage("mumps"):   # on a 67k-vertex cytosol 6 s, PETSc's own LU minutes
        solver.getPC().setFactorSolverType("mumps")

    area = domain.comm.allreduce(fem.assemble_scalar(fem.form(1.0 * ds(membrane_marker))), op=MPI.SUM)
    total = fem.form(u_new * dx)
    writer = None
    if out_dir is not None:
        out_dir = pathlib.Path(out_dir)
        out_dir.mkdir(parents=True, exist_ok=True)
        writer = io.XDMFFile(domain.comm, str(out_dir / "solution.xdmf"), "w")
        writer.write_mesh(domain)
        writer.write_function(u_new, 0.0)
    snapshot_every = snapshot_every or max(1, steps // 4)
    times, amounts, residuals = [0.0], [0.0], []
    for n in range(1, steps + 1):
        with b.localForm() as local:
            local.set(0)
        dolfinx.fem.petsc.assemble_vector(b, L)
        b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
        solver.solve(b, u_new.vector)
        u_new.x.scatter_forward()
        amount = domain.comm.allreduce(fem.assemble_scalar(total), op=MPI.SUM)
        rate = (amount - amounts[-1]) / dt
        expected = J_in * area - amount / tau
        residuals.append(abs(rate - expected) / max(abs(J_in * area), 1e-300))
        times.append(n * dt)
        amounts.append(amount)
        u_old.x.array[:] = u_new.x.array
        if n % snapshot_every == 0 or n == steps:
            if writer is not None:
                writer.write_function(u_new, n * dt)
            if on_snapshot is not None:
                on_snapshot(n * dt, u_new)
    if writer is not None:
        writer.close()
    # The mean concentration on the membrane at the end: the answer that depends on the mesh (the total amount
    # does not: the balance above fixes it by the membrane area).
    membrane_mean = domain.comm.allreduce(fem.assemble_scalar(fem.form(u_new * ds(membrane_marker))),
                                          op=MPI.SUM) / area
    result = {"membrane_area": area, "membrane_mean": membrane_mean, "times": times, "amounts": amounts,
              "balance_residuals": residuals, "max_balance_residual": max(residuals),
              "D": D, "tau": tau, "J_in": J_in, "dt": dt, "steps": steps,
              "membrane_marker": int(membrane_marker)}
    if out_dir is not None:
        (out_dir / "balance.json").write_text(json.dumps(result, indent=2))
    return result, u_new


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("mesh", help="XDMF file with the mesh and its facet tags")
    p.add_argument("--marker", type=int, required=True, help="facet marker of the membrane with the influx")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--D", type=float, default=1.0)
    p.add_argument("--tau", type=float, default=1.0)
    p.add_argument("--J", type=float, default=1.0)
    p.add_argument("--dt", type=float, default=0.05)
    p.add_argument("--steps", type=int, default=10)
    args = p.parse_args()
    domain, facets = read_mesh(args.mesh)
    result, _ = solve(domain, facets, args.marker, args.D, args.tau, args.J, args.dt, args.steps, args.out)
    print(f"membrane area {result['membrane_area']:.6g}; max balance residual "
          f"{result['max_balance_residual']:.2e}; results in {args.out}")


if __name__ == "__main__":
    main()
