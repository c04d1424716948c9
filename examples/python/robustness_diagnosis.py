"""A worked diagnosis: why the whole-tread climb (sigma_S = 8, alpha* = 150 deg) fails on robots
drawn +/-10 % from the model (issue 12's robustness row), and what that says about the fix.

    python examples/python/robustness_diagnosis.py [--draws 40] [--spread 0.1]

Each draw (numpy's generator, seed = draw index) scales the masses, inertias, mu_k, c_T,
sigma_S, zeta_S and L_C uniformly within +/-spread; the controller and the filter keep the
nominal design (``calibrate_chassis=False``; the last line gives the same draws with the perch
calibration, the default, which designs for the moments measured at rest). For each draw it prints how the climb ended with ideal sensors and with the
Kalman filter, and the spectral radius of the nominal gain closed around the drawn robot's
linearization (at five points of the climb, the worst), and whether the drawn robot has a
balance at all at the climb's start point (w* = 0, alpha* = 150 deg: eq 17's arcsin). The
summary says:

- how many runs failed, and how many of those within the first 3 s;
- how they failed: the whole robot tipping toward alpha = 180 deg (out of the model's domain),
  or rolling back off the start of the tread (w < -2 cm), with the mean L_C factor of each;
- how many drawn robots cannot balance at the start point;
- how often the nominal gain leaves the linearized loop unstable.

What it shows (100 draws, 2026-12-15): with the Kalman filter 43 of 100 complete, and 55 of
the 57 failures come within 3 s of the start.
- **41 of the 100 drawn robots cannot balance at the start point at all.** At w* = 0 and
  alpha* = 150 deg, eq (17) puts the nominal chassis at theta* = -76 deg, with an arcsin
  argument of -0.97. A chassis moment m_C L_C about 3 % short pushes it beyond -1. 36 of those
  41 fail (they start at the model's pose and tip). But this is not what limits the rate:
  started 2-3 cm up the tread, where all 100 can balance, the climb completes 43-44/100 all
  the same.
- What does limit it: the controller pulls each robot toward the model's balance, and many fall
  before the integral states find the difference. The failures split by where
  the chassis's centre of mass is: nearer the pivot (35 runs, mean L_C × 0.94) the whole robot
  tips toward alpha = 180 deg; farther out (21 runs, L_C × 1.06) it rolls back off the start of
  the tread, 2 cm away, within half a second.
- The nominal gain leaves the linearized loop unstable for 17 of 100 draws somewhere along
  the climb, and barely (worst radius 1.0035): not the cause.
- With the perch calibration (the default: two perches, and the path kept where the measured
  robot has a chassis moment reserve), the same draws complete 99/100 with the Kalman filter and
  100/100 with ideal sensors (63/100 and 50/100 with the one-perch calibration alone).
"""

import argparse
import math

import numpy as np

import switchblade as sb

DRAWN = ("m_C", "m_T", "m_S", "J_C", "J_T", "J_S", "J_SM", "J_TM", "mu_k", "c_T", "sigma_S", "zeta_S", "L_C")
ALPHA = math.radians(150.0)


def draw(p0, seed, spread):
    rng = np.random.default_rng(seed)
    return {n: getattr(p0, n) * rng.uniform(1 - spread, 1 + spread) for n in DRAWN}


def linear_radius(p0, p1, gains, points):
    """The worst spectral radius of the nominal gains closed around p1's linearization."""
    worst = 0.0
    for w, k in zip(points, gains):
        try:
            eq1 = sb.equilibrium_at_w(p1, float(w), ALPHA)
        except sb.EquilibriumError:
            continue
        a, b = sb.linearize(p1, equilibrium=eq1)
        f, g, *_ = sb.c2d(*sb.augment(a, b), np.eye(8), np.eye(2), 0.01)
        worst = max(worst, float(np.max(np.abs(np.linalg.eigvals(f + g @ k)))))
    return worst


def kind(end):
    if "domain" in end:
        return "tipped to alpha = 180 deg"
    if "left the tread" in end and "w = -" in end:
        return "rolled off the start of the tread"
    return "other"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--draws", type=int, default=40)
    ap.add_argument("--spread", type=float, default=0.1)
    args = ap.parse_args()
    p0 = sb.Params(sigma_S=8.0)
    lo, hi = sb.feasible_w_range(p0, ALPHA)
    points = np.linspace(lo, hi, 5)
    gains = [sb.design(p0, equilibrium=sb.equilibrium_at_w(p0, float(w), ALPHA)).K for w in points]
    rows = []
    print(f"{'draw':>4} {'L_C':>5} {'m_C':>5}  {'radius':>7}  {'start':>5}  ideal sensors / Kalman filter")
    for seed in range(args.draws):
        d = draw(p0, seed, args.spread)
        runs = {ideal: sb.simulate("climb", params=p0, ideal_sensors=ideal, plant_params=d, seed=seed, calibrate_chassis=False)
                for ideal in (True, False)}
        calibrated = {ideal: bool(sb.simulate("climb", params=p0, ideal_sensors=ideal, plant_params=d, seed=seed)["completed"])
                      for ideal in (True, False)}
        p1 = sb.Params(**d)
        radius = linear_radius(p0, p1, gains, points)
        try:
            sb.equilibrium_at_w(p1, float(lo), ALPHA)
            balanced = True
        except sb.EquilibriumError:
            balanced = False
        row = {"seed": seed, "L_C": d["L_C"] / p0.L_C, "m_C": d["m_C"] / p0.m_C, "radius": radius, "balanced": balanced,
               "calibrated_ideal": calibrated[True], "calibrated_kalman": calibrated[False]}
        for ideal, r in runs.items():
            tag = "ideal" if ideal else "kalman"
            row[tag] = bool(r["completed"])
            row[tag + "_end"] = r["end"]
            row[tag + "_t"] = float(r["t"][-1])
        rows.append(row)
        show = lambda tag: "completed" if row[tag] else f"{kind(row[tag + '_end'])} at {row[tag + '_t']:.2f} s"
        start = "ok" if balanced else "none"
        print(f"{seed:>4} {row['L_C']:5.2f} {row['m_C']:5.2f}  {radius:7.4f}  {start:>5}  {show('ideal')} / {show('kalman')}")

    n = len(rows)
    print()
    for tag, name in (("ideal", "ideal sensors"), ("kalman", "Kalman filter")):
        failed = [r for r in rows if not r[tag]]
        early = sum(r[tag + "_t"] < 3.0 for r in failed)
        print(f"{name}: completed {n - len(failed)}/{n}; failed {len(failed)}, {early} of them within 3 s")
        for k in ("tipped to alpha = 180 deg", "rolled off the start of the tread", "other"):
            these = [r for r in failed if kind(r[tag + "_end"]) == k]
            if these:
                print(f"  {k}: {len(these)}, mean L_C factor {np.mean([r['L_C'] for r in these]):.3f}")
        done = [r for r in rows if r[tag]]
        if done:
            print(f"  completed: mean L_C factor {np.mean([r['L_C'] for r in done]):.3f}")
    none = [r for r in rows if not r["balanced"]]
    print(f"no balance at the start point (w* = {lo:.3f} m, alpha* = 150 deg): {len(none)}/{n} draws; of those the "
          f"Kalman filter's runs failed in {sum(not r['kalman'] for r in none)}, the ideal sensors' in {sum(not r['ideal'] for r in none)}")
    print(f"with the perch calibration (the default): completed {sum(r['calibrated_kalman'] for r in rows)}/{n} "
          f"with the Kalman filter, {sum(r['calibrated_ideal'] for r in rows)}/{n} with ideal sensors")
    unstable = sum(r["radius"] > 1.0 for r in rows)
    print(f"nominal gain on the drawn linearizations: unstable for {unstable}/{n} draws, worst radius "
          f"{max(r['radius'] for r in rows):.4f}")


if __name__ == "__main__":
    main()
