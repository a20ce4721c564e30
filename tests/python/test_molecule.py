"""pygamer molecule bindings: readers, molecular surfaces, enclosing domains (arrays in, arrays out)."""
import os
import shutil
import subprocess

import numpy as np
import pytest

import pygamer
from pygamer import _core, _validate

DATA = os.environ.get("GAMER_DATA_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "..", "shared", "data"))
PROTEINS = os.path.join(DATA, "proteins")


def options(cls, **values):
    """A C++ options struct with these values (the rest at their defaults)."""
    return _validate.options(cls, values, cls.__name__)


def check_closed_oriented(V, F):
    """Every undirected edge in exactly two faces, used once in each direction; positive volume."""
    assert F.dtype == np.int32 and V.dtype == np.float64 and V.shape[1] == 3
    e = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    directed = {tuple(x) for x in e.tolist()}
    assert len(directed) == len(e), "a directed edge is used twice"
    assert all((b, a) in directed for a, b in directed), "boundary edge"
    assert len(np.unique(V, axis=0)) == len(V), "duplicate vertices"
    vol = np.einsum("ij,ij->i", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])).sum() / 6
    assert vol > 0
    return vol


def test_read_molecule_arrays():
    m = _core.read_molecule(os.path.join(PROTEINS, "1crn.pdb"))
    assert m["xyz"].shape == (327, 3)
    assert m["radius"].shape == (327,)
    assert m["element"][:2] == ["N", "C"]
    assert m["resname"][0] == "THR" and m["chain"][0] == "A"
    assert np.all(m["radius"] > 0)
    q = _core.read_molecule(os.path.join(PROTEINS, "1ajj.pqr"))
    assert q["has_radii"] and q["radius"][0] == pytest.approx(1.85)
    h = _core.read_molecule(os.path.join(PROTEINS, "2jho.pdb"), options(_core.MoleculeReadOptions, hetatm=True))
    assert "FE" in h["element"]
    assert h["xyz"].shape[0] > _core.read_molecule(os.path.join(PROTEINS, "2jho.pdb"))["xyz"].shape[0]


def test_read_molecule_errors_are_file_errors(tmp_path):
    bad = tmp_path / "bad.pdb"
    bad.write_text("ATOM      1  N   GLY A   1       1.000   2.000   3.00x\n")
    with pytest.raises(pygamer.FileError, match=r"bad.pdb:1: bad z coordinate"):
        _core.read_molecule(str(bad))
    with pytest.raises(OSError):
        _core.read_molecule(str(tmp_path / "missing.pqr"))


def test_molecular_surface_methods_and_stats():
    m = _core.read_molecule(os.path.join(PROTEINS, "1crn.pdb"))
    vols = {}
    for method in ("gaussian", "sas", "ses"):
        V, F, st = _core.molecular_surface(m["xyz"], m["radius"],
                                           options(_core.MolecularSurfaceOptions, method=method, spacing=0.8))
        vols[method] = check_closed_oriented(V, F)
        assert st["spacing"] == 0.8
        assert st["faces"] == len(F) and st["vertices"] == len(V)
        assert st["volume"] == pytest.approx(vols[method])
    assert vols["sas"] > vols["ses"]  # SAS encloses the SES
    with pytest.raises(pygamer.MeshError, match="unknown molecular surface method"):
        _core.molecular_surface(m["xyz"], m["radius"], options(_core.MolecularSurfaceOptions, method="vdw"))
    with pytest.raises(ValueError, match="radius must have shape"):
        _core.molecular_surface(m["xyz"], m["radius"][:-1])


def test_single_atom_gaussian_is_sphere():
    V, F, st = _core.molecular_surface(np.zeros((1, 3)), np.array([1.5]),
                                       options(_core.MolecularSurfaceOptions, method="gaussian", spacing=0.15))
    vol = check_closed_oriented(V, F)
    assert vol == pytest.approx(4 / 3 * np.pi * 1.5**3, rel=0.01)
    # The default edge_margin (0.25) moves each vertex along its lattice edge by up to a quarter of
    # it (a body diagonal: 0.25 * sqrt(3) * spacing) off the interpolated crossing; the crossings
    # themselves are within 0.02 of the sphere.
    assert np.allclose(np.linalg.norm(V, axis=1), 1.5, atol=0.02 + 0.25 * np.sqrt(3) * 0.15)
    exact, _, _ = _core.molecular_surface(np.zeros((1, 3)), np.array([1.5]), options(
        _core.MolecularSurfaceOptions, method="gaussian", spacing=0.15, edge_margin=0.0))
    assert np.allclose(np.linalg.norm(exact, axis=1), 1.5, atol=0.02)


def test_progress_and_cancel():
    calls = []
    _core.molecular_surface(np.zeros((1, 3)), np.array([1.5]), progress=lambda f, msg: calls.append(f) or True)
    assert calls[0] == 0.0 and calls[-1] == 1.0
    with pytest.raises(pygamer.Cancelled):
        _core.molecular_surface(np.zeros((1, 3)), np.array([1.5]), progress=lambda f, msg: False)


@pytest.mark.skipif(shutil.which("pdb2pqr") is None, reason="pdb2pqr not installed (Debian package pdb2pqr)")
def test_pdb2pqr_round_trip(tmp_path):
    out = tmp_path / "1crn.pqr"
    subprocess.run(["pdb2pqr", "--ff=AMBER", os.path.join(PROTEINS, "1crn.pdb"), str(out)], check=True,
                   capture_output=True)
    m = _core.read_molecule(str(out))
    assert sum(e != "H" for e in m["element"]) == 327
    V, F, st = _core.molecular_surface(m["xyz"], m["radius"], options(_core.MolecularSurfaceOptions, spacing=0.7))
    check_closed_oriented(V, F)
    assert 4000 < st["volume"] < 8000


def test_enclosing_box_and_sphere():
    m = _core.read_molecule(os.path.join(PROTEINS, "1crn.pdb"))
    V, F, _ = _core.molecular_surface(m["xyz"], m["radius"], options(_core.MolecularSurfaceOptions, spacing=1.0))
    BV, BF, BM, st = _core.enclosing_box([(V, F)], options(_core.EnclosingDomainOptions, margin=5.0, relative=False,
                                                           marker=3))
    vol = check_closed_oriented(BV, BF)
    size = np.array(st["hi"]) - np.array(st["lo"])
    assert vol == pytest.approx(np.prod(size))
    assert np.allclose(st["lo"], V.min(axis=0) - 5.0)
    assert np.all(BM == 3)
    assert st["mean_edge"] == pytest.approx(st["edge_length"], rel=0.15)
    SV, SF, SM, ss = _core.enclosing_sphere([(V, F)], options(_core.EnclosingDomainOptions, margin=0.1))
    check_closed_oriented(SV, SF)
    assert np.all(np.linalg.norm(V - np.array(ss["centre"]), axis=1) < ss["radius"])
    with pytest.raises(ValueError, match="out of range"):
        _core.enclosing_box([(V, F + len(V))])
