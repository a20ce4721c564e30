"""The numbers a user typed into float properties.

Blender stores FloatProperty values as float32 (1.2 -> 1.2000000477); the shortest decimal with the
same float32 is the one typed, so a grid spacing of 1.2 or a radius-edge bound of 1.3 reaches
pygamer and TetGen as exactly 1.2 and 1.3."""
import numpy as np


def typed(value):
    """The decimal typed into a float property (None stays None)."""
    return None if value is None else float(str(np.float32(value)))


def typed3(values):
    """typed() of each component of a vector property."""
    return tuple(typed(v) for v in values)
