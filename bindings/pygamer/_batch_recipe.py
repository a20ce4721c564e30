"""The conditioning recipe of pygamer.batch: a list of steps, each a pygamer function and its options.

    [{"step": "smooth_surface", "iterations": 10}, {"step": "coarsen_dense", "iterations": 3}, ...]

given as a list, or a JSON or YAML file holding one. A recipe is checked before any object is
meshed: every step is run on a small sphere, so a misspelt step or option, or a bad value, fails at
once with the step named, not 3,000 times on the workers.
"""
import importlib
import json
import os

import numpy as np

from . import smoothing
from .coarsen import coarsen, coarsen_dense, coarsen_flat, fill_holes
from ._core import MeshError
from .molecules import volume_surface

# GAMer's conditioning (Lee et al. 2020; docs/conditioning.md, "The conditioning pipeline").
GAMER_RECIPE = (
    {"step": "smooth_surface", "iterations": 10},
    {"step": "coarsen_dense", "iterations": 3},
    {"step": "smooth_surface", "iterations": 10},
    {"step": "normal_smooth"},
)

# step name -> (function, whether it takes a vertex mask). Only these steps move vertices one by
# one; the mask keeps the vertices of shared interfaces where they are (see frozen_interfaces).
STEPS = {
    "smooth_surface": (smoothing.smooth_surface, True),
    "normal_smooth": (smoothing.normal_smooth, True),
    "flip_edges": (smoothing.flip_edges, True),
    "refine": (smoothing.refine, True),
    "coarsen_dense": (coarsen_dense, True),
    "coarsen_flat": (coarsen_flat, True),
    "coarsen": (coarsen, True),
    "fill_holes": (fill_holes, False),
}
# A step of the user's own: {"step": "python", "function": "package.module:name", options...} calls
# name(mesh, **options); the module must be importable where the objects are meshed (the workers).
PYTHON_STEP = "python"


class RecipeError(ValueError):
    """A recipe that cannot run: the message names the file (or "recipe"), the step and the problem."""


def _read_file(path):
    text = open(path, encoding="utf-8").read()
    if str(path).lower().endswith((".yaml", ".yml")):
        import yaml
        try:
            return yaml.safe_load(text)
        except yaml.YAMLError as e:
            raise RecipeError(f"{path}: not valid YAML: {e}") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise RecipeError(f"{path}:{e.lineno}: not valid JSON: {e.msg}") from None


def load(recipe):
    """The recipe as a list of {"step": name, option: value, ...} dicts: from None (GAMer's), a list,
    or a path to a .json / .yaml / .yml file. Raises RecipeError naming the file and step."""
    where = "recipe"
    if recipe is None:
        steps = [dict(s) for s in GAMER_RECIPE]
    elif isinstance(recipe, (str, os.PathLike)):
        where = os.fspath(recipe)
        if not os.path.isfile(where):
            raise RecipeError(f"{where}: recipe file not found")
        steps = _read_file(where)
    else:
        steps = recipe
    if not isinstance(steps, list):
        raise RecipeError(f"{where}: a recipe is a list of steps, got {type(steps).__name__}")
    for i, s in enumerate(steps, 1):
        if not isinstance(s, dict) or "step" not in s:
            raise RecipeError(f"{where}: step {i} must be a mapping with a 'step' name, got {s!r}")
        if s["step"] == PYTHON_STEP:
            try:
                _function(s)
            except (ImportError, AttributeError, ValueError, KeyError) as e:
                raise RecipeError(f"{where}: step {i} (python): cannot load function {s.get('function')!r}: "
                                  f"{type(e).__name__}: {e}") from None
        elif s["step"] not in STEPS:
            raise RecipeError(f"{where}: step {i}: unknown step {s['step']!r} "
                              f"(known: {', '.join(STEPS)}, {PYTHON_STEP})")
    _try(steps, where)
    return [dict(s) for s in steps]


def _try(steps, where):
    """Run the steps on a sphere of radius 5 voxels: bad options fail here, with the step named."""
    z, y, x = np.mgrid[-7:8, -7:8, -7:8]
    sphere, _ = volume_surface((x * x + y * y + z * z <= 25).astype(np.uint8), mode="mask")
    try:
        apply(steps, sphere)
    except (TypeError, ValueError, MeshError) as e:
        raise RecipeError(f"{where}: {e}") from None


def frozen_interfaces(mesh):
    """(n_vertices,) bool mask, False on the vertices of faces shared with another label (marker != 0):
    the neighbour's mesh has the same triangles, and they stay the same only if neither moves them."""
    mask = np.ones(mesh.n_vertices, dtype=bool)
    mask[mesh.faces[mesh.markers != 0].reshape(-1)] = False
    return mask


def _function(step):
    module, name = step["function"].split(":")
    return getattr(importlib.import_module(module), name)


def apply(steps, mesh, freeze_interfaces=False):
    """Run the steps on mesh in place; returns one stats dict per step. With freeze_interfaces the
    vertices of marked faces do not move. An exception from a step is re-raised with the step named
    ("step 2 (coarsen_dense): ...") in its message."""
    done = []
    for i, s in enumerate(steps, 1):
        if s["step"] == PYTHON_STEP:
            fn, takes_mask = _function(s), False
            options = {k: v for k, v in s.items() if k not in ("step", "function")}
        else:
            fn, takes_mask = STEPS[s["step"]]
            options = {k: v for k, v in s.items() if k != "step"}
        if takes_mask and freeze_interfaces:
            options["mask"] = frozen_interfaces(mesh)
        try:
            done.append(fn(mesh, **options))
        except (TypeError, ValueError, MeshError) as e:
            raise type(e)(f"step {i} ({s['step']}): {e}") from None
    return done
