"""Runs per second of one sweep, the same runs four ways: here one after another, on sb-sim's
rayon pool of 1 and 2 threads, and on a Dask LocalCluster of 2 worker processes; checks that
every way gives the same rows.

    python examples/python/sweep_throughput.py [--runs 200] [--duration 10]

(needs the test requirements: pandas, distributed)
"""

import argparse
import time

import pandas as pd

import switchblade as sb


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=200)
    ap.add_argument("--duration", type=float, default=10.0)
    args = ap.parse_args()
    points = [
        {"scenario": "balance", "duration": args.duration, "seed": i + 1, "params": {"sigma_S": 4.127 * (0.9 + 0.2 * i / args.runs)}}
        for i in range(args.runs)
    ]
    results = {}

    def timed(name, **kw):
        t0 = time.perf_counter()
        results[name] = sb.sweep(points, progress=False, **kw)
        dt = time.perf_counter() - t0
        print(f"{name:<32} {dt:7.2f} s  {args.runs / dt:8.1f} runs/s")

    timed("serial (this process)")
    timed("rayon, 1 thread", executor="rayon", threads=1)
    timed("rayon, 2 threads", executor="rayon", threads=2)
    import distributed

    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            sb.sweep(points[:4], executor=client)  # warm the workers (imports)
            timed("Dask LocalCluster, 2 workers", executor=client)
    reference = results["serial (this process)"]
    for name, frame in results.items():
        pd.testing.assert_frame_equal(frame, reference)
    good = reference["completed"].sum()
    print(f"identical rows from every runner; {good} of {args.runs} runs completed")


if __name__ == "__main__":
    main()
