"""A worked analysis to copy: plan a climb, design its schedule, fly it with the robot's own
sensors, write the MCAP log, read the log back and plot it.

    python examples/python/climb_and_plot.py [--out DIR] [--sigma-s 8] [--rise 0.178] [--move-time 20]

1. ``sb.plan``: the path of largest worst torque margin up the step, and the verdict.
2. ``sb.schedule``: the paper's five-point gain schedule along the paper's constant-alpha path,
   for comparison with the gains the planned climb gets (simulate designs its own along the plan).
3. ``sb.simulate("climb", plan=...)``: the hybrid plant with the modelled sensors and the Kalman
   filter, the log written to DIR/climb.mcap while the run goes.
4. ``sb.read_log``: the log back as arrays, checked against what simulate returned; plotted to
   DIR/climb.png (tread displacement against its reference, both commands, the contact mode).

(needs matplotlib: pip install switchblade[figures])
"""

import argparse
import math
from pathlib import Path

import numpy as np

import switchblade as sb


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("out"))
    ap.add_argument("--sigma-s", type=float, default=8.0, help="sprocket stall torque [N m]")
    ap.add_argument("--rise", type=float, default=0.178)
    ap.add_argument("--move-time", type=float, default=20.0)
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    params = sb.Params(sigma_S=args.sigma_s)

    plan = sb.plan(params, rise=args.rise)
    print(f"plan: {'feasible' if plan['feasible'] else 'infeasible'}, worst margin {plan['worst_margin']:.3f} "
          f"({plan['binding']}) at w* = {plan['worst_w']:.3f} m, alpha* = {math.degrees(plan['worst_alpha']):.1f} deg; "
          f"alpha* from {math.degrees(plan['alpha'][0]):.1f} to {math.degrees(plan['alpha'][-1]):.1f} deg")

    paper = sb.schedule(params, math.radians(150))
    norms = np.linalg.norm(paper.K, axis=(1, 2))
    print(f"the paper's 150 deg schedule: |K|_F from {norms.min():.2f} to {norms.max():.2f} over {len(paper)} points")

    log_path = args.out / "climb.mcap"
    run = sb.simulate("climb", params=params, plan=plan, out=log_path,
                      move_time=args.move_time, duration=args.move_time + 2.0)
    print(f"climb: {run['end']}; RMS tread error {run['table2']['rms_tread_error']:.4f} rad, "
          f"peak |u1| {run['peak_u'][0]:.3f}; log {log_path}")

    log = sb.read_log(log_path)
    state, command = log["/state"], log["/command"]
    assert np.array_equal(state["t"], run["t"]) and np.array_equal(state["q"], run["q"])
    t = state["t"]
    tread = state["q"][:, 1] - state["q"][:, 2]
    tread_ref = command["x_ref"][:, 0] - command["x_ref"][:, 1]

    from matplotlib.figure import Figure

    fig = Figure(figsize=(9, 7), dpi=100, layout="constrained")
    ax = fig.subplots(3, 1, sharex=True)
    ax[0].plot(t, tread, label="φ − α")
    ax[0].plot(t, tread_ref, "--", label="(φ − α)*")
    ax[0].set_ylabel("tread [rad]")
    ax[0].legend()
    ax[1].plot(t, command["u"][:, 0], label="u₁ (sprocket)")
    ax[1].plot(t, command["u"][:, 1], label="u₂ (tread assembly)")
    ax[1].set_ylabel("command [-]")
    ax[1].legend()
    modes = ["NS", "T", "C", "TC"]
    ax[2].step(t, [modes.index(m) for m in state["mode"]], where="post")
    ax[2].set_yticks(range(4), modes)
    ax[2].set_ylabel("contact mode")
    ax[2].set_xlabel("time t [s]")
    fig.suptitle(f"Planned climb of a {args.rise} m step, σ_S = {args.sigma_s} N·m: {run['end']}")
    png = args.out / "climb.png"
    fig.savefig(png)
    print(f"plot: {png}")


if __name__ == "__main__":
    main()
