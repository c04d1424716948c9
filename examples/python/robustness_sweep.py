"""A worked analysis to copy: how robust is a planned climb to a robot that does not match its
model? A small sweep of drawn plants, as a pandas DataFrame.

    python examples/python/robustness_sweep.py [--draws 20] [--spread 0.1] [--sigma-s 8] [--executor rayon|serial|dask]

The controller and the Kalman filter are designed for the nominal robot (``params``); each run's
simulated robot (``plant_params``) has its masses, inertias, mu_k, c_T, sigma_S, zeta_S and L_C
drawn uniformly within +/-spread of nominal (numpy's generator, seeded: the same draws every
time). Each draw flies the same planned climb with the modelled sensors. Prints the completion
rate, how the failures ended, and which drawn parameter separates completed from failed runs
most (the difference of the means in units of the spread).
"""

import argparse

import numpy as np

import switchblade as sb

DRAWN = ("m_C", "m_T", "m_S", "J_C", "J_T", "J_S", "J_SM", "J_TM", "mu_k", "c_T", "sigma_S", "zeta_S", "L_C")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--draws", type=int, default=20)
    ap.add_argument("--spread", type=float, default=0.1)
    ap.add_argument("--sigma-s", type=float, default=8.0)
    ap.add_argument("--move-time", type=float, default=20.0)
    ap.add_argument("--executor", choices=("rayon", "serial", "dask"), default="rayon")
    args = ap.parse_args()
    nominal = sb.Params(sigma_S=args.sigma_s)
    plan = sb.plan(nominal)
    rng = np.random.default_rng(2026)
    factors = 1.0 + args.spread * rng.uniform(-1.0, 1.0, size=(args.draws, len(DRAWN)))
    points = [
        {"scenario": "climb", "params": nominal, "plan": plan, "seed": i + 1,
         "move_time": args.move_time, "duration": args.move_time + 2.0,
         "plant_params": {n: getattr(nominal, n) * f for n, f in zip(DRAWN, row)}}
        for i, row in enumerate(factors)
    ]
    if args.executor == "dask":
        import distributed

        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c:
            with distributed.Client(c) as client:
                frame = sb.sweep(points, executor=client, progress=False)
    else:
        frame = sb.sweep(points, executor="rayon" if args.executor == "rayon" else None, progress=False)
    done = frame["completed"].astype(bool)
    print(f"planned climb, sigma_S = {args.sigma_s}: {int(done.sum())} of {len(frame)} drawn plants (+/-{100 * args.spread:.0f} %) completed")
    for end, n in frame.loc[~done, "end"].str.replace(r" at t = .*", "", regex=True).value_counts().items():
        print(f"  {n} x {end}")
    if 0 < done.sum() < len(frame):
        gap = (factors[done.to_numpy()].mean(axis=0) - factors[~done.to_numpy()].mean(axis=0)) / args.spread
        k = int(np.argmax(np.abs(gap)))
        print(f"most telling parameter: {DRAWN[k]} (completed runs drew it {gap[k]:+.2f} spreads higher on average)")


if __name__ == "__main__":
    main()
