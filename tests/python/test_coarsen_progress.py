"""The progress callback of pygamer.coarsen_dense / coarsen_flat / coarsen / fill_holes: reported
once per pass (per hole) and at the end, no effect on the result, False cancels with the mesh
restored bit for bit, and it works from a worker thread (the GIL is released during the call),
which is how the Blender add-on runs these calls so that Esc can cancel them."""
import threading

import numpy as np
import pytest

import pygamer
import tet_meshes


def mesh(holes=False):
    """Level-3 unit icosphere with markers 7 (z > 0.2) / 3; with holes, two caps cut off."""
    d = tet_meshes.icosphere((0.0, 0.0, 0.0), 1.0, 3)
    V, F = d["V"], d["F"]
    z = V[F].mean(axis=1)[:, 2]
    if holes:
        F, z = F[np.abs(z) < 0.8], z[np.abs(z) < 0.8]
    return pygamer.SurfaceMesh.from_arrays(V, F, np.where(z > 0.2, 7, 3))


def arrays(m):
    return m.vertices.tobytes(), m.faces.tobytes(), m.markers.tobytes()


CALLS = [
    (pygamer.coarsen_dense, dict(rate=1e6, iterations=3), "coarsen pass", "coarsen done"),
    (pygamer.coarsen_flat, dict(rate=1.0, iterations=3), "coarsen pass", "coarsen done"),
    (pygamer.coarsen, dict(rate=1e6, iterations=3), "coarsen pass", "coarsen done"),
]


@pytest.mark.parametrize("call,kw,stage,end", CALLS)
def test_coarsen_reports_every_pass_and_the_end_without_changing_the_result(call, kw, stage, end):
    seen = []
    a, b = mesh(), mesh()
    stats = call(a, progress=lambda f, message: seen.append((f, message)), **kw)
    call(b, **kw)
    assert arrays(a) == arrays(b)
    assert seen == [(0.0, f"{stage} 1"), (1 / 3, f"{stage} 2"), (2 / 3, f"{stage} 3"), (1.0, end)]
    assert stats["removed_per_pass"][0] > 0   # pass 1 changes the mesh (so a restore is visible)


@pytest.mark.parametrize("call,kw,stage,end", CALLS)
def test_coarsen_cancelled_at_the_second_pass_restores_the_mesh(call, kw, stage, end):
    m = mesh()
    before = arrays(m)
    seen = []
    with pytest.raises(pygamer.Cancelled):
        call(m, progress=lambda f, message: seen.append(f) or len(seen) < 2, **kw)
    assert len(seen) == 2        # pass 1 ran and changed the mesh; it was put back
    assert arrays(m) == before
    m.validate()


def test_fill_holes_reports_every_hole_and_cancel_restores_the_mesh():
    seen = []
    a, b = mesh(holes=True), mesh(holes=True)
    before = arrays(a)
    stats = pygamer.fill_holes(a, progress=lambda f, message: seen.append((f, message)))
    pygamer.fill_holes(b)
    assert stats["holes_filled"] == 2 and arrays(a) == arrays(b)
    assert seen == [(0.0, "filling hole 1"), (0.5, "filling hole 2"), (1.0, "fill holes done")]
    c = mesh(holes=True)
    with pytest.raises(pygamer.Cancelled):
        pygamer.fill_holes(c, progress=lambda f, message: f == 0.0)   # cancel at hole 2
    assert arrays(c) == before


@pytest.mark.parametrize("call", [pygamer.coarsen_dense, pygamer.coarsen_flat, pygamer.coarsen,
                                  pygamer.fill_holes])
def test_a_progress_that_is_not_callable_is_refused(call):
    with pytest.raises(TypeError, match="progress must be callable"):
        call(mesh(), progress=1)


def test_cancel_from_another_thread_while_the_call_runs_in_a_worker():
    # A mesh big enough for several passes to take a while; the main thread keeps running Python
    # meanwhile (the call released the GIL) and asks for the cancel, as the add-on's Esc does.
    d = tet_meshes.icosphere((0.0, 0.0, 0.0), 1.0, 6)
    m = pygamer.SurfaceMesh.from_arrays(d["V"], d["F"])
    before = arrays(m)
    cancel, reported, outcome = threading.Event(), threading.Event(), {}

    def progress(fraction, message):
        reported.set()
        return not cancel.is_set()

    def work():
        try:
            outcome["stats"] = pygamer.coarsen_dense(m, rate=1e6, iterations=50, progress=progress)
        except pygamer.Cancelled as exc:
            outcome["cancelled"] = exc
    worker = threading.Thread(target=work)
    worker.start()
    assert reported.wait(60)
    spins = sum(1 for _ in range(10000))   # Python runs here while the worker is in C++
    cancel.set()
    worker.join(60)
    assert not worker.is_alive() and spins == 10000
    assert "cancelled" in outcome and arrays(m) == before
