"""smooth_surface's intersection guard through pygamer: the option and its statistics, single-TT
(which unguarded smoothing makes intersect itself), and the protein pipeline at 0.5 A grid spacing
(smooth 10, coarsen_dense x2, smooth 10, normal_smooth), which must end without self-intersections
so tetrahedralize accepts it (test_protein_workflow.py tetrahedralizes the same pipeline at 1.5 A;
at 0.5 A TetGen alone takes minutes)."""
import os
import pathlib

import numpy as np
import pytest

import pygamer

DATA = pathlib.Path(os.environ.get("GAMER_DATA_DIR", "/work/shared/data"))
SOURCE = pathlib.Path(os.environ.get("GAMER_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
SINGLE_TT = DATA / "cell_meshes/cru_ttubule/single-TT.off"


def test_guard_is_an_option_on_by_default_with_its_statistics():
    assert pygamer.SmoothOptions().guard_intersections is True
    assert "guard_intersections=True" in pygamer.smooth_surface.__doc__
    mesh = pygamer.read(SINGLE_TT)
    stats = pygamer.smooth_surface(mesh, iterations=1)
    assert stats["moves_put_back"] > 0 and stats["flips_refused"] >= 0
    assert pygamer.flip_edges(pygamer.read(SINGLE_TT))["rejected_intersection"] == 0


@pytest.mark.parametrize("iterations", [2, 10])
def test_single_tt_stays_clean(iterations):
    clean = pygamer.read(SINGLE_TT)
    assert len(pygamer.self_intersections(clean)) == 0
    unguarded = clean.copy()
    pygamer.smooth_surface(unguarded, iterations=iterations, guard_intersections=False)
    assert len(pygamer.self_intersections(unguarded)) > 0  # what the guard prevents
    pygamer.smooth_surface(clean, iterations=iterations)
    clean.validate()
    assert len(pygamer.self_intersections(clean)) == 0


def test_guard_must_be_a_bool():
    with pytest.raises(ValueError, match="^smooth_surface: option 'guard_intersections' must be True or False, got 'yes'$"):
        pygamer.smooth_surface(pygamer.read(SINGLE_TT), guard_intersections="yes")


def test_protein_pipeline_at_half_angstrom_ends_without_self_intersections():
    protein, _ = pygamer.molecular_surface(SOURCE / "docs/examples/data/2jho.pdb", "ses", spacing=0.5,
                                           keep_cavities=False)
    assert len(pygamer.self_intersections(protein)) == 0
    pygamer.smooth_surface(protein, iterations=10)
    pygamer.coarsen_dense(protein, iterations=2)
    pygamer.smooth_surface(protein, iterations=10)
    pygamer.normal_smooth(protein)
    protein.validate()
    assert protein.n_faces > 100000
    assert len(pygamer.self_intersections(protein)) == 0


def test_coarsen_dense_keeps_vertices_whose_hole_would_intersect():
    # A unit icosphere (level 3, edges ~0.16) over a copy of itself shrunk by 0.5 % (masked, so it
    # stays). Removing an outer vertex fills its hole with chords that dip about 1 - cos(0.16) = 1.3 %
    # below the outer sphere, through the inner one: unguarded coarsening makes pairs, the guard keeps
    # every outer vertex and names the reason. (2JHO at 1 A on the exact grid crossings was this
    # test's input until coarsening stopped making pleats: its fills no longer reach its folds.)
    from test_coarsen import icosphere
    V, F = (np.asarray(a) for a in icosphere(3))
    mesh = pygamer.SurfaceMesh.from_arrays(np.vstack([V, 0.995 * V]), np.vstack([F, F[:, ::-1] + len(V)]))
    assert len(pygamer.self_intersections(mesh)) == 0
    outer = np.arange(2 * len(V)) < len(V)
    unguarded, guarded = mesh.copy(), mesh.copy()
    pygamer.coarsen_dense(unguarded, rate=1e6, mask=outer, guard_intersections=False)
    assert len(pygamer.self_intersections(unguarded)) > 0
    stats = pygamer.coarsen_dense(guarded, rate=1e6, mask=outer)
    guarded.validate()
    assert len(pygamer.self_intersections(guarded)) == 0
    reasons = stats["kept_reasons"].tolist()
    assert reasons.count("would_intersect") == reasons.count("masked") == len(V)
    assert stats["vertices_after"] == stats["vertices_before"]


def test_cap_flips_lift_the_last_caps_of_single_tt_and_can_be_turned_off():
    # Cap flips are made in single-TT's pipeline, and none with cap_flips=False. They were what lifted
    # it above 15 degrees (12.8 without them: caps on one crease that the smoothing sharpened) until
    # the guard put back the moves of a step that together lower the mesh's smallest angle. With
    # them it ends above 15 degrees (24.5). Without them the end is not asserted: with coarsening's
    # 18-degree floor and sliver rounds it is 14.6 (one face of 14.6 / 71 / 94 degrees, no cap), and
    # it moves between 14.6 and 22.7 degrees with coarsen_dense's sliver_angle from 15 to 20.
    assert pygamer.SmoothOptions().cap_flips is True
    results = {}
    for cap_flips in (True, False):
        mesh = pygamer.read(SINGLE_TT)
        first = pygamer.smooth_surface(mesh, iterations=10, cap_flips=cap_flips)
        pygamer.coarsen_dense(mesh, iterations=3)
        second = pygamer.smooth_surface(mesh, iterations=10, cap_flips=cap_flips)
        mesh.validate()
        assert len(pygamer.self_intersections(mesh)) == 0
        results[cap_flips] = (first["cap_flips"] + second["cap_flips"], second["min_angle_after"])
    assert results[True][0] >= 1 and results[True][1] > 15
    assert results[False][0] == 0
    # preserve_ridges never flips a sharp edge, so it makes no cap flip either.
    ridges = pygamer.smooth_surface(pygamer.read(SINGLE_TT), iterations=10, preserve_ridges=True)
    assert ridges["cap_flips"] == 0
    with pytest.raises(ValueError, match="option 'cap_flips' must be True or False"):
        pygamer.smooth_surface(pygamer.read(SINGLE_TT), cap_flips="yes")


def test_normal_smooth_guard_is_an_option_on_by_default_with_its_statistics():
    assert pygamer.NormalSmoothOptions().guard_intersections is True
    assert "guard_intersections=True" in pygamer.normal_smooth.__doc__
    # On single-TT no move of a pass would make faces intersect: the guard must then change nothing.
    guarded, unguarded = pygamer.read(SINGLE_TT), pygamer.read(SINGLE_TT)
    stats = pygamer.normal_smooth(guarded)
    plain = pygamer.normal_smooth(unguarded, guard_intersections=False)
    assert stats["moves_put_back"] == 0 and plain["moves_put_back"] == 0 and stats["vertices_moved"] > 0
    assert np.array_equal(guarded.vertices, unguarded.vertices)
    with pytest.raises(ValueError, match="^normal_smooth: option 'guard_intersections' must be True or False"):
        pygamer.normal_smooth(pygamer.read(SINGLE_TT), guard_intersections="yes")
