"""Recipe steps of the tests' own ({"step": "python", "function": "batch_steps:NAME"}), to make
chosen objects of a batch run fail: the tori (Euler characteristic 0) of batch_shapes' volumes."""
import ctypes
import time

import numpy as np


def _torus(mesh):
    return mesh.euler_characteristic == 0


def segfault_on_tori(mesh):
    """A real segmentation fault (a read of address 0) in the worker meshing a torus."""
    if _torus(mesh):
        ctypes.string_at(0)
    return {}


def refuse_tori(mesh):
    if _torus(mesh):
        raise ValueError("this test refuses tori")
    return {}


def eat_memory_on_tori(mesh):
    """The worker meshing a torus takes memory in 64 MiB steps (written, so resident) until its
    nanny, which looks every 100 ms, restarts it for going over its memory limit; a worker that
    reaches 4 times its limit has no nanny watching, and says so."""
    if _torus(mesh):
        from distributed import get_worker
        limit = get_worker().memory_manager.memory_limit
        held = []
        while len(held) * 64 * 2 ** 20 < 4 * limit:
            held.append(np.ones(64 * 2 ** 20, dtype=np.uint8))
            time.sleep(0.02)
        raise RuntimeError(f"no nanny stopped this worker at its memory limit of {limit} bytes")
    return {}
