"""The paper's figures, reproduced live from the Rust model and controller.

    python -m switchblade.figures --out DIR [--only NAME ...] [--list]

Each figure is a function registered in :data:`FIGURES` with the file it writes and, for a PNG,
its exact pixel size (fixed figure size and dpi, no tight bounding box, so a test can check
it). Figures that need the simulator (Fig. 7, Fig. 8, Table II) are registered by the simulator's
bindings; add one with::

    @register("fig7", "fig7_balance.png", "Balance with and without friction compensation",
              needs_simulation=True)
    def fig7(path: Path) -> None:
        ...                       # write the PNG (use new_figure(...) and save(...))

    @register("table2", "table2.md", "Table II beside the paper's numbers", size_px=None)
    def table2(path: Path) -> None:
        path.write_text(...)

matplotlib is only needed here (``pip install switchblade[figures]``); the object-oriented API
is used without pyplot, so no GUI backend or global state is involved.
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Dict, Iterable, List, Optional, Sequence, Tuple

import numpy as np

import switchblade as sb

DPI = 100
"""Resolution of every PNG [dots per inch]; size_px = figsize * DPI."""


@dataclass(frozen=True)
class FigureSpec:
    """One output of the figures command."""

    name: str
    """Short name for --only ("fig3", "fig4", ...)."""
    filename: str
    """File written in the output directory."""
    title: str
    """What it shows."""
    make: Callable[[Path], None]
    """Writes the file at the given path."""
    size_px: Optional[Tuple[int, int]]
    """(width, height) of the PNG in pixels; None for a non-image output (markdown)."""
    needs_simulation: bool = False
    """Whether it runs the simulator (slow; the lead's Figs 7, 8 and Table II)."""


FIGURES: Dict[str, FigureSpec] = {}
"""The registry, in registration order (the order the command writes them)."""


def register(
    name: str,
    filename: str,
    title: str,
    *,
    size_px: Optional[Tuple[int, int]] = (800, 600),
    needs_simulation: bool = False,
) -> Callable[[Callable[[Path], None]], Callable[[Path], None]]:
    """Registers a figure function ``make(path)`` under ``name`` (see the module docs)."""

    def decorator(make: Callable[[Path], None]) -> Callable[[Path], None]:
        if name in FIGURES:
            raise ValueError(f"figure {name!r} is already registered")
        FIGURES[name] = FigureSpec(name, filename, title, make, size_px, needs_simulation)
        return make

    return decorator


def new_figure(size_px: Tuple[int, int], **kwargs):
    """A matplotlib Figure of exactly ``size_px`` pixels at :data:`DPI`, constrained layout."""
    from matplotlib.figure import Figure

    width, height = size_px
    return Figure(figsize=(width / DPI, height / DPI), dpi=DPI, layout="constrained", **kwargs)


def save(fig, path: Path) -> None:
    """Writes a PNG at :data:`DPI` without cropping (so the size is the registered one)."""
    fig.savefig(path, dpi=DPI, format="png")


# --- Fig. 3: the friction compensator (eq 20) ------------------------------------------------


@register("fig3", "fig3_friction_compensator.png", "Friction compensator u_F versus the feedback command (eq 20)",
          size_px=(1000, 450))
def fig3_friction_compensator(path: Path) -> None:
    """u_F of eq (20) against u_tilde: the sprocket channel with the paper's a_S = 0.06,
    b_S = 0.04 at three tread angles (the 1/sin(alpha) factor), and the tread-assembly channel at
    the paper's bound a_T = c_T / sigma_T with b_T = 0.04 (the experiments used a_T = 0)."""
    params = sb.Params()
    paper = sb.FrictionCompensator.paper()
    _, a_t_bound = sb.FrictionCompensator.paper_bounds(params)
    tread = sb.FrictionCompensator(a_S=0.0, b_S=0.04, a_T=a_t_bound, b_T=0.04)
    u = np.linspace(-0.2, 0.2, 801)
    u_tilde = np.column_stack([u, u])

    fig = new_figure((1000, 450))
    left, right = fig.subplots(1, 2)
    for alpha_deg in (90.0, 120.0, 150.0):
        u_f = paper.compensate(u_tilde, math.radians(alpha_deg))
        left.plot(u, u_f[:, 0], label=rf"$\alpha$ = {alpha_deg:.0f}°")
    a_s, b_s = paper.a_S, paper.b_S
    for ax, (a, b, sub) in ((left, (a_s, b_s, "S")), (right, (tread.a_T, tread.b_T, "T"))):
        ax.axhline(0.0, color="0.6", lw=0.6)
        ax.axvline(0.0, color="0.6", lw=0.6)
        for s in (-1, 1):
            ax.axvline(s * b, color="0.4", ls=":", lw=0.8)
            ax.axhline(s * a, color="0.4", ls=":", lw=0.8)
        ax.annotate(rf"$b_{sub}$ = {b:.3g}", (b, 0), xytext=(4, 4), textcoords="offset points", fontsize=8)
        ax.annotate(rf"$a_{sub}$ = {a:.3g}", (u[0], a), xytext=(2, 3), textcoords="offset points", fontsize=8)
        ax.set_xlabel(rf"feedback command $\tilde{{u}}_{sub}$ [normalised, -]")
        ax.set_ylabel(rf"compensation $u_{{F{sub}}}$ [normalised, -]")
        ax.grid(True, alpha=0.3)
    right.plot(u, tread.compensate(u_tilde, math.pi / 2)[:, 1], color="C3", label=r"$a_T = c_T / \sigma_T$ (experiments: $a_T$ = 0)")
    left.set_title(r"Sprocket motors: sat($\tilde{u}_S a_S / b_S$, $a_S$) / sin $\alpha$")
    right.set_title(r"Tread-assembly motors: sat($\tilde{u}_T a_T / b_T$, $a_T$)")
    left.legend(fontsize=8, loc="lower right")
    right.legend(fontsize=8, loc="lower right")
    save(fig, path)


# --- Fig. 4: poses along the climbing trajectory ---------------------------------------------

CLIMB_ALPHA_DEG = 150.0
"""Tread angle of the climb in Fig. 4: the paper notes a full traverse needs alpha* near 150 deg."""
STEP_RUN = 0.28
"""Run of the drawn step [m] (the model needs only the edge radius rho)."""
FIG4_SIZE_PX = (1500, 520)


def climb_poses(params: "sb.Params", alpha: float, points: int = 5) -> List[Tuple["sb.Equilibrium", dict]]:
    """``points`` equilibria evenly spaced in w* over the reachable part of the tread at alpha*,
    each with its pose (see :func:`switchblade.pose`), from the bottom of the climb up."""
    w_range = sb.feasible_w_range(params, alpha)
    if w_range is None:
        raise sb.EquilibriumError(f"no point of the tread is reachable at alpha* = {alpha} rad")
    out = []
    for w in np.linspace(w_range[0], w_range[1], points):
        eq = sb.equilibrium_at_w(params, float(w), alpha)
        out.append((eq, sb.pose(params, eq.q)))
    return out


def _idler(params: "sb.Params", eq: "sb.Equilibrium", pose: dict) -> np.ndarray:
    """Centre of the far tread pulley: the tread run's far end, r off the surface."""
    n = np.array([-math.cos(eq.alpha), math.sin(eq.alpha)])
    return pose["tread_end"] + params.r * n


def _draw_step(ax, rho: float, floor: float) -> None:
    """The step in the frame of Fig. 2: top face y = rho left of the edge, riser x = rho down to
    the floor, the next riser a run further left; the edge is the quarter circle of radius rho
    about the origin (the contact circle)."""
    arc = np.linspace(0.0, math.pi / 2, 30)
    rise = rho - floor
    x = np.concatenate([[-STEP_RUN, -STEP_RUN, -STEP_RUN - 0.2, -STEP_RUN - 0.2, 0.5, 0.5, rho],
                        rho * np.cos(arc), [-STEP_RUN]])
    y = np.concatenate([[rho, rho + rise, rho + rise, floor - 0.05, floor - 0.05, floor, floor],
                        rho * np.sin(arc), [rho]])
    ax.fill(x, y, color="0.88", ec="0.35", lw=1.0, zorder=0)


def _draw_robot(ax, params: "sb.Params", eq: "sb.Equilibrium", pose: dict) -> None:
    r, l_c = params.r, params.L_C
    alpha, theta = eq.alpha, eq.theta
    n = np.array([-math.cos(alpha), math.sin(alpha)])
    sprocket, idler = pose["sprocket"], _idler(params, eq, pose)
    # The tread loop: two straight runs and the two pulleys of radius r.
    for side in (-1, 1):
        a, b = sprocket + side * r * n, idler + side * r * n
        ax.plot([a[0], b[0]], [a[1], b[1]], color="C0", lw=1.6)
    ring = np.linspace(0, 2 * math.pi, 60)
    for c in (sprocket, idler):
        ax.plot(c[0] + r * np.cos(ring), c[1] + r * np.sin(ring), color="C0", lw=1.0)
    ax.plot(*sprocket, marker="+", color="C0", ms=8)
    # The chassis: a bar from the pivot (sprocket axis) through its centre of mass.
    tip = sprocket + 1.6 * l_c * np.array([math.sin(theta), math.cos(theta)])
    ax.plot([sprocket[0], tip[0]], [sprocket[1], tip[1]], color="C1", lw=5.0, solid_capstyle="round", alpha=0.85)
    # Balance: the overall centre of mass on the vertical through the contact point (eq 17);
    # none drawn where the tread is off the edge (an animation of the floating base).
    if pose.get("contact") is not None:
        ax.plot([pose["contact"][0]] * 2, [pose["contact"][1], pose["com"][1]], color="k", ls=":", lw=0.9)
        ax.plot(*pose["contact"], marker="x", color="k", ms=6, zorder=6)
    # Centres of mass: chassis and tread assemblies as squares, the whole robot as a circle.
    ax.plot(*pose["chassis_com"], marker="s", ms=7, color="C1", mec="k", zorder=7)
    ax.plot(*pose["tread_com"], marker="s", ms=7, color="C0", mec="k", zorder=7)
    ax.plot(*pose["com"], marker="o", ms=9, color="w", mec="k", mew=1.5, zorder=8)


@register("fig4", "fig4_climbing_poses.png", "Poses along the climbing equilibrium manifold with centres of mass",
          size_px=FIG4_SIZE_PX)
def fig4_climbing_poses(path: Path) -> None:
    """Five equilibria of the climb at alpha* = 150 deg, w* evenly over the tread (Fig. 4):
    chassis and tread-assembly centres of mass as squares, the overall one as a circle. The
    floor is drawn where the far pulley rests at the bottom of the climb."""
    from matplotlib.lines import Line2D

    params = sb.Params()
    alpha = math.radians(CLIMB_ALPHA_DEG)
    poses = climb_poses(params, alpha)
    first_eq, first_pose = poses[0]
    floor = float(_idler(params, first_eq, first_pose)[1] - params.r)
    fig = new_figure(FIG4_SIZE_PX)
    axes = fig.subplots(1, len(poses), sharex=True, sharey=True)
    for ax, (eq, pose) in zip(axes, poses):
        _draw_step(ax, params.rho, floor)
        _draw_robot(ax, params, eq, pose)
        ax.set_title(f"w* = {eq.w:.3f} m\nφ* = {eq.phi:.2f} rad, θ* = {math.degrees(eq.theta):.1f}°",
                     fontsize=9)
        ax.set_aspect("equal")
        ax.set_xlabel("X [m]")
        ax.grid(True, alpha=0.3)
    axes[0].set_xlim(-0.3, 0.35)
    axes[0].set_ylim(floor - 0.05, 0.5)
    axes[0].set_ylabel("Y [m]")
    handles = [
        Line2D([], [], color="C0", lw=1.6, label="tread assemblies"),
        Line2D([], [], color="C1", lw=5.0, label="chassis"),
        Line2D([], [], ls="", marker="s", color="C0", mec="k", label="tread-assembly centre of mass"),
        Line2D([], [], ls="", marker="s", color="C1", mec="k", label="chassis centre of mass"),
        Line2D([], [], ls="", marker="o", color="w", mec="k", mew=1.5, label="overall centre of mass"),
        Line2D([], [], ls=":", color="k", label="vertical through the contact point"),
    ]
    fig.legend(handles=handles, loc="outside lower center", ncol=6, fontsize=9)
    fig.suptitle(f"Climbing the step edge on the equilibrium manifold, α* = {CLIMB_ALPHA_DEG:.0f}° (Fig. 4)")
    save(fig, path)


# --- Fig. 7, Fig. 8 and Table II: live simulations of sb-sim ----------------------------------

PAPER_TABLE_TWO = {
    ("experiment", 0.0): (0.044, 0.352, 0.144),
    ("experiment", 0.06): (0.028, 0.169, 0.167),
    ("simulation", 0.0): (0.053, 0.466, 0.159),
    ("simulation", 0.06): (0.038, 0.326, 0.161),
}
"""Table II of the paper: (RMS (φ−α)−(φ*−α*) [rad], RMS (φ̇−α̇) [rad/s], RMS u₁) by (row, a_S)."""

_BALANCE_CACHE: Dict[Tuple[float, str], dict] = {}

SENSING = {"ideal": "ideal sensors", "paper": "sensor models, paper's chain", "kalman": "sensor models, Kalman filter"}
"""How the controller sees the plant: ideal sensors, or the modelled sensors through an estimator."""


def balance_runs(a_s: float, sensing: str) -> dict:
    """The 10 s balance scenario of §IV-D with ``sensing`` a key of :data:`SENSING` (cached:
    Fig. 7 and Table II share the runs)."""
    key = (a_s, sensing)
    if key not in _BALANCE_CACHE:
        if sensing == "ideal":
            _BALANCE_CACHE[key] = sb.simulate("balance", a_S=a_s, ideal_sensors=True)
        else:
            _BALANCE_CACHE[key] = sb.simulate("balance", a_S=a_s, estimator=sensing)
    return _BALANCE_CACHE[key]


@register("fig7", "fig7_balance.png", "Balance at α* = θ* = π/2 with and without friction compensation (sensor models, the paper's chain)",
          size_px=(1000, 800), needs_simulation=True)
def fig7_balance(path: Path) -> None:
    fig = new_figure((1000, 800))
    axes = fig.subplots(3, 1, sharex=True)
    for a_s, colour in ((0.0, "tab:red"), (0.06, "tab:blue")):
        r = balance_runs(a_s, "paper")
        t, q, qd, x_ref, u = r["t"], r["q"], r["qd"], r["x_ref"], r["u"]
        label = f"a_S = {a_s:g}"
        axes[0].plot(t, (q[:, 1] - q[:, 2]) - (x_ref[:, 0] - x_ref[:, 1]), color=colour, lw=1, label=label)
        axes[1].plot(t, qd[:, 1] - qd[:, 2], color=colour, lw=1, label=label)
        axes[2].plot(t, u[:, 0], color=colour, lw=1, label=label)
    axes[0].set_ylabel("(φ−α) − (φ*−α*) [rad]")
    axes[1].set_ylabel("φ̇ − α̇ [rad/s]")
    axes[2].set_ylabel("u₁ [−]")
    axes[2].set_xlabel("time t [s]")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right")
    fig.suptitle("Stabilizing α* = θ* = π/2 with and without friction compensation, simulation (Fig. 7)")
    save(fig, path)


@register("fig8", "fig8_traverse.png", "Traverse of 10 cm along the tread at α* = 100° in 10 s (sensor models)",
          size_px=(1000, 800), needs_simulation=True)
def fig8_traverse(path: Path) -> None:
    r = sb.simulate("traverse")
    params = sb.Params()
    t, q, x_ref = r["t"], r["q"], r["x_ref"]
    w_ref = np.array([sb.tread_position(params, x[0], x[1]) for x in x_ref])
    fig = new_figure((1000, 800))
    axes = fig.subplots(3, 1, sharex=True)
    axes[0].plot(t, q[:, 0], lw=1, label="w")
    axes[0].plot(t, w_ref, "--", lw=1, label="w*")
    axes[0].set_ylabel("w [m]")
    axes[1].plot(t, np.degrees(q[:, 2]), lw=1, label="α")
    axes[1].plot(t, np.degrees(x_ref[:, 1]), "--", lw=1, label="α*")
    axes[1].set_ylabel("α [deg]")
    axes[2].plot(t, np.degrees(q[:, 3]), lw=1, label="θ")
    axes[2].plot(t, np.degrees(x_ref[:, 2]), "--", lw=1, label="θ*")
    axes[2].set_ylabel("θ [deg]")
    axes[2].set_xlabel("time t [s]")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(loc="best")
    fig.suptitle(f"Traversing at α* = 100° (Fig. 8): {r['end']}")
    save(fig, path)


@register("rates", "climb_rates.png", "True and estimated rates on the σ_S = 8 climb: the paper's chain against the Kalman filter",
          size_px=(1000, 800), needs_simulation=True)
def climb_rates(path: Path) -> None:
    """The climb of the README's main job (seed 1) once with each estimator: the true relative
    rates and θ̇ beside each estimate, until the paper's chain falls."""
    params = sb.Params(sigma_S=8.0)
    runs = {e: sb.simulate("climb", params=params, estimator=e) for e in ("paper", "kalman")}
    t_end = min(float(r["t"][-1]) for r in runs.values())
    fig = new_figure((1000, 800))
    axes = fig.subplots(3, 1, sharex=True)
    truth = runs["kalman"]
    rates = (
        ("φ̇ − α̇ [rad/s]", lambda x: x[:, 0] - x[:, 1]),
        ("α̇ − θ̇ [rad/s]", lambda x: x[:, 1] - x[:, 2]),
        ("θ̇ [rad/s]", lambda x: x[:, 2]),
    )
    for ax, (label, f) in zip(axes, rates):
        for name, colour in (("paper", "tab:red"), ("kalman", "tab:blue")):
            r = runs[name]
            keep = r["t"] <= t_end
            ax.plot(r["t"][keep], f(r["qd"][keep, 1:]), color="0.6", lw=2.5, alpha=0.6,
                    label="true" if name == "paper" else None)
            err = np.sqrt(np.mean((f(r["x_hat"][keep, 3:]) - f(r["qd"][keep, 1:])) ** 2))
            ax.plot(r["t"][keep], f(r["x_hat"][keep, 3:]), color=colour, lw=0.8,
                    label=f"{SENSING[name].split(', ')[1]} (RMS error {err:.3f})")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    axes[2].set_xlabel("time t [s]")
    fig.suptitle(
        f"Climb α* = 150°, σ_S = 8 N·m: paper's chain {runs['paper']['end'].split(' (')[0]}; "
        f"Kalman filter {runs['kalman']['end']}"
    )
    save(fig, path)


# --- Issue 14: which robot climbs which stair (the planner's margin maps) ----------------------

DESIGN_CHANGES = (
    ("m_C", "chassis mass m_C", ()),
    ("L_C", "chassis COM offset L_C", ()),
    ("L_T", "tread COM offset L_T", ()),
    ("mu_k", "tread friction μ_k (= μ_s)", ("mu_s",)),
    ("c_T", "chassis friction c_T (= c_s)", ("c_s",)),
    ("sigma_S", "sprocket stall torque σ_S", ()),
)
"""The parameters of the design study (sb-sim ``design_study::CHANGES``), with the parameters
that change with them (a timing belt lowers static and kinetic friction together)."""


def design_margin(name: str, factor: float, rise: float, run: float = 0.279) -> float:
    """The planner's worst margin for Table I with one parameter scaled by ``factor`` (NaN where
    no path exists), on a stair of ``rise`` [m]."""
    base = sb.Params()
    companions = next((c for n, _, c in DESIGN_CHANGES if n == name), ())
    values = {n: getattr(base, n) * factor for n in (name, *companions)}
    try:
        return float(sb.plan(sb.Params(**values), rise, run)["worst_margin"])
    except sb.PlanError:
        return math.nan


@register("design", "design_margin_maps.png",
          "The planner's worst margin over one change to Table I and the stair's rise (0 contour: feasible above)",
          size_px=(1200, 700))
def design_maps(path: Path) -> None:
    """For each parameter of the design study, the worst torque margin of the planned climb over
    its factor on Table I (x, log scale) and the rise (y); the black line is margin 0, the white
    star the Table I robot on the residential step (0.178 m)."""
    factors = np.geomspace(0.25, 2.0, 13)
    rises = np.linspace(0.10, 0.20, 11)
    fig = new_figure((1200, 700))
    axes = fig.subplots(2, 3, sharey=True)
    mesh = None
    for ax, (name, label, _) in zip(axes.flat, DESIGN_CHANGES):
        grid = np.array([[design_margin(name, f, r) for f in factors] for r in rises])
        mesh = ax.pcolormesh(factors, rises, grid, shading="nearest", cmap="RdYlGn", vmin=-0.5, vmax=0.5)
        if np.nanmin(grid) < 0.0 < np.nanmax(grid):
            ax.contour(factors, rises, np.nan_to_num(grid, nan=-1.0), levels=[0.0], colors="k", linewidths=1.2)
        ax.plot([1.0], [0.178], marker="*", color="white", markeredgecolor="k", markersize=12)
        ax.set_xscale("log")
        ax.set_xticks([0.25, 0.5, 1.0, 2.0], ["×0.25", "×0.5", "×1", "×2"])
        ax.minorticks_off()
        ax.set_title(label, fontsize=10)
        ax.set_xlabel("factor on Table I")
    for ax in axes[:, 0]:
        ax.set_ylabel("rise [m]")
    if mesh is not None:
        fig.colorbar(mesh, ax=axes, label="worst torque margin (planner)")
    fig.suptitle("Planned climbs of one step edge: worst torque margin over one change to Table I and the rise")
    save(fig, path)


def table_two_markdown() -> str:
    """Table II beside the paper's numbers, as markdown."""
    lines = [
        "| source | a_S | RMS (φ−α)−(φ*−α*) [rad] | RMS (φ̇−α̇) [rad/s] | RMS u₁ | mode time NS/T/C/TC [%] | switches |",
        "|---|---|---|---|---|---|---|",
    ]
    for (row, a_s), (e, rate, u1) in PAPER_TABLE_TWO.items():
        lines.append(f"| paper, {row} | {a_s:g} | {e:.3f} | {rate:.3f} | {u1:.3f} | | |")
    for sensing, name in SENSING.items():
        for a_s in (0.0, 0.06):
            r = balance_runs(a_s, sensing)
            t2 = r["table2"]
            share = 100.0 * r["mode_time"] / max(r["mode_time"].sum(), 1e-12)
            modes = " / ".join(f"{v:.1f}" for v in share)
            lines.append(
                f"| switchblade, {name} | {a_s:g} | {t2['rms_tread_error']:.4f} | {t2['rms_tread_rate']:.4f} "
                f"| {t2['rms_u1']:.4f} | {modes} | {r['switches']} |"
            )
    return "\n".join(lines) + "\n"


@register("table2", "table2.md", "Table II (balance RMS statistics) beside the paper's numbers", size_px=None,
          needs_simulation=True)
def table2(path: Path) -> None:
    path.write_text(
        "# Table II: horizontal stability tests (α* = θ* = π/2, ρ = 0.011 m, 10 s)\n\n" + table_two_markdown(),
        encoding="utf-8",
    )


# --- the command -------------------------------------------------------------------------------


def write(out: Path, names: Optional[Iterable[str]] = None) -> List[Path]:
    """Writes the selected figures (default: all registered) into ``out``; returns the paths."""
    selected = list(FIGURES) if names is None else list(names)
    unknown = [n for n in selected if n not in FIGURES]
    if unknown:
        raise KeyError(f"unknown figure(s) {unknown}; registered: {list(FIGURES)}")
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name in selected:
        spec = FIGURES[name]
        path = out / spec.filename
        spec.make(path)
        paths.append(path)
    return paths


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m switchblade.figures", description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, help="output directory (created if missing)")
    parser.add_argument("--only", action="append", metavar="NAME", help="write only this figure (repeatable)")
    parser.add_argument("--list", action="store_true", help="list the registered figures and exit")
    args = parser.parse_args(argv)
    if args.list:
        for spec in FIGURES.values():
            size = "x".join(map(str, spec.size_px)) if spec.size_px else "-"
            print(f"{spec.name:8s} {spec.filename:36s} {size:9s} {spec.title}")
        return 0
    if args.out is None:
        parser.error("--out DIR is required")
    try:
        paths = write(args.out, args.only)
    except KeyError as e:
        parser.error(str(e))
    for p in paths:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
