import os
import pathlib

import numpy as np
import pytest

def pytest_configure(config):
    config.addinivalue_line("markers", "blender: runs a script in the Blender under test "
                            "(blender_under_test.py); ctest runs these in every Blender")


DATA = pathlib.Path(os.environ.get("GAMER_DATA_DIR", pathlib.Path(__file__).resolve().parents[2] / ".." / "shared" / "data"))


@pytest.fixture
def data_dir():
    if not DATA.is_dir():
        pytest.fail(f"test data not found at {DATA} (set GAMER_DATA_DIR)")
    return DATA


@pytest.fixture
def tetrahedron():
    """The unit corner tetrahedron, outward-oriented: V, F, volume 1/6."""
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    return V, F
