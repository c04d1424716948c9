"""A worked analysis for issue 12's robustness rows: which robot parameter, drawn alone, breaks
the whole-tread climb and descent of the sigma_S = 8 robot, and how many of those robots can
balance along the paper's path at all.

    python examples/python/parameter_sensitivity.py [--draws 20] [--spread 0.1] [--params m_C,L_C]

For each parameter of the issue's draws (masses, inertias, mu_k, c_T, sigma_S, zeta_S, L_C) it
flies `--draws` robots with that one parameter scaled by a uniform factor in 1 +/- spread (numpy's
generator, seed = draw index; the other parameters nominal), then one row with all of them
drawn together, as `switchblade estimator-table` draws them. Every run is the default one: the
Kalman filter, the perch calibration, the chassis reserve, the robot starting at rest at its own
balance. A run counts when it is held: completed, and near its reference at the end
(`sb_sim::study::held`).

Besides that count, each row says how many of the drawn robots have **no balance on part of the
paper's path**: alpha* = 150 deg from w = 0 to the end of the tread, where eq (17) has no
solution for the drawn robot at some w (its `feasible_w_range` at 150 deg does not cover the
path). No controller can carry such a robot slowly along that whole path.

What it showed (20 draws a row, +/-10 %, 2026-12-15):

- Before the chassis reserve (commit 79a1c06, the climb of sigma_S = 8 and the Table I descent):
  only the parameters of the balance, eq (17), mattered. L_C alone held 12/20 climbs, m_T 15/20,
  m_C 19/20; all the others 20/20; with everything drawn, 11/20. Half of the drawn robots (10 of
  20) had no balance on part of the path, and 9 of those 10 climbs failed: at alpha* = 150 deg
  and w = 0 the nominal robot needs |sin theta*| = 0.972, and a few per cent less chassis moment
  leaves none.
- With the chassis reserve (`sb_sim::scenario::CHASSIS_RESERVE`: the path kept where the
  calibrated robot has |sin theta*| <= 0.98, so such a robot perches and starts ~2 cm up the
  tread) and the two perches (`sb_sim::calibration::calibrated_two`: m_C L_C and m_T L_T from
  the robot's balance at two points): every row holds 20/20, climb and descent, the 10 robots
  with no balance on the paper's path included.
- A second, smaller mechanism is visible on the Table I descent (which no Table I robot can
  hold, see the estimator table): the perch calibration measures the moment m_C L_C and puts all
  of it into L_C, so a heavier chassis is designed with the right moment but the wrong total
  mass (u1* of eq 15 is proportional to m); with its torque margin of 0.24 it lost 4 of 20.
"""

import argparse
import math

import numpy as np

import switchblade as sb

DRAWN = ("m_C", "m_T", "m_S", "J_C", "J_T", "J_S", "J_SM", "J_TM", "mu_k", "c_T", "sigma_S", "zeta_S", "L_C")
ALPHA = math.radians(150.0)
SCENARIOS = (("climb", {"sigma_S": 8.0}), ("descend", {"sigma_S": 8.0}))


def factors(seed, spread):
    """One factor per drawn parameter, the same for every row (seed = draw index)."""
    rng = np.random.default_rng(seed)
    return {n: rng.uniform(1 - spread, 1 + spread) for n in DRAWN}


def balances_along(extra, drawn):
    """Whether the drawn robot has a balance at every w of the path (alpha* = 150 deg, from the
    nominal robot's feasible start to its end)."""
    lo, hi = sb.feasible_w_range(sb.Params(**extra), ALPHA)
    own = sb.feasible_w_range(sb.Params(**{**extra, **drawn}), ALPHA)
    return own is not None and own[0] <= lo + 1e-9 and own[1] >= hi - 1e-9


def row(kind, extra, names, draws, spread):
    p0 = sb.Params(**extra)
    done, infeasible, infeasible_failed, failed_factors = 0, 0, 0, []
    for seed in range(draws):
        f = factors(seed, spread)
        drawn = {n: getattr(p0, n) * f[n] for n in names}
        r = sb.simulate(kind, params=p0, plant_params=drawn, seed=seed)
        ok = bool(r["held"])
        feasible = balances_along(extra, drawn)
        done += ok
        infeasible += not feasible
        infeasible_failed += (not feasible) and not ok
        if not ok and len(names) == 1:
            failed_factors.append(f[names[0]])
    return done, infeasible, infeasible_failed, failed_factors


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--draws", type=int, default=20)
    ap.add_argument("--spread", type=float, default=0.1)
    ap.add_argument("--params", default=",".join(DRAWN), help="the parameters drawn alone (comma-separated)")
    args = ap.parse_args()
    alone = [n for n in args.params.split(",") if n]
    unknown = [n for n in alone if n not in DRAWN]
    if unknown:
        raise SystemExit(f"not a drawn parameter: {', '.join(unknown)} (drawn: {', '.join(DRAWN)})")
    print(f"{args.draws} draws a row, factors uniform in 1 +/- {args.spread}; Kalman filter, perch calibration")
    print(f"{'drawn':>8}  {'scenario':>8}  held       no balance on the paper's path (of them failed)  failed factors")
    for names in [[n] for n in alone] + [list(DRAWN)]:
        label = names[0] if len(names) == 1 else "all"
        for kind, extra in SCENARIOS:
            done, infeasible, infeasible_failed, failed = row(kind, extra, names, args.draws, args.spread)
            shown = " ".join(f"{x:.2f}" for x in sorted(failed)) if failed else "-"
            print(f"{label:>8}  {kind:>8}  {done:>4}/{args.draws:<4}  {infeasible:>4} ({infeasible_failed})"
                  f"{'':35}{shown}")


if __name__ == "__main__":
    main()
