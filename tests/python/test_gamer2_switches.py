"""The TetGen switch strings of GAMer 2's makeTetMesh, parsed into our tetrahedralize options; refused
switches name themselves; the options reach TetGen (a volume bound holds, Y keeps the surface, no A
means no region markers)."""
import numpy as np
import pytest

import pygamer
from pygamer import _tetgen_switches


@pytest.mark.parametrize("switches, expected", [
    ("q1.3/10O8/7AC", dict(quality=True, max_radius_edge_ratio=1.3, min_dihedral_angle=10.0, optimization_level=8,
                           keep_input_surface=False)),
    ("q1.1/15O10/2ACVY", dict(quality=True, max_radius_edge_ratio=1.1, min_dihedral_angle=15.0, optimization_level=10,
                              extra_switches="O10/2", quiet=False, keep_input_surface=True)),
    ("q1.3/10a1O8/7AYCQ", dict(quality=True, max_radius_edge_ratio=1.3, min_dihedral_angle=10.0, max_volume=1.0,
                               optimization_level=8, keep_input_surface=True)),
    ("-pqAY", dict(quality=True, max_radius_edge_ratio=2.0, min_dihedral_angle=0.0, keep_input_surface=True)),
    ("pAT1e-10", dict(quality=False, keep_input_surface=False, epsilon=1e-10)),
])
def test_gamer2_switch_strings_become_our_options(switches, expected):
    options, _ = _tetgen_switches.parse(switches)
    assert options == expected


@pytest.mark.parametrize("switches, letter", [
    ("q1.3/10O8/7ACo2", "o"), ("pq1.3r", "r"), ("pqd", "d"), ("pqk", "k"), ("pqAYE", "E"), ("pqAm", "m"),
    ("pqAU", "U"),
])
def test_refused_and_unknown_switches_raise_naming_the_switch(switches, letter):
    with pytest.raises(ValueError, match=f"switch '{letter}'"):
        pygamer.makeTetMesh([pygamer.surfacemesh.cube(1)], switches)


@pytest.mark.parametrize("switches, message", [
    ("q1.3/10O8/7A#", "expected a switch letter"), ("pqC3", "takes no number"), ("pY2", "takes no number"), ("pqT", "needs a tolerance"),
])
def test_malformed_switch_strings_raise(switches, message):
    with pytest.raises(ValueError, match=message):
        _tetgen_switches.parse(switches)


def test_switches_must_be_a_string():
    with pytest.raises(TypeError, match="switch string"):
        pygamer.makeTetMesh([pygamer.surfacemesh.cube(1)], 1.3)


def cell_volumes(tetmesh):
    V, T = tetmesh.mesh.vertices, tetmesh.mesh.cells
    a, b, c, d = (V[T[:, i]] for i in range(4))
    return np.einsum("ij,ij->i", b - a, np.cross(c - a, d - a)) / 6


def test_a_bounds_the_volume_globally_and_by_region_only_when_given():
    # Without Y: TetGen may then split the surface, which a tetrahedron on it needs to meet a bound.
    cube = pygamer.surfacemesh.cube(3)
    root = cube.getRoot()
    root.marker = 7
    root.volumeConstraint = 0.05
    root.useVolumeConstraint = True
    bounded = pygamer.makeTetMesh([cube], "pq1.3Aa")
    assert cell_volumes(bounded).max() <= 0.05 * (1 + 1e-9)
    assert set(bounded.mesh.cell_markers.tolist()) == {7}
    unbounded = pygamer.makeTetMesh([cube], "pq1.3A")
    assert cell_volumes(unbounded).max() > 0.05          # without a, TetGen ignored the region bound
    global_bound = pygamer.makeTetMesh([cube], "pq1.3a0.02A")
    assert cell_volumes(global_bound).max() <= 0.02 * (1 + 1e-9)
    assert np.sum(cell_volumes(global_bound)) == pytest.approx(8.0)


def test_without_A_the_tetrahedra_get_no_region_marker():
    cube = pygamer.surfacemesh.cube(2)
    cube.getRoot().marker = 7
    assert set(pygamer.makeTetMesh([cube], "pq1.3Y").mesh.cell_markers.tolist()) == {0}


def test_a_hole_gets_no_tetrahedra_and_an_open_surface_is_refused():
    outer = pygamer.surfacemesh.cube(3)
    outer.scale(3)
    outer.getRoot().marker = 5
    hole = pygamer.surfacemesh.sphere(3)
    hole.getRoot().ishole = True
    tets = pygamer.makeTetMesh([outer, hole], "q1.3/10O8/7AYC")
    V, T = tets.mesh.vertices, tets.mesh.cells
    centroids = V[T].mean(axis=1)
    assert np.linalg.norm(centroids, axis=1).min() > 0.9
    assert np.sum(cell_volumes(tets)) == pytest.approx(216 - hole.getVolume(), rel=1e-9)
    hole.fillHoles()  # nothing to fill: still closed
    opened = pygamer.surfacemesh.sphere(2)
    opened_mesh = opened.mesh
    cut = pygamer.SurfaceMesh.from_arrays(opened_mesh.vertices, opened_mesh.faces[1:])
    with pytest.raises(pygamer.MeshError):
        pygamer.makeTetMesh([pygamer.gamer2.SurfaceMesh(cut)], "pq1.3AY")
