"""pygamer: GAMer's mesh generation and conditioning library for Python (no Blender needed).

Arrays: V (n, 3) float64 positions, F (m, 3) int faces (rows of V, counter-clockwise seen from
outside), markers (m,) int32 (0 = unmarked). Errors: ValueError for malformed arguments,
MeshError for meshes an operation cannot handle, FileError (a MeshError and an OSError) for files.
"""
from . import _openmp  # noqa: F401  (before _core: sets libgomp's wait policy)
from ._core import Cancelled, FileError, MeshError  # noqa: F401
from .mesh import SurfaceMesh, TetMesh, read  # noqa: F401
from .coarsen import KEEP_REASONS, coarsen, coarsen_dense, coarsen_flat, fill_holes  # noqa: F401
from .smoothing import (  # noqa: F401
    EdgeFlipOptions, NormalSmoothOptions, SmoothOptions, center_radius, centre, flip_edges, normal_smooth,
    orient_outward, refine, scale, smooth_surface, split_components, transform, translate)
from .repair import RepairIntersectionsOptions, repair_self_intersections  # noqa: F401
from .molecules import (enclosing_box, enclosing_sphere, label_surfaces, molecular_surface,  # noqa: F401
                        read_molecule, read_volume, volume_surface)
from .report import (curvature, mesh_quality, plot_angle_histogram, plot_curvature,  # noqa: F401
                     plot_values_histogram,
                     plot_report, plot_valence, report, self_intersections, surface_distance,
                     topology_summary, write_report)
from .tetrahedralize import (FORMATS as TET_FORMATS, OPTION_BOUNDS as TET_OPTION_BOUNDS,  # noqa: F401,E402
                             POINT_DATA_FORMATS as TET_POINT_DATA_FORMATS, tetrahedralize, write_tet)
from ._core import SizeField, TetOptions  # noqa: F401,E402
from . import tet_report  # noqa: F401,E402  (quality_report, plot_quality)
from ._core import write_mcell_mdl  # noqa: F401,E402  (a surface format, apart from write_tet's)
from .vertex_curvature import (boundary_vertex_curvature, write_dolfin_vertex_function,  # noqa: F401,E402
                               write_vtu_point_data, write_xdmf_point_data)
# GAMer 2's module-level API (pygamer.gamer2, docs/gamer2-migration.md), so its scripts run unchanged;
# __version__ is our version string, also callable as GAMer 2's was.
from . import gamer2  # noqa: F401,E402
from .gamer2 import (__version__, getVersion, makeTetMesh, readDolfin, readOBJ, readOFF, readPDB_gauss,  # noqa: F401,E402
                     readPDB_molsurf, readPQR_gauss, readPQR_molsurf, surfacemesh, tetmesh, writeComsol,
                     writeDolfin, writeOBJ, writeOFF, writeVTK)
from .gamer2 import curvatureMDSBtoDolfin  # noqa: F401,E402
