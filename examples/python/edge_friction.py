"""A worked analysis for issue 16's finding: perching on a step edge needs the treads to grip it.

    python examples/python/edge_friction.py [--mu 0.8,1.2,1.6,2.0,3.0] [--sensors]

At rest on the edge the contact force carries the robot's weight, vertically, while the tread
run's normal leans |alpha - 90 deg| from vertical, so the treads must hold a friction of
mu >= |cot alpha*| times the normal force. The edge model's rolling constraint (eq 9) never asks
for it; the floating base (sb_sim::floating, issue 16) has the edge as a unilateral Coulomb
contact and shows what a finite mu does.

Part 1 flies two climbs on the floating base with each edge friction mu: the README main job's
(sigma_S = 8, alpha* = 150 deg, static need 1.73) and the planner's path for the residential
stair (Table I, ending at alpha* = 138 deg, need 1.11). It prints how each ends and the peak
ratio of friction to normal force the run needed.

Part 2 tells the planner the friction (plan(edge_friction=mu): |alpha* - 90 deg| <= atan mu) and
flies each plan it finds on the floating base with that same mu.

What it showed (ideal sensors, 2026-12-15):

- The main climb slides off the edge for mu <= 1.6 (at 0.10 s with 0.8, 0.25 s with 1.6) and
  climbs with 2.0 and 3.0, peaking at 1.84 (with the modelled sensors and the Kalman filter it
  needs more: it tips at 11.8 s with 2.0 and peaks at 2.35 with 3.0, README).
- The planned climb slides off at 0.8 (0.20 s) and climbs from 1.2, peaking at 1.089.
- Told mu, the planner finds no climb for Table I at 0.8 (no start); at 1.2 and 1.6 it finds one
  (margins 0.003, 0.000) that the floating base flies. At 2.0 and 3.0 its verdict is infeasible
  by margins of -0.000 and -0.003: Table I's margin on this stair (0.001 unconstrained) is within
  what the planner's alpha grid resolves, and narrowing the grid's range moves it that much.
"""

import argparse
import math

import switchblade as sb


def fly(mu, sensors, **kwargs):
    r = sb.simulate("climb", floating_base=True, mu_edge=mu, ideal_sensors=not sensors, **kwargs)
    return r["end"], r["completed"], r["edge_load"]["max_friction_ratio"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mu", default="0.8,1.2,1.6,2.0,3.0", help="edge friction coefficients, comma-separated")
    ap.add_argument("--sensors", action="store_true", help="the modelled sensors and the Kalman filter (default: ideal sensors)")
    a = ap.parse_args()
    mus = [float(x) for x in a.mu.split(",")]
    planned = sb.plan()
    climbs = [
        ("main climb, sigma_S = 8, alpha* = 150 deg", abs(1.0 / math.tan(math.radians(150.0))), dict(params=sb.Params(sigma_S=8.0))),
        ("planned climb, Table I, residential stair", max(abs(1.0 / math.tan(x)) for x in planned["alpha"]), dict(plan=planned)),
    ]
    print("part 1: climbs on the floating base")
    print(f"{'climb':44} {'need':>5} {'mu':>5}  {'completed':9} {'peak':>6}  end")
    for name, need, kwargs in climbs:
        for mu in mus:
            end, done, peak = fly(mu, a.sensors, **kwargs)
            print(f"{name:44} {need:5.2f} {mu:5.2f}  {str(done):9} {peak:6.3f}  {end}")
    print()
    print("part 2: plans told the edge friction, flown with it")
    print(f"{'mu':>5}  {'plan':9} {'max alpha*':>10} {'margin':>7}  {'completed':9} {'peak':>6}  note")
    for mu in mus:
        try:
            pl = sb.plan(edge_friction=mu)
        except sb.PlanError as e:
            print(f"{mu:5.2f}  {'none':9} {'-':>10} {'-':>7}  {'-':9} {'-':>6}  {str(e)[:80]}")
            continue
        alpha_max = math.degrees(max(pl["alpha"]))
        if not pl["feasible"]:
            print(f"{mu:5.2f}  {'infeasible':9} {alpha_max:10.1f} {pl['worst_margin']:7.3f}  {'-':9} {'-':>6}  {pl['binding']}")
            continue
        end, done, peak = fly(mu, a.sensors, plan=pl)
        print(f"{mu:5.2f}  {'feasible':9} {alpha_max:10.1f} {pl['worst_margin']:7.3f}  {str(done):9} {peak:6.3f}  {end}")


if __name__ == "__main__":
    main()
