"""Runs per second of one sweep, the same runs four ways: here one after another, on sb-sim's
rayon pool of 1 and 2 threads, and on a Dask LocalCluster of 2 worker processes; checks that
every way gives the same rows.

    python examples/python/sweep_throughput.py [--runs 200] [--duration 10]

(needs the test requirements: pandas, distributed)
"""

import argparse

from four_runners import run_four_ways


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=200)
    ap.add_argument("--duration", type=float, default=10.0)
    args = ap.parse_args()
    points = [
        {"scenario": "balance", "duration": args.duration, "seed": i + 1, "params": {"sigma_S": 4.127 * (0.9 + 0.2 * i / args.runs)}}
        for i in range(args.runs)
    ]
    reference = run_four_ways(points, warm=4)
    good = reference["completed"].sum()
    print(f"identical rows from every runner; {good} of {args.runs} runs completed")


if __name__ == "__main__":
    main()
