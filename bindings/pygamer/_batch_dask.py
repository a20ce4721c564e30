"""Where pygamer.batch runs its objects: in this process (workers=0), on an embedded Dask
LocalCluster, or on any Dask scheduler given by address. Dask does the scheduling and the
fault tolerance; this module only submits the tasks (one object each, or several small ones:
_batch_tasks) and collects the rows.

A worker process that dies while meshing an object (a segmentation fault or abort in compiled
code, or the nanny stopping it at its memory limit) is replaced by its nanny, and the scheduler
runs its task again on a fresh worker; the objects of a task whose worker died `crash_retries` + 1
times are meshed once more at the end, each alone (the scheduler also counts a death against the
tasks queued on that worker), and only an object that kills its worker there too is an error row,
saying why when the nanny said so (its memory limit); the run goes on.

A cluster left with no worker at all for `workerless_timeout` seconds (nannies that cannot start
new workers, seen on an overloaded machine) ends the run instead of leaving it waiting for ever:
the objects not meshed by then are error rows saying so, which --retry-failed meshes again.
"""
import contextlib
import importlib.util
import logging
import time
import uuid

from ._batch_object import mesh_object, write_result
from ._batch_tasks import mesh_task, pack


def run_serial(jobs, on_row):
    """Mesh the objects one after the other in this process (no isolation: a crash ends the run)."""
    for job in jobs:
        on_row(mesh_object(job))


def _crash_row(job, error, tries, memory_limit, nanny_logs):
    limit = f" of {memory_limit}" if memory_limit else ""
    times = "once" if tries == 1 else f"{tries} times" if tries else "on every try the scheduler allows"
    restart = _memory_restart(nanny_logs, getattr(getattr(error, "last_worker", None), "address", None))
    if restart:
        why = (f"its nanny restarted it for going over its memory limit{limit}: {restart}; give the workers "
               "more memory (--memory-limit) or refuse objects this large (--max-crop-voxels)")
    else:
        why = f"a crash in compiled code, such as a segmentation fault or abort, or its memory limit{limit}"
    return _error_row(job, f"the worker process died {times} while meshing this object ({why}): "
                           f"{type(error).__name__}: {error}", attempts=tries)


def _error_row(job, message, **extra):
    """The error row of an object that no worker could mesh, written to its result file."""
    row = {"label": job["label"], "name": job["name"], "status": "error", **extra, **job.get("box", {}),
           "message": message}
    write_result(job["out"], row)
    return row


def _memory_restart(nanny_logs, address):
    """The nanny's words when it restarted the worker at `address` for its memory ("Worker tcp://...
    (pid=...) exceeded 95% memory budget. Restarting..."), or None. nanny_logs() gives the nannies'
    log lines; a cluster without nannies has none, which tells nothing either way."""
    if address is None or nanny_logs is None:
        return None
    needle = f"Worker {address} "
    for line in nanny_logs():
        if needle in line and "memory budget" in line:
            return line[line.index(needle):]
    return None


def local_nanny_logs(cluster):
    """nanny_logs of the embedded cluster: its nannies' log lines, read in this process (the
    scheduler reaches only the nannies of live workers, and just after a death there may be none)."""
    return lambda: [line for nanny in list(cluster.workers.values()) for _level, line in nanny.get_logs()]


def scheduler_nanny_logs(client):
    """nanny_logs of a cluster given by address: the lines the scheduler can fetch from the nannies."""
    def lines():
        try:
            logs = client.get_worker_logs(nanny=True)
        except Exception:      # no logs to be had is no evidence: the message stays the general one
            return []
        return [line for entries in logs.values() for _level, line in entries]
    return lines


#: How long the embedded cluster waits for a lost worker to come back before it closes its nanny
#: for good: long enough never to happen during a run (see local_cluster).
NANNY_PATIENCE = "7 days"


@contextlib.contextmanager
def local_cluster(workers, memory_limit, crash_retries):
    """An embedded LocalCluster: `workers` single-threaded worker processes (one object at a time
    each, OpenMP to one thread so two workers share two cores without oversubscription).

    Its nannies restart a worker that died. Dask's cluster object, though, closes a nanny for good
    when no worker of its name is back `distributed.deploy.lost-worker-timeout` (15 s) after a death;
    on a loaded machine a worker's restart (a new Python process importing pygamer and Dask) takes
    longer than that, and with both nannies closed the run had no worker left and ended with healthy
    objects as error rows. Closing the nanny helps nothing here (nobody starts a new one), so the
    embedded cluster waits for its nannies instead; a cluster whose nannies really cannot restart
    their workers is still ended by the run's workerless_timeout."""
    import dask
    from distributed import LocalCluster
    dashboard = ":0" if _has_bokeh() else None     # the dashboard needs bokeh
    with dask.config.set({"distributed.scheduler.allowed-failures": crash_retries,
                          "distributed.deploy.lost-worker-timeout": NANNY_PATIENCE}), \
            LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, memory_limit=memory_limit,
                         dashboard_address=dashboard, env={"OMP_NUM_THREADS": "1"},
                         silence_logs=logging.ERROR) as cluster:
        yield cluster


def _has_bokeh():
    return importlib.util.find_spec("bokeh") is not None


def dashboard_link(client):
    """The dashboard's address, or None when the scheduler has no dashboard to show (without bokeh
    its web server still answers, but has no dashboard pages)."""
    services = client.scheduler_info().get("services", {})
    return client.dashboard_link if "dashboard" in services and client.run_on_scheduler(_has_bokeh) else None


#: The embedded cluster's workerless_timeout (seconds): its nannies restart a worker in seconds.
WORKERLESS_TIMEOUT = 120.0


class ClusterLost(RuntimeError):
    """The cluster has had no worker for longer than the run's workerless_timeout."""


def _as_finished(client, futures, workerless_timeout):
    """The futures as they finish (distributed.as_completed's); raises ClusterLost once the cluster
    has had no worker for workerless_timeout seconds (None: wait for ever). Polls ten times a
    second and asks the scheduler about its workers once a second, only while nothing finishes."""
    from distributed import as_completed
    finished = as_completed(futures)
    since, asked = None, 0.0
    while not finished.is_empty():
        done = finished.next_batch(block=False)
        if done:
            since = None
            yield from done
            continue
        time.sleep(0.1)
        now = time.monotonic()
        if workerless_timeout is None or now - asked < 1.0:
            continue
        asked = now
        if client.scheduler_info()["workers"]:
            since = None
        elif since is None:
            since = now
        elif now - since > workerless_timeout:
            raise ClusterLost(f"the cluster has had no worker for {workerless_timeout:g} s (nannies that "
                              "cannot start new workers: is the machine out of memory or processes?)")


def _lost_row(job, error):
    return _error_row(job, f"not meshed: {error}; a rerun with --retry-failed meshes it")


def run_dask(jobs, on_row, client, tries=None, memory_limit=None, nanny_logs=None, workerless_timeout=None):
    """Submit the objects to client's cluster, small ones several to a task (_batch_tasks.pack),
    and hand each object's row to on_row as its task finishes. tries / memory_limit (when known:
    the embedded cluster's) go into the message of a crash row, and so does the nanny's word that it
    restarted the worker for its memory, when nanny_logs (local_nanny_logs, scheduler_nanny_logs)
    finds it.

    When a worker dies, every object of its task is a suspect, and so is every object of the
    tasks queued on that worker (the scheduler counts the death against them too, so a healthy
    object can come back as KilledWorker because of a neighbour's crash). Suspects are meshed
    again at the end, one object per task and one task at a time, where only their own crashes
    can count: an object is a crash row only when it killed its worker alone.

    workerless_timeout: see ClusterLost (None: wait for workers for ever, as an adaptive cluster may
    have none for a while)."""
    tag = uuid.uuid4().hex[:8]          # keys unique to this run on a shared scheduler
    futures = {client.submit(mesh_task, task, key=_key(tag, task), pure=False): task for task in pack(jobs)}
    suspects = []
    try:
        for future in _as_finished(client, list(futures), workerless_timeout):
            task = futures.pop(future)
            rows = _rows(future, task)
            if rows is None:
                suspects.extend(task)
            else:
                for row in rows:
                    on_row(row)
        while suspects:
            job = suspects[0]
            future = client.submit(mesh_task, [job], key=_key(tag, [job]) + "-alone", pure=False)
            futures[future] = [job]
            for _ in _as_finished(client, [future], workerless_timeout):
                rows = _rows(future, [job])
            on_row(rows[0] if rows else _crash_row(job, future.exception(), tries, memory_limit, nanny_logs))
            futures.pop(future)
            suspects.pop(0)
    except ClusterLost as lost:
        # A suspect being meshed alone is in both lists.
        for job in suspects + [job for task in futures.values() for job in task if job not in suspects]:
            on_row(_lost_row(job, lost))
    finally:
        client.cancel(list(futures))


def _key(tag, task):
    more = f"+{len(task) - 1}" if len(task) > 1 else ""
    return f"gamer-batch-{tag}-{task[0]['name']}{more}"


def _rows(future, task):
    """The rows of a task's objects once it ended; None when its worker died (KilledWorker)."""
    from distributed.scheduler import KilledWorker
    try:
        return future.result()
    except KilledWorker:
        return None
    except Exception as e:          # the task could not run (unpicklable, lost): its rows say why
        return [_error_row(job, f"task failed: {type(e).__name__}: {e}") for job in task]
