"""Which Python each Blender release runs, and which Blender a compiled pygamer fits (data and
pure functions; no bpy, so package_addon.py loads this file too).

A compiled module loads only in the Python minor version it was built for. One table here
decides both the extension's blender_version_min/max (package_addon.py) and the message the
GAMer tab shows when the legacy zip's module does not fit the running Blender (_pygamer.py).
"""
import re

# (first release, its Python) of the official blender.org builds; a release runs the Python of
# the last row at or before it (3.1 moved to 3.10, 4.1 to 3.11, 5.1 to 3.13).
BLENDER_PYTHON = (
    ((2, 93, 0), (3, 9)),
    ((3, 1, 0), (3, 10)),
    ((4, 1, 0), (3, 11)),
    ((5, 1, 0), (3, 13)),
)
EXTENSIONS_SINCE = (4, 2, 0)   # the first Blender that installs extensions and their wheels


def dotted(version):
    return ".".join(map(str, version))


def blender_range(python):
    """(first, end) Blender releases whose Python is python (a (major, minor) pair); end is the
    first release that moved on (exclusive), None when no later Python is known yet. Raises
    ValueError for a Python no Blender release runs."""
    for i, (first, py) in enumerate(BLENDER_PYTHON):
        if py == tuple(python):
            end = BLENDER_PYTHON[i + 1][0] if i + 1 < len(BLENDER_PYTHON) else None
            return first, end
    raise ValueError(f"no Blender release runs Python {dotted(python)} "
                     f"(known: {', '.join(dotted(py) for _, py in BLENDER_PYTHON)})")


def extension_bounds(python):
    """(blender_version_min, blender_version_max or None) of an extension whose wheel is built
    for python; max is exclusive, as Blender's manifest reads it."""
    first, end = blender_range(python)
    if end is not None and end <= EXTENSIONS_SINCE:
        raise ValueError(f"no Blender with extensions ({dotted(EXTENSIONS_SINCE)} and later) runs "
                         f"Python {dotted(python)}: make the legacy zip for it")
    return dotted(max(first, EXTENSIONS_SINCE)), (dotted(end) if end else None)


def module_python(filename):
    """(3, 11) from a CPython extension file name such as _core.cpython-311-x86_64-linux-gnu.so,
    or None when the name carries no CPython tag."""
    m = re.match(r"[^.]+\.cpython-(\d)(\d+)-", filename)
    return (int(m.group(1)), int(m.group(2))) if m else None


def _range_text(python):
    try:
        first, end = blender_range(python)
    except ValueError:
        return "which no Blender release runs"
    return f"Blender {dotted(first[:2])} and later" if end is None else \
        f"Blender {dotted(first[:2])} to {_last_before(end)}"


def _last_before(end):
    return f"{end[0]}.{end[1] - 1}" if end[1] > 0 else f"before {dotted(end[:2])}"


def mismatch_message(blender_version, blender_python, bundled_python):
    """What the GAMer tab says when the bundled module's Python is not Blender's (None when they
    match): both versions, and which download fits this Blender."""
    blender_python, bundled_python = tuple(blender_python[:2]), tuple(bundled_python[:2])
    if blender_python == bundled_python:
        return None
    tag = f"py{blender_python[0]}{blender_python[1]}"
    if tuple(blender_version[:3]) >= EXTENSIONS_SINCE:
        fits = (f"the GAMer extension built for Python {dotted(blender_python)} "
                f"(blendgamer-...-{tag}-extension.zip, Get Extensions > Install from Disk)")
    else:
        fits = (f"the GAMer add-on zip built for Python {dotted(blender_python)} "
                f"(blendgamer-...-{tag}.zip)")
    return (f"This Blender {dotted(blender_version[:3])} runs Python {dotted(blender_python)}, "
            f"but the bundled pygamer is built for Python {dotted(bundled_python)} "
            f"({_range_text(bundled_python)}); it cannot load here. Install {fits}.")
