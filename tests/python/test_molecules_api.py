"""pygamer-level wrappers of molecules, volumes and enclosing domains (bindings/pygamer/molecules.py):
they must give SurfaceMesh objects equal to the array functions' output, pass options through,
and fail with messages naming what is wrong."""
import os

import numpy as np
import pytest

import pygamer
from pygamer import _core, _validate

DATA = os.environ.get("GAMER_DATA_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "..",
                                                     "shared", "data"))
PDB = os.path.join(DATA, "proteins", "2jho.pdb")
MITO = os.path.join(DATA, "volumes", "mitograph", "123002002001.tif")


def signed_volume(V, F):
    return float(np.einsum("ij,ij->i", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])).sum() / 6)


def check_surface(mesh):
    """Closed, manifold, consistently oriented, positive volume; returns the volume."""
    assert isinstance(mesh, pygamer.SurfaceMesh)
    mesh.validate()
    t = mesh.topology()
    assert t["closed"] and t["manifold"] and t["consistently_oriented"], t
    assert len(t["isolated_vertices"]) == 0
    vol = signed_volume(mesh.vertices, mesh.faces)
    assert vol > 0
    return vol


def ball(n=20, r=6.0, centre=None):
    z, y, x = np.mgrid[0:n, 0:n, 0:n].astype(np.float32)
    c = (n - 1) / 2 if centre is None else centre
    return np.sqrt((x - c) ** 2 + (y - c) ** 2 + (z - c) ** 2) < r


# ---- molecules --------------------------------------------------------------------------------

def test_molecular_surface_from_path_equals_array_call():
    mesh, stats = pygamer.molecular_surface(PDB, "ses", spacing=1.0)
    check_surface(mesh)
    m = _core.read_molecule(PDB)
    o = _core.MolecularSurfaceOptions()
    o.method, o.spacing = "ses", 1.0
    V, F, st = _core.molecular_surface(m["xyz"], m["radius"], o)
    # Same vertices and triangles as the array function (from_arrays keeps the vertex rows).
    assert np.array_equal(mesh.vertices, V)
    assert np.array_equal(mesh.faces, F)
    assert stats["vertices"] == mesh.n_vertices and stats["faces"] == mesh.n_faces
    assert stats["atoms"] == len(m["xyz"]) == len(stats["molecule"]["xyz"])
    assert stats["spacing"] == 1.0
    assert stats["volume"] == pytest.approx(signed_volume(V, F))
    assert np.all(mesh.markers == 0)


def test_molecule_inputs_and_options_pass_through():
    m = pygamer.read_molecule(PDB)
    a, _ = pygamer.molecular_surface(m, method="sas", spacing=1.5, marker=7)
    b, _ = pygamer.molecular_surface((m["xyz"], m["radius"]), method="sas", spacing=1.5, marker=7)
    assert np.array_equal(a.vertices, b.vertices) and np.array_equal(a.faces, b.faces)
    assert np.all(a.markers == 7)
    # A larger probe inflates the SAS: more volume.
    big, st_big = pygamer.molecular_surface(m, method="sas", spacing=1.5, probe_radius=2.0)
    assert st_big["volume"] > signed_volume(a.vertices, a.faces)
    g, st = pygamer.molecular_surface(m, method="gaussian", spacing=1.0, blobbyness=-0.5)
    check_surface(g)
    with pytest.raises(TypeError, match="need a file path"):
        pygamer.molecular_surface(m, hetatm=True)
    with pytest.raises(TypeError, match="molecule must be"):
        pygamer.molecular_surface(42)


def test_edge_margin_moves_vertices_along_their_edges_only():
    """edge_margin (default 0.25) keeps vertices off the grid samples; 0 gives the exact crossings.
    The triangles are the same, each vertex moves by at most a quarter of a body diagonal."""
    m = pygamer.read_molecule(PDB)
    kept, st = pygamer.molecular_surface(m, spacing=1.0)
    exact, _ = pygamer.molecular_surface(m, spacing=1.0, edge_margin=0.0)
    assert np.array_equal(kept.faces, exact.faces)
    assert np.abs(kept.vertices - exact.vertices).max() > 0.1
    assert np.linalg.norm(kept.vertices - exact.vertices, axis=1).max() <= 0.25 * np.sqrt(3) + 1e-12
    f = (kept.vertices - np.asarray(st["grid_origin"])) / st["spacing"]
    assert np.linalg.norm(f - np.round(f), axis=1).min() >= 0.25 - 1e-9
    for bad in (-0.1, 0.5):
        with pytest.raises(ValueError, match=r"edge_margin must be in \[0, 0.5\)"):
            pygamer.molecular_surface(m, spacing=1.0, edge_margin=bad)


def test_read_molecule_chain_filter_and_hetatm():
    every = pygamer.read_molecule(PDB)
    chains = sorted(set(every["chain"]))
    first = chains[0]
    only = pygamer.read_molecule(PDB, chains=first)
    assert set(only["chain"]) == {first}
    assert len(pygamer.read_molecule(PDB, chains=[first])["xyz"]) == len(only["xyz"])
    assert len(pygamer.read_molecule(PDB, chains=f"{first},Z")["xyz"]) == len(only["xyz"])
    het = pygamer.read_molecule(PDB, hetatm=True)
    assert len(het["xyz"]) > len(every["xyz"]) and het["hetatm"].any()
    assert not every["hetatm"].any()
    noh = pygamer.read_molecule(PDB, hydrogens=False)
    assert "H" not in noh["element"]


def test_malformed_molecule_names_file_and_line(tmp_path):
    bad = tmp_path / "bad.pdb"
    lines = open(PDB).read().splitlines()
    atoms = [i for i, line in enumerate(lines) if line.startswith("ATOM")]
    k = atoms[2]
    lines[k] = lines[k][:38] + "   x.000" + lines[k][46:]
    bad.write_text("\n".join(lines) + "\n")
    with pytest.raises(pygamer.FileError, match=rf"bad\.pdb:{k + 1}: bad y coordinate"):
        pygamer.molecular_surface(str(bad))


# ---- volumes ----------------------------------------------------------------------------------

def test_volume_mask_and_threshold_volume_equals_voxels(tmp_path):
    grey = ball().astype(np.float32) * 100 + 10      # 110 inside, 10 outside
    mask, st = pygamer.volume_surface(grey > 50, "mask", spacing=(0.5, 0.5, 2.0))
    vol = check_surface(mask)
    n = int((grey > 50).sum())
    assert st["inside_voxels"] == n
    assert vol == pytest.approx(n * 0.5 * 0.5 * 2.0, rel=0.03)
    thr, st_t = pygamer.volume_surface(grey, "threshold", isovalue=50, spacing=(0.5, 0.5, 2.0))
    assert np.array_equal(thr.vertices, mask.vertices) and np.array_equal(thr.faces, mask.faces)
    # inside_above=False: the outside of the ball (the grid's complement) is now the inside.
    inv, st_i = pygamer.volume_surface(grey, "threshold", isovalue=50, inside_above=False)
    assert st_i["inside_voxels"] == grey.size - n
    # From a file: .npy with voxel size and origin overrides.
    path = tmp_path / "ball.npy"
    np.save(path, grey)
    f, st_f = pygamer.volume_surface(path, isovalue=50, spacing=2.0, origin=(10, 0, 0))
    g, _ = pygamer.volume_surface(grey, isovalue=50)
    assert np.allclose(f.vertices, g.vertices * 2.0 + [10, 0, 0])
    assert st_f["path"] == str(path) and st_f["origin"] == (10.0, 0.0, 0.0)
    assert st_f["spacing"] == (2.0, 2.0, 2.0)


def test_volume_tiff_stack_threshold():
    if not os.path.exists(MITO):
        pytest.skip("mitograph data missing")
    v = pygamer.read_volume(MITO)
    mesh, st = pygamer.volume_surface(MITO, "threshold", isovalue=90)
    vol = check_surface(mesh)
    n = int((v["data"] >= 90).sum())
    assert st["inside_voxels"] == n
    voxel = float(np.prod(v["spacing"]))
    assert vol == pytest.approx(n * voxel, rel=0.03)


def test_volume_errors(tmp_path):
    with pytest.raises(ValueError, match=r"3D array indexed \[z, y, x\]"):
        pygamer.volume_surface(np.zeros((4, 4)))
    with pytest.raises(ValueError, match="spacing must be positive"):
        pygamer.volume_surface(np.zeros((4, 4, 4)), spacing=(1, 0, 1))
    with pytest.raises(TypeError, match="need a file path"):
        pygamer.volume_surface(np.zeros((4, 4, 4)), dims=(4, 4, 4))
    bad = tmp_path / "short.npy"
    np.save(bad, np.zeros((4, 4, 4), dtype=np.float32))
    bad.write_bytes(bad.read_bytes()[:-10])
    with pytest.raises(pygamer.FileError, match="short.npy"):
        pygamer.volume_surface(bad)
    # raw files go through dims / dtype
    raw = tmp_path / "x.raw"
    raw.write_bytes((ball(8, 3) * 1).astype(np.uint8).tobytes())
    m, st = pygamer.volume_surface(raw, "mask", dims=(8, 8, 8), dtype="uint8")
    check_surface(m)
    assert st["inside_voxels"] == int(ball(8, 3).sum())


def test_label_surfaces_share_interfaces():
    lab = np.zeros((12, 12, 16), dtype=np.float32)
    lab[2:10, 2:10, 2:8] = 1
    lab[2:10, 2:10, 8:14] = 3
    meshes, st = pygamer.label_surfaces(lab, spacing=0.5)
    assert sorted(meshes) == [1, 3] == st["labels"]
    for label, mesh in meshes.items():
        vol = check_surface(mesh)
        assert vol == pytest.approx((lab == label).sum() * 0.125, rel=0.05)
    # Markers: the label across each face. The 1|3 interface has as many faces on both sides.
    assert set(np.unique(meshes[1].markers)) == {0, 3}
    assert set(np.unique(meshes[3].markers)) == {0, 1}
    assert (meshes[1].markers == 3).sum() == (meshes[3].markers == 1).sum() > 0
    only, _ = pygamer.label_surfaces(lab, labels=[3])
    assert sorted(only) == [3] and set(np.unique(only[3].markers)) == {0}


# ---- enclosing domains ------------------------------------------------------------------------

def _two_balls():
    a, _ = pygamer.volume_surface(ball(14, 4), "mask")
    b, _ = pygamer.volume_surface(ball(14, 4), "mask", origin=(20, 5, -3))
    return a, b


def test_enclosing_box_contains_with_margin():
    a, b = _two_balls()
    pts = np.vstack([a.vertices, b.vertices])
    lo, hi = pts.min(0), pts.max(0)
    box, st = pygamer.enclosing_box([a, b], margin=2.0, relative=False, marker=5,
                                    return_stats=True)
    check_surface(box)
    assert np.allclose(box.vertices.min(0), lo - 2.0) and np.allclose(box.vertices.max(0), hi + 2.0)
    assert np.all(box.markers == 5)
    rel = pygamer.enclosing_box((a.vertices, a.faces), margin=0.25)
    side = (a.vertices.max(0) - a.vertices.min(0)).max()
    assert np.allclose(rel.vertices.min(0), a.vertices.min(0) - 0.25 * side)
    assert np.all(rel.markers == 1)                  # C++ default marker
    # Edge length matching the enclosed surfaces (st["mean_edge"] within 15 % of the target).
    e = np.concatenate([a.faces[:, [0, 1]], a.faces[:, [1, 2]], a.faces[:, [2, 0]]])
    mean_a = np.linalg.norm(a.vertices[e[:, 0]] - a.vertices[e[:, 1]], axis=1).mean()
    assert st["edge_length"] == pytest.approx(mean_a, rel=0.01)
    assert st["mean_edge"] == pytest.approx(st["edge_length"], rel=0.15)


def test_enclosing_sphere_contains_every_vertex():
    a, b = _two_balls()
    s, st = pygamer.enclosing_sphere([a, b], margin=1.5, relative=False, return_stats=True)
    check_surface(s)
    c = np.array(st["centre"])
    r_in = np.linalg.norm(np.vstack([a.vertices, b.vertices]) - c, axis=1).max()
    # Every enclosed vertex is at least the margin inside the sphere's vertices' radius.
    assert np.linalg.norm(s.vertices - c, axis=1).min() >= r_in + 1.5 - 1e-9


def test_enclosing_errors():
    with pytest.raises(ValueError, match="meshes is empty"):
        pygamer.enclosing_box([])
    with pytest.raises(TypeError, match=r"meshes\[1\] must be"):
        a, _ = _two_balls()
        pygamer.enclosing_box([a, 3])


def test_option_defaults_live_in_the_cxx_structs_only():
    """The array functions take the C++ options structs instead of keyword defaults of their own
    (one default per fact), and the wrappers' docstrings quote the structs' defaults."""
    for fn, cls in ((_core.read_molecule, _core.MoleculeReadOptions),
                    (_core.molecular_surface, _core.MolecularSurfaceOptions),
                    (_core.volume_surface, _core.VolumeSurfaceOptions),
                    (_core.enclosing_box, _core.EnclosingDomainOptions),
                    (_core.enclosing_sphere, _core.EnclosingDomainOptions),
                    (_core.tet_quality, _core.TetQualityOptions)):
        signature = fn.__doc__.splitlines()[0]
        assert cls.__name__ in signature, signature
        assert [f for f in _validate.fields(cls) if f"{f}:" in signature] == [], signature
    surface = _core.MolecularSurfaceOptions()
    for name in ("spacing", "probe_radius", "blobbyness", "isovalue", "edge_margin", "marker"):
        assert f"({getattr(surface, name)!r}" in pygamer.molecular_surface.__doc__, name
    assert f"default_radius ({_core.RadiusOptions().default_radius!r} A" in pygamer.read_molecule.__doc__
    assert f"the box ({_core.EnclosingDomainOptions().margin!r})" in pygamer.enclosing_box.__doc__
