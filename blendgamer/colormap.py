"""Colormaps for curvature display (no bpy): viridis for unsigned quantities, a blue-white-red
diverging map centred on 0 for signed ones. Pure numpy so it works in any Blender."""
import numpy as np

# Fallback when matplotlib is missing: viridis approximated by 10 samples at k/9, interpolated
# linearly (matplotlib's exact 256-entry table is used when it can be imported).
_VIRIDIS = np.array([
    [0.267004, 0.004874, 0.329415], [0.282623, 0.140926, 0.457517], [0.253935, 0.265254, 0.529983],
    [0.206756, 0.371758, 0.553117], [0.163625, 0.471133, 0.558148], [0.127568, 0.566949, 0.550556],
    [0.134692, 0.658636, 0.517649], [0.266941, 0.748751, 0.440573], [0.477504, 0.821444, 0.318195],
    [0.993248, 0.906157, 0.143936]])
_VIRIDIS_X = np.array([0, 1, 2, 3, 4, 5, 6, 7, 8, 9.0]) / 9.0
# Diverging: blue (negative) - white (0) - red (positive), like matplotlib's RdBu reversed.
_DIVERGING = np.array([[0.019608, 0.188235, 0.380392], [0.262745, 0.576471, 0.764706],
                       [0.968627, 0.968627, 0.968627], [0.839216, 0.376471, 0.301961],
                       [0.403922, 0.0, 0.121569]])
_DIVERGING_X = np.array([0.0, 0.25, 0.5, 0.75, 1.0])


def value_range(values, mode="PERCENTILE", lo_pct=2.0, hi_pct=98.0, fixed=(0.0, 1.0), signed=False):
    """(lo, hi) of the colour scale. PERCENTILE: the lo_pct/hi_pct percentiles of the finite values;
    FIXED: the given pair. Signed quantities get a range symmetric about 0."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if mode == "FIXED":
        lo, hi = float(fixed[0]), float(fixed[1])
        if not hi > lo:
            raise ValueError(f"the fixed range needs max > min, got min {lo}, max {hi}")
    else:
        if not 0 <= lo_pct < hi_pct <= 100:
            raise ValueError(f"percentiles must satisfy 0 <= low < high <= 100, got {lo_pct}, {hi_pct}")
        lo, hi = (np.percentile(v, [lo_pct, hi_pct]).tolist() if v.size else (0.0, 1.0))
    if signed:
        m = max(abs(lo), abs(hi)) or 1.0
        lo, hi = -m, m
    if hi <= lo:
        hi = lo + 1.0
    return float(lo), float(hi)


def colors(values, lo, hi, signed=False):
    """(n, 4) float32 RGBA in [0, 1] of values mapped through viridis (or the diverging map when
    signed) over [lo, hi]; values outside are clamped, non-finite ones are grey."""
    v = np.asarray(values, dtype=float)
    t = np.clip((v - lo) / (hi - lo), 0.0, 1.0)
    table, xs = (_DIVERGING, _DIVERGING_X) if signed else (_VIRIDIS, _VIRIDIS_X)
    if not signed:
        try:
            import matplotlib
            table = np.asarray(matplotlib.colormaps["viridis"](np.linspace(0, 1, 256)))[:, :3]
            xs = np.linspace(0, 1, 256)
        except Exception:  # matplotlib not available in this Blender: keep the approximation
            pass
    rgb = np.stack([np.interp(t, xs, table[:, k]) for k in range(3)], axis=1)
    rgb[~np.isfinite(v)] = 0.5
    out = np.ones((v.size, 4), dtype=np.float32)
    out[:, :3] = rgb
    return out
