"""How pygamer.batch packs its objects into Dask tasks. The scheduler and the client spend a few
milliseconds of CPU on every task, on the same cores as the workers: with one task per object of
~35 ms that is a tenth of the work. So small objects share a task of a fraction of a second.

An object's cost is estimated from its voxel count (the object-finding pass): its raw surface has
about 43 voxels^(2/3) faces (a compact object's contour: 42-43 for the ellipsoids of
tests/python/batch_shapes.py from 64 to 10,700 voxels), and meshing time grows with the faces.
Consecutive objects share a task up to TASK_FACES estimated faces (about 0.3 s of GAMer's recipe
on one core); a larger object is a task of its own, and so is every file of a mesh folder (it has
no voxel count to go by). Each object of a task is still meshed, written and reported on its own
(mesh_object), so a task's results are those of its objects run one by one.
"""
from ._batch_object import mesh_object

FACES_PER_VOXEL_AREA = 43
TASK_FACES = 10_000


def estimated_faces(job):
    """The raw surface's faces expected for a volume object; None for a mesh file."""
    return FACES_PER_VOXEL_AREA * job["box"]["voxels"] ** (2 / 3) if "box" in job else None


def _cost(task):
    return sum(estimated_faces(job) or TASK_FACES for job in task)


def pack(jobs, budget=TASK_FACES):
    """The jobs as a list of tasks (lists of jobs, in their order), the costliest task first so
    that the run ends on short ones and both workers finish together."""
    tasks, current, faces = [], [], 0.0
    for job in jobs:
        cost = estimated_faces(job)
        if cost is None or cost >= budget:
            tasks.append([job])
            continue
        if current and faces + cost > budget:
            tasks.append(current)
            current, faces = [], 0.0
        current.append(job)
        faces += cost
    if current:
        tasks.append(current)
    return sorted(tasks, key=_cost, reverse=True)


def mesh_task(jobs):
    """The task a worker runs: the rows of its objects, meshed one after the other."""
    return [mesh_object(job) for job in jobs]
