"""pygamer: GAMer's mesh generation and conditioning library for Python (no Blender needed)."""
from ._core import __version__, MeshError, FileError, Cancelled  # noqa: F401
