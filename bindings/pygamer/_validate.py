"""Checks and converts user arrays before they reach C++; every message says what to fix."""
import numpy as np

_INT32 = np.iinfo(np.int32)


def vertices(V, name="V"):
    """(n, 3) float64 C-contiguous copy-free when possible; ValueError if wrong or non-finite."""
    a = np.asarray(V)
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError(f"{name} must have shape (n, 3), got shape {a.shape}")
    if a.dtype == bool or not np.issubdtype(a.dtype, np.number) or np.issubdtype(a.dtype, np.complexfloating):
        raise ValueError(f"{name} must hold real numbers, got dtype {a.dtype}")
    a = np.ascontiguousarray(a, dtype=np.float64)
    finite = np.isfinite(a).all(axis=1)
    if not finite.all():
        row = int(np.flatnonzero(~finite)[0])
        raise ValueError(f"{name} row {row} is not finite: {a[row].tolist()}")
    return a


def indices(F, n_vertices, width, name="F", what="face"):
    """(m, width) int64 rows of vertex indices in [0, n_vertices), no vertex repeated in a row."""
    a = np.asarray(F)
    if a.size == 0 and a.ndim in (1, 2):
        a = a.reshape(0, width)
    if a.ndim != 2 or a.shape[1] != width:
        raise ValueError(f"{name} must have shape (m, {width}), got shape {a.shape}")
    if not np.issubdtype(a.dtype, np.integer) or a.dtype == bool:
        raise ValueError(f"{name} must be an integer array, got dtype {a.dtype} "
                         f"(use {name}.astype(np.int64) if it holds whole numbers)")
    a = np.ascontiguousarray(a, dtype=np.int64)
    if a.size:
        bad = (a < 0) | (a >= n_vertices)
        if bad.any():
            row, col = (int(x) for x in np.argwhere(bad)[0])
            raise ValueError(f"{name} row {row} ({what} {row}) refers to vertex {int(a[row, col])}, "
                             f"but there are {n_vertices} vertices (valid: 0..{n_vertices - 1})")
        s = np.sort(a, axis=1)
        repeated = (s[:, 1:] == s[:, :-1]).any(axis=1)
        if repeated.any():
            row = int(np.flatnonzero(repeated)[0])
            raise ValueError(f"{name} row {row} ({what} {row}) repeats a vertex: {a[row].tolist()}")
    return a


def markers(values, count, name="markers", what="face"):
    """(count,) int32, or None when values is None."""
    if values is None:
        return None
    a = np.asarray(values)
    if a.ndim != 1 or a.shape[0] != count:
        raise ValueError(f"{name} must have shape ({count},) (one per {what}), got shape {a.shape}")
    if not np.issubdtype(a.dtype, np.integer) or a.dtype == bool:
        raise ValueError(f"{name} must be an integer array, got dtype {a.dtype}")
    if a.size:
        wide = (a < _INT32.min) | (a > _INT32.max)
        if wide.any():
            row = int(np.flatnonzero(wide)[0])
            raise ValueError(f"{name} row {row} ({what} {row}) is {int(a[row])}, which does not fit in 32-bit "
                             "integers")
    return np.ascontiguousarray(a, dtype=np.int32)


# Option values the C++ checks cannot see: pybind11 turns 1 or "no" into a bool silently, and a
# message that names the function, the option and the value says what to fix.
def switch(value, name, where):
    """True or False (numpy bools too); ValueError for anything else."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise ValueError(f"{where}: {name} must be True or False, got {value!r}")


def angle_below_60(value, name, where):
    """A number of degrees in [0, 60) as float; ValueError otherwise (NaN included)."""
    ok = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))
    if not ok or not 0 <= value < 60:
        raise ValueError(f"{where}: {name} must be a number of degrees in [0, 60), got {value!r}")
    return float(value)


#: The checks above by option name (smoothing and coarsening options).
OPTION_CHECKS = {"keep_volume": switch, "sliver_angle": angle_below_60}


def fields(options):
    """The option names of an options struct (class or instance), sorted."""
    return sorted(k for k in dir(options) if not k.startswith("_"))


def options(cls, given, where, nested=None):
    """An options object of the C++ struct cls with the C++ defaults and the given values. An unknown option, or a value of the wrong type or outside what
    OPTION_CHECKS allow, is a ValueError naming where, the option and the value; the C++ range
    checks run once, inside the call, and are ValueErrors too. nested maps an option whose value
    may be a dict to the struct of its fields (smooth_surface's flip)."""
    o = cls()
    valid = fields(o)
    for name, value in given.items():
        if name not in valid:
            raise ValueError(f"{where}: unknown option {name!r} (valid: {', '.join(valid)})")
        if nested and name in nested and isinstance(value, dict):
            value = options(nested[name], value, f"{where} {name}")
        if name in OPTION_CHECKS:
            value = OPTION_CHECKS[name](value, name, where)
        try:
            setattr(o, name, value)
        except TypeError:
            kind = (f"a dict of {', '.join(fields(nested[name]))}, or None" if nested and name in nested
                    else _kind(getattr(o, name)))
            raise ValueError(f"{where}: option {name!r} must be {kind}, got {value!r}") from None
    return o


def _kind(default):
    if default is None:
        return "a number, or None"
    if isinstance(default, bool):
        return "True or False"
    if isinstance(default, int):
        return "an integer"
    if isinstance(default, float):
        return "a number"
    return f"a {type(default).__name__}"


def mask(values, n_vertices, name="mask"):
    """None, or a C-contiguous (n_vertices,) bool array (True = the vertex may change)."""
    if values is None:
        return None
    a = np.asarray(values)
    if a.ndim != 1 or a.shape[0] != n_vertices:
        raise ValueError(f"{name} must have shape ({n_vertices},) (one per vertex), got shape {a.shape}")
    if a.dtype != bool:
        raise ValueError(f"{name} must be a bool array (True = may change), got dtype {a.dtype} "
                         f"(use {name}.astype(bool))")
    return np.ascontiguousarray(a)
