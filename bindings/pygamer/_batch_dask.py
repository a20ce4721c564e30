"""Where pygamer.batch runs its objects: in this process (workers=0), on an embedded Dask
LocalCluster, or on any Dask scheduler given by address. Dask does the scheduling and the
fault tolerance; this module only submits one task per object and collects the rows.

A worker process that dies while meshing an object (a segmentation fault or abort in compiled
code, or the nanny stopping it at its memory limit) is replaced by its nanny, and the scheduler
runs the object again on a fresh worker; an object whose worker died `crash_retries` + 1 times is
meshed once more alone at the end (the scheduler also counts a death against the objects queued
on that worker), and only when it kills its worker there too is it an error row saying so; the run
goes on.
"""
import importlib.util
import logging
import uuid

from ._batch_object import mesh_object, write_result


def run_serial(jobs, on_row):
    """Mesh the objects one after the other in this process (no isolation: a crash ends the run)."""
    for job in jobs:
        on_row(mesh_object(job))


def _crash_row(job, error, tries, memory_limit):
    limit = f" or its memory limit of {memory_limit}" if memory_limit else ""
    times = f"{tries} times" if tries else "on every try the scheduler allows"
    row = {"label": job["label"], "name": job["name"], "status": "error", "attempts": tries, **job.get("box", {}),
           "message": f"the worker process died {times} while meshing this object "
                      f"(a crash in compiled code, such as a segmentation fault or abort{limit}): "
                      f"{type(error).__name__}: {error}"}
    write_result(job["out"], row)
    return row


def local_cluster(workers, memory_limit, crash_retries):
    """An embedded LocalCluster: `workers` single-threaded worker processes (one object at a time
    each, OpenMP to one thread so two workers share two cores without oversubscription)."""
    import dask
    from distributed import LocalCluster
    dask.config.set({"distributed.scheduler.allowed-failures": crash_retries})
    dashboard = ":0" if _has_bokeh() else None     # the dashboard needs bokeh
    return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, memory_limit=memory_limit,
                        dashboard_address=dashboard, env={"OMP_NUM_THREADS": "1"},
                        silence_logs=logging.ERROR)


def _has_bokeh():
    return importlib.util.find_spec("bokeh") is not None


def dashboard_link(client):
    """The dashboard's address, or None when the scheduler has no dashboard to show (without bokeh
    its web server still answers, but has no dashboard pages)."""
    services = client.scheduler_info().get("services", {})
    return client.dashboard_link if "dashboard" in services and client.run_on_scheduler(_has_bokeh) else None


def run_dask(jobs, on_row, client, tries=None, memory_limit=None):
    """Submit one task per object to client's cluster and hand each row to on_row as it finishes.
    tries / memory_limit (when known: the embedded cluster's) go into the message of a crash row.

    When a worker dies, the scheduler counts the death against every object that worker held,
    queued ones too, so a healthy object can come back as KilledWorker because of its neighbour's
    crash. Those objects are meshed again at the end one at a time, where only their own crashes
    can count: an object is a crash row only when it killed its worker alone."""
    from distributed import as_completed
    tag = uuid.uuid4().hex[:8]          # keys unique to this run on a shared scheduler
    futures = {client.submit(mesh_object, job, key=f"gamer-batch-{tag}-{job['name']}", pure=False): job
               for job in jobs}
    suspects = []
    try:
        for future in as_completed(futures):
            job = futures.pop(future)
            row = _row(future, job, tries, memory_limit)
            if row is None:
                suspects.append(job)
            else:
                on_row(row)
        for job in suspects:
            future = client.submit(mesh_object, job, key=f"gamer-batch-{tag}-{job['name']}-alone", pure=False)
            futures[future] = job
            on_row(_row(future, job, tries, memory_limit, alone=True))
            futures.pop(future)
    finally:
        client.cancel(list(futures))


def _row(future, job, tries, memory_limit, alone=False):
    """The object's row once its task ended; None for a KilledWorker not yet run alone."""
    from distributed.scheduler import KilledWorker
    try:
        return future.result()
    except KilledWorker as e:
        return _crash_row(job, e, tries, memory_limit) if alone else None
    except Exception as e:          # the task could not run (unpicklable, lost): its row says why
        row = {"label": job["label"], "name": job["name"], "status": "error", **job.get("box", {}),
               "message": f"task failed: {type(e).__name__}: {e}"}
        write_result(job["out"], row)
        return row
