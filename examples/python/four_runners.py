"""The same sweep four ways, timed: here one after another, on sb-sim's rayon pool of 1 and 2
threads, and on a Dask LocalCluster of 2 worker processes. Shared by the throughput examples
(``sweep_throughput.py``, ``design_study_throughput.py``); needs pandas and distributed."""

import time

import pandas as pd

import switchblade as sb


def run_four_ways(points, warm: int):
    """Sweeps ``points`` each way and prints its time and runs per second; checks that every way
    gives the same rows and returns them. ``warm`` points are run on the Dask workers first, to
    leave their imports out of the timing."""
    results = {}

    def timed(name, **kw):
        t0 = time.perf_counter()
        results[name] = sb.sweep(points, progress=False, **kw)
        dt = time.perf_counter() - t0
        print(f"{name:<32} {dt:7.2f} s  {len(points) / dt:8.1f} runs/s")

    timed("serial (this process)")
    timed("rayon, 1 thread", executor="rayon", threads=1)
    timed("rayon, 2 threads", executor="rayon", threads=2)
    import distributed

    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            sb.sweep(points[:warm], executor=client)
            timed("Dask LocalCluster, 2 workers", executor=client)
    reference = results["serial (this process)"]
    for frame in results.values():
        pd.testing.assert_frame_equal(frame, reference)
    return reference
