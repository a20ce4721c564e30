"""Recipe steps of the tests' own ({"step": "python", "function": "batch_steps:NAME"}), to make
chosen objects of a batch run fail: the tori (Euler characteristic 0) of batch_shapes' volumes."""
import ctypes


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
