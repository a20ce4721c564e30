"""Fixtures for the tests that run inside Blender (see run_tests.py).

Every test starts from an empty factory scene with the add-on registered from the source tree
(GAMER_SOURCE_DIR, set by ctest, or the checkout this file is in)."""
import os
import sys

import bpy
import pytest

SOURCE_DIR = os.environ.get("GAMER_SOURCE_DIR") or os.path.dirname(
    os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DATA_DIR = os.environ.get("GAMER_DATA_DIR") or os.path.join(SOURCE_DIR, "..", "shared", "data")
if not os.path.isdir(DATA_DIR) and os.path.isdir("/work/shared/data"):
    DATA_DIR = "/work/shared/data"   # a worktree under /work/wt/NAME
if SOURCE_DIR not in sys.path:
    sys.path.insert(0, SOURCE_DIR)

import blendgamer  # noqa: E402


@pytest.fixture(autouse=True)
def gamer_scene():
    """An empty scene with blendgamer registered; unregistered again after the test."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    blendgamer.register()
    yield bpy.context.scene
    if bpy.context.object is not None and bpy.context.object.mode != 'OBJECT':
        bpy.ops.object.mode_set(mode='OBJECT')
    blendgamer.unregister()


@pytest.fixture
def data_dir():
    if not os.path.isdir(DATA_DIR):
        pytest.skip(f"shared test data not found at {DATA_DIR}")
    return DATA_DIR
