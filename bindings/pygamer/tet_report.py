"""Tet mesh quality report as a dict, and PNG plots of it (matplotlib, Agg backend).

    from pygamer import _core, tet_report
    mesh = _core.tetrahedralize(domains)
    report = tet_report.quality_report(mesh)            # dict of numbers and histograms
    pngs = tet_report.plot_quality(report, "out_dir")   # list of PNG paths

Definitions (see docs/tetrahedralization.md): dihedral angles in degrees; radius-edge ratio =
circumradius / shortest edge (0.612 for the regular tet); radius ratio = 3 inradius / circumradius (1 for
the regular tet); a sliver has min dihedral < sliver_min_dihedral and radius-edge ratio <=
sliver_max_radius_edge (quality_report's defaults are the C++ ones, TetQualityOptions in tet_quality.h).
"""
import os

import numpy as np

from . import _core, _validate

_DEFAULTS = _core.TetQualityOptions()


def quality_report(mesh, volume_bins=_DEFAULTS.volume_bins, sliver_min_dihedral=_DEFAULTS.sliver_min_dihedral,
                   sliver_max_radius_edge=_DEFAULTS.sliver_max_radius_edge, per_cell=True):
    """Quality report of ``mesh`` (a dict with 'vertices' (n,3) and 'cells' (m,4), as tetrahedralize returns).

    Returns a dict: num_cells, num_inverted, num_slivers, min/max_dihedral, min/max/mean_radius_edge,
    min/mean_radius_ratio, min/max/total_volume, volume_bin_edges, volume_histogram, dihedral_histogram
    (18 bins of 10 degrees) and, with per_cell, the per-cell arrays; plus 'cell_markers_volume' (marker ->
    total volume) when the mesh has cell markers.
    """
    if "vertices" not in mesh or "cells" not in mesh:
        raise ValueError("quality_report: mesh must be a dict with 'vertices' (n,3) and 'cells' (m,4)")
    options = _validate.options(_core.TetQualityOptions, dict(
        volume_bins=volume_bins, sliver_min_dihedral=sliver_min_dihedral,
        sliver_max_radius_edge=sliver_max_radius_edge, per_cell=per_cell), "quality_report")
    report = _core.tet_quality(mesh["vertices"], mesh["cells"], options)
    markers = mesh.get("cell_markers")
    if per_cell and markers is not None and len(markers) == len(report["cell_volume"]):
        markers = np.asarray(markers)
        report["cell_markers_volume"] = {int(m): float(report["cell_volume"][markers == m].sum())
                                         for m in np.unique(markers)}
    return report


def plot_quality(report, out_dir, prefix="tet_quality"):
    """Writes PNG plots of a quality report into out_dir; returns their paths.

    Always: <prefix>_dihedral.png (histogram of all dihedral angles) and <prefix>_volume.png (volume
    histogram). With per-cell data: <prefix>_radius_edge.png and <prefix>_radius_ratio.png.
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.makedirs(out_dir, exist_ok=True)
    paths = []

    def save(fig, name):
        path = os.path.join(out_dir, f"{prefix}_{name}.png")
        fig.tight_layout()
        fig.savefig(path, dpi=100)
        plt.close(fig)
        paths.append(path)

    fig, ax = plt.subplots(figsize=(6, 4))
    counts = np.asarray(report["dihedral_histogram"])
    ax.bar(np.arange(len(counts)) * 10 + 5, counts, width=9.0, color="tab:blue")
    ax.axvline(report["min_dihedral"], color="tab:red", ls="--", label=f"min {report['min_dihedral']:.2f}°")
    ax.axvline(report["max_dihedral"], color="tab:orange", ls="--", label=f"max {report['max_dihedral']:.2f}°")
    ax.set_xlabel("dihedral angle (degrees)")
    ax.set_ylabel("angles")
    ax.set_title(f"Dihedral angles of {report['num_cells']} tets ({report['num_slivers']} slivers)")
    ax.legend()
    save(fig, "dihedral")

    fig, ax = plt.subplots(figsize=(6, 4))
    edges = np.asarray(report["volume_bin_edges"])
    counts = np.asarray(report["volume_histogram"])
    ax.bar(edges[:-1], counts, width=np.diff(edges), align="edge", color="tab:green")
    ax.set_xlabel("tet volume")
    ax.set_ylabel("tets")
    ax.set_title(f"Volumes (total {report['total_volume']:.6g})")
    save(fig, "volume")

    for key, label in (("cell_radius_edge", "radius-edge ratio"), ("cell_radius_ratio", "radius ratio")):
        if key in report:
            fig, ax = plt.subplots(figsize=(6, 4))
            ax.hist(np.asarray(report[key]), bins=40, color="tab:purple")
            ax.set_xlabel(label)
            ax.set_ylabel("tets")
            ax.set_title(label)
            save(fig, key[len("cell_"):])
    return paths
