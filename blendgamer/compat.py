"""What differs between the Blender releases the add-on runs in (3.4 to 5.0), in one place.

Each difference is a small function or constant with a test of its own
(tests/blender/test_compat.py); operators and properties use these instead of asking for
bpy.app.version themselves.
"""
import os
import sys

import bpy


def blend_relative_path_options():
    """`options` for a path StringProperty whose value may start with "//" (the .blend's folder).

    Blender 4.5 warns about a "//" value unless the property declares
    'PATH_SUPPORTS_BLEND_RELATIVE'; earlier releases do not know that option and refuse to
    register a property that names it."""
    return {'PATH_SUPPORTS_BLEND_RELATIVE'} if bpy.app.version >= (4, 5, 0) else set()


def is_module():
    """True in Blender as a Python module (the bpy package from the Python Package Index), where
    there is no Blender executable and no window."""
    return not bpy.app.binary_path


def end_module_process(code):
    """Ends a Python process that imported the bpy module, with exit status `code`, the way
    Blender the program ends: output flushed, then out, without the interpreter's shutdown.

    The bpy module's own shutdown is not safe: 4.2 and 4.3 crash (SIGSEGV) in it once a property
    with an update callback has been registered, even after it was unregistered (the add-on has
    several), and 4.5 can hang for ever in a static destructor (its delayed file-close thread)
    after a batch job. Blender the program never runs that path."""
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


def repair_edge_selection(mesh):
    """Call after `mesh.update(calc_edges=True)` (or `from_pydata`, which calls it).

    Blender 5.0 makes the edge selection layer ('.select_edge') that this creates an INT32_2D
    attribute instead of a BOOLEAN one, and any later write of edge selection then crashes
    Blender. A layer of the wrong type is removed, which leaves no edge selected: what a mesh
    built from arrays has anyway. Elsewhere this does nothing."""
    layer = mesh.attributes.get(".select_edge")
    if layer is not None and layer.data_type != 'BOOLEAN':
        mesh.attributes.remove(layer)
