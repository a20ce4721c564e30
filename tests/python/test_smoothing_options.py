"""pygamer.smooth_surface's keep_volume option: bound with its C++ default, documented, changes the
result as it should, and a value that is not a bool is refused naming it."""
import numpy as np
import pytest

import pygamer
from test_smoothing import sphere, volume


def test_keep_volume_default_is_the_header_value_and_documented():
    assert pygamer.SmoothOptions().keep_volume is True          # smooth.h: keep_volume = true
    assert "keep_volume=True" in pygamer.smooth_surface.__doc__
    assert "volume" in pygamer.SmoothOptions.keep_volume.__doc__   # the field has its own doc


def test_keep_volume_off_shrinks_the_noisy_sphere_and_on_keeps_its_volume():
    # With noise_weight 0 the move is GAMer's angle move alone, which (like a Laplacian) pulls a
    # curved surface inwards. keep_volume removes the move's component along the vertex's area
    # vector, i.e. its first-order volume change, so only a second-order change is left.
    change = {}
    for keep in (True, False):
        m = sphere(3, noise=0.05, seed=1)
        v0 = volume(m)
        s = pygamer.smooth_surface(m, iterations=10, noise_weight=0.0, keep_volume=keep)
        m.validate()
        assert s["vertices_moved"] > 500   # of 642
        change[keep] = volume(m) / v0 - 1
    assert change[False] < -1e-4
    assert abs(change[True]) < abs(change[False]) / 20


@pytest.mark.parametrize("value", [1, 0, "yes", None, 1.0])
def test_keep_volume_that_is_not_a_bool_is_a_value_error_naming_it(value):
    m = sphere(2, noise=0.02)
    V0 = m.vertices
    with pytest.raises(ValueError) as e:
        pygamer.smooth_surface(m, keep_volume=value)
    assert str(e.value) == f"smooth_surface: keep_volume must be True or False, got {value!r}"
    np.testing.assert_array_equal(m.vertices, V0)


def test_keep_volume_accepts_numpy_bools():
    m = sphere(2, noise=0.02)
    assert pygamer.smooth_surface(m, iterations=1, keep_volume=np.bool_(False))["iterations"] == 1
