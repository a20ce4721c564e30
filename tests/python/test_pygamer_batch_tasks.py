"""How pygamer.batch packs objects into Dask tasks (_batch_tasks.pack): small objects share a task
up to the face budget, large ones and mesh files are tasks of their own, every object is in exactly
one task, and the costliest tasks come first. (That a run with shared tasks gives the serial
results object by object is test_pygamer_batch_shapes'; crashes in shared tasks are
test_pygamer_batch_faults'.)"""
import pytest

from pygamer._batch_tasks import estimated_faces, pack


def _job(name, voxels=None):
    return {"name": name, **({"box": {"voxels": voxels}} if voxels is not None else {"file": f"{name}.off"})}


def test_a_sphere_like_objects_faces_grow_as_its_voxels_to_the_two_thirds():
    # 43 * 1000^(2/3) = 4300; eight times the voxels, four times the faces.
    assert estimated_faces(_job("a", 1000)) == pytest.approx(4300)
    assert estimated_faces(_job("b", 8000)) == pytest.approx(4 * 4300)
    assert estimated_faces(_job("mesh")) is None


def test_small_objects_share_tasks_within_the_budget():
    # 125 voxels: 43 * 25 = 1075 faces, so 9 fit in 10,000 and 20 objects make tasks of 9, 9, 2.
    jobs = [_job(f"label_{i}", 125) for i in range(20)]
    tasks = pack(jobs)
    assert [len(t) for t in tasks] == [9, 9, 2]
    assert [j["name"] for t in tasks for j in t] == [j["name"] for j in jobs]


def test_large_objects_and_mesh_files_are_tasks_of_their_own_and_the_costliest_go_first():
    # big: 43 * 900 = 38,700 faces; a mesh file counts as a full task (10,000); s1 + s2 + s3 =
    # 1075 + 1075 + 4300 share one, though big and the file came between them.
    jobs = [_job("s1", 125), _job("big", 27_000), _job("mesh"), _job("s2", 125), _job("s3", 1000)]
    assert [[j["name"] for j in t] for t in pack(jobs)] == [["big"], ["mesh"], ["s1", "s2", "s3"]]
