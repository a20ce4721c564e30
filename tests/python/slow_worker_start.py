"""A Dask worker preload that makes every worker start SECONDS slower, as a worker's restart is on an
overloaded machine (test_pygamer_batch_faults)."""
import time

SECONDS = 4.0


def dask_setup(worker):
    time.sleep(SECONDS)
