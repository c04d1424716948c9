"""A worked analysis for issue 12's robustness rows: which robot parameter, drawn alone, breaks
the whole-tread climb (sigma_S = 8) and the Table I descent, and how many of those robots can
balance along the path at all.

    python examples/python/parameter_sensitivity.py [--draws 20] [--spread 0.1] [--params m_C,L_C]

For each parameter of the issue's draws (masses, inertias, mu_k, c_T, sigma_S, zeta_S, L_C) it
flies `--draws` robots with that one parameter scaled by a uniform factor in 1 +/- spread (numpy's
generator, seed = draw index; the other parameters nominal), then one row with all of them
drawn together, as `switchblade estimator-table` draws them. Every run is the default one: the
Kalman filter, the perch calibration, the robot starting at rest at its own balance.

Besides the completion count, each row says how many of the drawn robots have **no balance on
part of the path**: the path holds alpha* = 150 deg from w = 0 to the end of the tread, and eq
(17) has no solution for the drawn robot (its own parameters) at some of those w (the robot's
`feasible_w_range` at 150 deg does not cover the path's). No controller can carry such a robot
slowly along that path; it is a limit of the path, not of the estimator or the gains.

What it shows (20 draws a row, +/-10 %, 2026-12-15; `--draws 20`, 6 s):

| drawn alone | climb | descent | robots with no balance on part of the path (failed: climb, descent) |
|---|---|---|---|
| m_S, J_C, J_T, J_S, J_SM, J_TM, mu_k, c_T, sigma_S, zeta_S | 20/20 each | 20/20 each | 0 |
| L_C | 12/20 | 12/20 | 9 (8, 8); every failure has L_C <= 0.95 of nominal |
| m_T | 15/20 | 19/20 | 8 (5, 0); the climb's failures have m_T >= 1.08 |
| m_C | 19/20 | 16/20 | 2 (1, 0); the descent's failures have m_C 1.07-1.09 |
| all of them | 11/20 | 9/20 | 10 (9, 7) |

- Only the parameters of eq (17), the balance, matter: m_C, m_T and L_C. At alpha* = 150 deg and
  w = 0 the nominal robot's arcsin argument is -0.97, so a robot with a few per cent less
  chassis moment (or more tread-assembly moment) has no balance at the start of the tread, and
  half of the +/-10 % robots are such robots. Most of the failures are theirs.
- A second, smaller mechanism: the perch calibration measures the moment m_C L_C and puts all of
  it into L_C, so a heavier chassis is designed with the right moment but the wrong total mass
  (u1* of eq 15 is proportional to m); the descent, with a torque margin of 0.24, loses 4 of 20.
So the >= 95 % of the issue cannot be reached on this path by estimation or gains alone: the path
has to be planned for the robot the perch calibration measured (issue 14's planner), or kept
away from the edge of the manifold.
"""

import argparse
import math

import numpy as np

import switchblade as sb

DRAWN = ("m_C", "m_T", "m_S", "J_C", "J_T", "J_S", "J_SM", "J_TM", "mu_k", "c_T", "sigma_S", "zeta_S", "L_C")
ALPHA = math.radians(150.0)
SCENARIOS = (("climb", {"sigma_S": 8.0}), ("descend", {}))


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
        ok = bool(r["completed"])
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
    print(f"{'drawn':>8}  {'scenario':>8}  completed  no balance on the path (of them failed)  failed factors")
    for names in [[n] for n in alone] + [list(DRAWN)]:
        label = names[0] if len(names) == 1 else "all"
        for kind, extra in SCENARIOS:
            done, infeasible, infeasible_failed, failed = row(kind, extra, names, args.draws, args.spread)
            shown = " ".join(f"{x:.2f}" for x in sorted(failed)) if failed else "-"
            print(f"{label:>8}  {kind:>8}  {done:>4}/{args.draws:<4}  {infeasible:>4} ({infeasible_failed})"
                  f"{'':27}{shown}")


if __name__ == "__main__":
    main()
