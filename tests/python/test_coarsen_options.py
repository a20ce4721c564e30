"""pygamer.coarsen_dense / coarsen_flat / coarsen: the keep_volume and sliver_angle options change
what they should, keep their C++ defaults, and are refused with a ValueError naming the value."""
import inspect

import numpy as np
import pytest

import pygamer
from needle_meshes import needle_sphere
from test_coarsen import icosphere, volume
from test_smoothing import min_angle

# Each function with a rate at which it removes many vertices of a fine unit sphere: the dense
# ratio is below 1e6 everywhere, and the flatness (lambda2/lambda1)^0.5 of a sphere with ~0.1
# long edges is far below 1.
REMOVE_MANY = [(pygamer.coarsen_dense, dict(rate=1e6)), (pygamer.coarsen_flat, dict(rate=1.0)),
               (pygamer.coarsen, dict(rate=1e6))]
FUNCTIONS = [f for f, _ in REMOVE_MANY]


def test_new_options_default_to_the_header_values_and_are_keyword_only():
    # coarsen.h: sliver_angle = 18.0 (degrees), keep_volume = true, for all three option structs.
    for f in FUNCTIONS:
        params = inspect.signature(f).parameters
        assert params["sliver_angle"].default == 18.0 and params["keep_volume"].default is True, f.__name__
        assert params["sliver_angle"].kind == params["keep_volume"].kind == inspect.Parameter.KEYWORD_ONLY
    doc = pygamer.coarsen_dense.__doc__   # the others refer to it
    assert "sliver_angle" in doc and "keep_volume" in doc and "sliver_vertices_removed" in doc
    # The older options keep their places: rate, weight, iterations positionally.
    m = pygamer.SurfaceMesh.from_arrays(*icosphere(2))
    assert pygamer.coarsen_dense(m, 1e6, 10, 1)["vertices_after"] < 162


@pytest.mark.parametrize("f,kw", REMOVE_MANY, ids=lambda x: getattr(x, "__name__", ""))
def test_keep_volume_off_loses_the_caps_it_keeps_on(f, kw):
    # On a convex surface every removal cuts off a cap (the new faces lie inside the old ones), so
    # without keep_volume the volume only goes down; with it the caps' volume is given back.
    V, F = icosphere(4)
    change = {}
    for keep in (True, False):
        m = pygamer.SurfaceMesh.from_arrays(V, F)
        v0 = volume(m)
        s = f(m, keep_volume=keep, **kw)
        m.validate()
        assert s["vertices_before"] - s["vertices_after"] > 400
        change[keep] = volume(m) / v0 - 1
    assert change[False] < -1e-3                    # 600 caps of a fine sphere: a measurable loss
    assert abs(change[True]) < abs(change[False]) / 20


@pytest.mark.parametrize("f", FUNCTIONS, ids=lambda x: x.__name__)
def test_sliver_angle_removes_needle_corners_and_0_turns_the_rounds_off(f):
    # rate 1e-9 is below every vertex's criterion, so whatever is removed comes from the sliver
    # rounds; they only remove a vertex where its hole's smallest angle goes up.
    results = {}
    for angle in (0.0, 15.0):
        m = pygamer.SurfaceMesh.from_arrays(*needle_sphere())
        a0, n0 = min_angle(m), m.n_vertices
        assert a0 < 10
        s = f(m, rate=1e-9, sliver_angle=angle)
        m.validate()
        assert m.topology()["closed"] and m.topology()["euler_characteristic"] == 2
        results[angle] = (n0 - m.n_vertices, s["sliver_vertices_removed"], min_angle(m))
    assert results[0.0] == (0, 0, a0)               # rounds off: the mesh keeps every needle
    removed, by_slivers, angle_after = results[15.0]
    assert removed == by_slivers > 0
    assert angle_after > 15.0 > a0


@pytest.mark.parametrize("f", FUNCTIONS, ids=lambda x: x.__name__)
@pytest.mark.parametrize("kw,message", [
    (dict(sliver_angle=60), "sliver_angle must be a number of degrees in [0, 60), got 60"),
    (dict(sliver_angle=-1.0), "sliver_angle must be a number of degrees in [0, 60), got -1.0"),
    (dict(sliver_angle=float("nan")), "sliver_angle must be a number of degrees in [0, 60), got nan"),
    (dict(sliver_angle="15"), "sliver_angle must be a number of degrees in [0, 60), got '15'"),
    (dict(keep_volume=1), "keep_volume must be True or False, got 1"),
    (dict(keep_volume="no"), "keep_volume must be True or False, got 'no'"),
])
def test_invalid_new_options_raise_a_value_error_naming_function_option_and_value(f, kw, message):
    m = pygamer.SurfaceMesh.from_arrays(*icosphere(2))
    V0 = m.vertices
    with pytest.raises(ValueError) as e:
        f(m, **kw)
    assert str(e.value) == f"{f.__name__}: {message}"
    np.testing.assert_array_equal(m.vertices, V0)
    assert m.n_vertices == len(V0)


def test_numpy_values_are_accepted():
    m = pygamer.SurfaceMesh.from_arrays(*icosphere(2))
    s = pygamer.coarsen_dense(m, rate=1e6, keep_volume=np.bool_(False), sliver_angle=np.float32(10))
    assert s["vertices_after"] < s["vertices_before"]
