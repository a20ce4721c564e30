"""pygamer._core.tetrahedralize: arrays in, arrays out; volumes, markers, errors, crash isolation."""
import os
import re
import signal
import threading
import time

import numpy as np
import pytest

import pygamer
from pygamer import _core, tet_report
from tet_meshes import box, icosphere, surface_volume, tet_volumes, coord_key, nested_mesh


def test_nested_volumes_and_markers():
    mesh, b, s = nested_mesh(_core)
    V, T, cm = mesh["vertices"], mesh["cells"], mesh["cell_markers"]
    assert V.dtype == np.float64 and V.shape[1] == 3
    assert T.dtype == np.int32 and T.shape[1] == 4 and cm.shape == (len(T),)
    vol = tet_volumes(V, T)
    assert (vol > 0).all()
    vs = surface_volume(s["V"], s["F"])
    assert abs(vol[cm == 2].sum() - vs) <= 1e-9 * vs
    assert abs(vol[cm == 1].sum() - (64 - vs)) <= 1e-9 * 64
    # The marked faces of the result are exactly the marked input faces, with their markers.
    got = {coord_key(V, f): int(m) for f, m in zip(mesh["faces"], mesh["face_markers"]) if m != 0}
    want = {}
    for d in (b, s):
        for f, m in zip(d["F"], d["markers"]):
            if m != 0:
                want[coord_key(d["V"], f)] = int(m)
    assert got == want
    st = mesh["stats"]
    assert st["num_cells"] == len(T) and st["num_regions"] == 2 and "q1.3/10" in st["switches"]
    assert st["tetgen_seconds"] > 0 and st["total_seconds"] >= st["tetgen_seconds"]


def vertex_marker_groups(mesh):
    """{marker: set of vertex coordinates}."""
    groups = {}
    for p, m in zip(mesh["vertices"], mesh["vertex_markers"]):
        groups.setdefault(int(m), set()).add(tuple(float(x) for x in p))
    return groups


def coords(d, rows=None):
    return {tuple(float(x) for x in d["V"][i]) for i in (range(len(d["V"])) if rows is None else rows)}


@pytest.mark.parametrize("isolate", [True, False])
def test_vertex_markers_nested_spheres(isolate):
    # Inner sphere 20 inside outer sphere 10: with Y the surfaces get no Steiner points, so the vertices
    # marked 20 / 10 are exactly the input vertices of each sphere; all others are interior (0).
    outer, inner = icosphere((0, 0, 0), 2.0, 2, 10), icosphere((0.1, 0, 0), 1.0, 2, 20)
    mesh = _core.tetrahedralize([dict(outer, marker=1), dict(inner, marker=2)], isolate=isolate)
    vm = mesh["vertex_markers"]
    assert vm.dtype == np.int32 and vm.shape == (len(mesh["vertices"]),)
    groups = vertex_marker_groups(mesh)
    assert set(groups) == {0, 10, 20}
    assert groups[20] == coords(inner) and groups[10] == coords(outer)
    assert np.count_nonzero(vm) == len(outer["V"]) + len(inner["V"])  # distinct surface vertices
    interior = np.array(sorted(groups[0]))
    assert (np.linalg.norm(interior, axis=1) < 2.0 - 1e-3).all()


@pytest.mark.parametrize("isolate", [True, False])
def test_vertex_markers_hole_and_meeting_markers(isolate):
    # A hole's surface vertices carry its face marker; where the 5 faces marked 21 meet faces marked 20,
    # the larger marker wins; the vertices of the unmarked box face are on marked faces too.
    b = box((-2, -2, -2), (2, 2, 2), 10)
    b["markers"][3] = 0
    s = icosphere((0, 0, 0), 1.0, 1, 20)
    s["markers"][:5] = 21
    mesh = _core.tetrahedralize([dict(b, marker=1), dict(s, is_hole=True)], isolate=isolate)
    groups = vertex_marker_groups(mesh)
    on_21 = set(s["F"][:5].ravel().tolist())
    assert groups[21] == coords(s, sorted(on_21))
    assert groups[20] == coords(s, sorted(set(range(len(s["V"]))) - on_21))
    assert groups[10] == coords(b)
    # The unmarked-boundary value applies to vertices of unmarked faces only.
    b["markers"][:] = 0
    mesh = _core.tetrahedralize([dict(b, marker=1), dict(s, is_hole=True)], isolate=isolate,
                                unmarked_boundary_vertex_marker=99)
    assert vertex_marker_groups(mesh)[99] == coords(b)


def test_hole_gets_no_tets():
    b, s = box((-2, -2, -2), (2, 2, 2)), icosphere((0, 0, 0), 1.0, 1)
    mesh = _core.tetrahedralize([dict(b, marker=3), dict(s, is_hole=True)])
    V, T = mesh["vertices"], mesh["cells"]
    centroids = V[T].mean(axis=1)
    w = _core.winding_number(s["V"], s["F"], centroids)
    assert (np.abs(w) < 0.5).all()
    assert set(mesh["cell_markers"].tolist()) == {3}
    assert abs(tet_volumes(V, T).sum() - (64 - surface_volume(s["V"], s["F"]))) < 64e-9
    assert mesh["stats"]["num_holes"] == 1


def test_options_keywords_and_object():
    b = box((0, 0, 0), (1, 1, 1))
    opt = _core.TetOptions()
    assert opt.max_radius_edge_ratio == 1.3 and opt.min_dihedral_angle == 10.0 and opt.keep_input_surface
    assert opt.optimization_level == 2 and opt.max_volume is None and not opt.second_order
    mesh = _core.tetrahedralize([b], max_volume=0.01, keep_input_surface=False)
    assert tet_volumes(mesh["vertices"], mesh["cells"]).max() <= 0.01 * (1 + 1e-9)
    assert "a0.01" in mesh["stats"]["switches"]
    opt.second_order = True
    mesh = _core.tetrahedralize([b], opt)
    assert mesh["edge_nodes"].shape == (len(mesh["cells"]), 6)
    with pytest.raises(ValueError, match="unknown option 'max_volumen'"):
        _core.tetrahedralize([b], max_volumen=1)


def test_input_validation_messages():
    b = box((0, 0, 0), (1, 1, 1))
    with pytest.raises(ValueError, match=r"domains\[0\]\['F'\] must be an \(m, 3\) array"):
        _core.tetrahedralize([{"V": b["V"], "F": b["F"][:, :2]}])
    with pytest.raises(ValueError, match=r"refers to vertex 8 of 8"):
        _core.tetrahedralize([{"V": b["V"], "F": b["F"] + 1}])
    with pytest.raises(ValueError, match="unknown key 'hole'"):
        _core.tetrahedralize([dict(b, hole=True)])
    with pytest.raises(ValueError, match=r"markers'\] must be a \(12,\) array"):
        _core.tetrahedralize([dict(b, markers=np.zeros(3))])


def test_self_intersection_error_names_faces():
    a, c = box((0, 0, 0), (2, 2, 2)), box((1, 1, 1), (3, 3, 3))
    V = np.vstack([a["V"], c["V"]])
    F = np.vstack([a["F"], c["F"] + 8])
    with pytest.raises(pygamer.MeshError, match=r"domain 0 is self-intersecting: faces \d+ and \d+"):
        _core.tetrahedralize([{"V": V, "F": F}])
    with pytest.raises(pygamer.MeshError, match=r"surfaces of domains 0 and 1 cross: face \d+ of domain 0"):
        _core.check_tet_domains([a, c])


def test_region_points_thin_shell():
    outer, inner = icosphere((0, 0, 0), 1.0, 2), icosphere((0, 0, 0), 0.98, 2)
    pts = _core.find_region_points([outer, inner])
    p = pts[0][0]
    assert 0.98 * 0.95 < np.linalg.norm(p) < 1.0  # inside the shell (icosphere faces cut the sphere a bit)
    assert abs(_core.winding_number(inner["V"], inner["F"], pts[0])[0]) < 0.5
    assert abs(_core.winding_number(outer["V"], outer["F"], pts[0])[0] - 1) < 1e-6


@pytest.mark.parametrize("fault,message", [("abort", "TetGen crashed (signal 6"), ("segfault", "TetGen crashed (signal 11"),
                                           ("oom", "out of memory"), ("throw", "internal error (error 2)"),
                                           ("exit", "exit status 7")])
def test_crash_leaves_python_alive(fault, message):
    b = box((0, 0, 0), (1, 1, 1))
    _core._set_tetgen_child_fault(fault)
    try:
        with pytest.raises(pygamer.MeshError, match=re.escape(message)):
            _core.tetrahedralize([b])
    finally:
        _core._set_tetgen_child_fault("none")
    assert len(_core.tetrahedralize([b])["cells"]) > 0


def test_time_limit_and_cancel():
    b = box((0, 0, 0), (1, 1, 1))
    _core._set_tetgen_child_fault("hang")
    try:
        t0 = time.time()
        with pytest.raises(pygamer.MeshError, match="time limit of 0.3 s"):
            _core.tetrahedralize([b], time_limit=0.3)
        assert time.time() - t0 < 5
        seen = []
        with pytest.raises(pygamer.Cancelled):
            _core.tetrahedralize([b], progress=lambda f, msg: seen.append((f, msg)) or len(seen) < 4)
        # An exception in the callback cancels too and comes back as itself.
        def boom(f, msg):
            if f > 0.05:
                raise KeyError("from callback")
            return True
        with pytest.raises(KeyError, match="from callback"):
            _core.tetrahedralize([b], progress=boom)
    finally:
        _core._set_tetgen_child_fault("none")


def test_ctrl_c_cancels_and_raises_keyboard_interrupt():
    b = box((0, 0, 0), (1, 1, 1))
    _core._set_tetgen_child_fault("hang")
    timer = threading.Timer(0.4, lambda: os.kill(os.getpid(), signal.SIGINT))
    try:
        timer.start()
        t0 = time.time()
        with pytest.raises(KeyboardInterrupt):
            _core.tetrahedralize([b])
        assert time.time() - t0 < 5
    finally:
        timer.cancel()
        _core._set_tetgen_child_fault("none")
    assert len(_core.tetrahedralize([b])["cells"]) > 0


def test_quality_report_and_plots(tmp_path):
    mesh, _, _ = nested_mesh(_core)
    rep = tet_report.quality_report(mesh)
    n = len(mesh["cells"])
    assert rep["num_cells"] == n and rep["num_inverted"] == 0
    assert sum(rep["volume_histogram"]) == n and sum(rep["dihedral_histogram"]) == 6 * n
    assert 0 < rep["min_dihedral"] <= rep["max_dihedral"] < 180
    assert rep["min_radius_edge"] >= 6 ** 0.5 / 4 - 1e-12  # no tet beats the regular one
    assert 0 < rep["min_radius_ratio"] <= rep["mean_radius_ratio"] <= 1 + 1e-12
    assert abs(rep["total_volume"] - 64) < 64e-9
    assert abs(sum(rep["cell_markers_volume"].values()) - 64) < 64e-9
    # Regular tet: all dihedral angles acos(1/3), radius ratio 1, radius-edge sqrt(6)/4.
    reg = _core.tet_quality(np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], float),
                            np.array([[0, 1, 2, 3]]))
    assert abs(reg["min_dihedral"] - np.degrees(np.arccos(1 / 3))) < 1e-9
    assert abs(reg["min_radius_ratio"] - 1) < 1e-12 and abs(reg["max_radius_edge"] - 6 ** 0.5 / 4) < 1e-12
    # A sliver: four points near the equator of a sphere, one lifted slightly.
    sl = _core.tet_quality(np.array([[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0.02]], float), np.array([[0, 1, 2, 3]]))
    assert sl["num_slivers"] == 1 and sl["min_dihedral"] < 5
    paths = tet_report.plot_quality(rep, str(tmp_path))
    assert len(paths) == 4
    for p in paths:
        with open(p, "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ValueError, match="'vertices'"):
        tet_report.quality_report({"cells": mesh["cells"]})


def test_cru_ttubule_in_box():
    import meshio
    path = os.path.join(os.environ.get("GAMER_DATA_DIR", "/work/shared/data"),
                        "cell_meshes/cru_ttubule/tt-sr-mit.gamer_proc_1.T-Tub_1.obj")
    m = meshio.read(path)
    V, F = m.points.astype(float), m.cells_dict["triangle"].astype(np.int64)
    assert len(V) == 23031 and len(F) == 46070
    lo, hi = V.min(axis=0), V.max(axis=0)
    pad = 0.1 * (hi - lo)
    b = box(lo - pad, hi + pad, 1)
    mesh = _core.tetrahedralize([dict(b, marker=1), {"V": V, "F": F, "markers": np.full(len(F), 3), "marker": 2}],
                                quality=False)
    vol = tet_volumes(mesh["vertices"], mesh["cells"])
    cm = mesh["cell_markers"]
    vcru = abs(surface_volume(V, F))
    assert abs(vol[cm == 2].sum() - vcru) <= 1e-9 * vcru
    assert abs(vol.sum() - np.prod(hi - lo + 2 * pad)) <= 1e-9 * np.prod(hi - lo + 2 * pad)
    assert (mesh["face_markers"] == 3).sum() == len(F)
