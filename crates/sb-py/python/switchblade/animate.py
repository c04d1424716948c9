"""An animation of a run, from its MCAP log (any scenario): the step edge, the tread assembly
and its pulleys, the chassis, the centres of mass and the contact point, frame by frame.

    python -m switchblade.animate RUN.mcap [--out RUN.gif] [--fps 20] [--speed 1] [--width 640]

GIF (Pillow, which matplotlib already needs) or MP4 (ffmpeg, when it is on the PATH), by the
output's suffix. The robot is drawn from the log's ``/state`` (q = w, φ, α, θ) with the
geometry of the parameters in its metadata (the plant's, where a robustness run drew them),
through :func:`switchblade.pose` and the drawing of Fig. 4 (:mod:`switchblade.figures`); where
``/state`` carries the sprocket axis ``p_S`` (the floating base, whose tread may be off the edge:
on the floor before the touch, over the edge and on the top face after the climb) the bodies are
placed from it rather than from q's w. Frames
are taken at ``fps`` per second of video; ``speed`` seconds of the run go by per second of video.

Raises ``ValueError`` for a log without ``/state`` (a firmware capture has none: the robot does
not know its true state) or without the parameters.
"""

from __future__ import annotations

import argparse
import math
import shutil
import sys
from pathlib import Path
from types import SimpleNamespace
from typing import Dict, Optional, Sequence, Tuple, Union

import numpy as np

import switchblade as sb
from switchblade import figures

DEFAULT_RISE = 0.178
"""Rise of the drawn step when the log does not say [m] (the scene channel's default)."""


def log_params(metadata: Dict[str, Dict[str, str]]) -> "sb.Params":
    """The robot of a run's metadata: ``param.*`` overridden by ``plant_param.*`` (the plant a
    robustness run simulated)."""
    meta = metadata.get("switchblade", {})
    values: Dict[str, float] = {}
    for prefix in ("param.", "plant_param."):
        for key, text in meta.items():
            if key.startswith(prefix):
                values[key[len(prefix):]] = float(text)
    if not values:
        raise ValueError("the log's metadata holds no robot parameters (param.*): not a scenario run")
    return sb.Params(**values)


def _placed(pose: Dict[str, np.ndarray], sprocket: np.ndarray, period: Optional[Tuple[float, float]] = None) -> Dict[str, Optional[np.ndarray]]:
    """``pose`` (the robot on the edge at q) moved rigidly so that its sprocket axis is at
    ``sprocket``; its contact point kept where the run still touches an edge (the shift is a
    whole number of the staircase's ``period`` (run, rise), or zero, to 0.1 mm: q is measured
    from the edge it is on), else None (on the floor, over the edge, on the top face)."""
    shift = sprocket - np.asarray(pose["sprocket"], dtype=float)
    placed: Dict[str, Optional[np.ndarray]] = {k: np.asarray(v, dtype=float) + shift for k, v in pose.items() if k != "contact"}
    k = round(float(shift[1]) / period[1]) if period else 0
    edge = np.array([-k * period[0], k * period[1]]) if period else np.zeros(2)
    placed["contact"] = np.asarray(pose["contact"], dtype=float) + edge if float(np.hypot(*(shift - edge))) < 1e-4 else None
    return placed


def _draw_stairs(ax, rho: float, rise: float, run: float, steps: int) -> None:
    """``steps`` steps of ``rise`` and ``run`` in the frame of Fig. 2: the first edge's cylinder
    (radius rho) about the origin, the k-th's a run back (−x) and a rise up, the lower floor
    at y = rho − rise."""
    arc = np.linspace(0.0, math.pi / 2, 30)
    floor = rho - rise
    xs, ys = [0.5, 0.5], [floor - 0.05, floor]
    for k in range(steps):
        cx, cy = -k * run, k * rise
        xs += [cx + rho, cx + rho] + list(cx + rho * np.cos(arc))
        ys += [cy + floor, cy] + list(cy + rho * np.sin(arc))
    top = (steps - 1) * rise + rho
    xs += [-(steps - 1) * run - 0.2, -(steps - 1) * run - 0.2]
    ys += [top, floor - 0.05]
    ax.fill(xs, ys, color="0.88", ec="0.35", lw=1.0, zorder=0)


def _frames(t: np.ndarray, fps: float, speed: float) -> np.ndarray:
    """Indices of the states shown: one per 1/fps of video, speed seconds of run each second."""
    times = np.arange(t[0], t[-1] + 1e-12, speed / fps)
    return np.minimum(np.searchsorted(t, times), len(t) - 1)


def animate(
    log_path: Union[str, Path],
    out: Union[str, Path],
    *,
    fps: float = 20.0,
    speed: float = 1.0,
    width_px: int = 640,
    height_px: int = 400,
) -> Dict[str, float]:
    """Writes the animation of the run logged at ``log_path`` to ``out`` (``.gif`` or ``.mp4``);
    returns {"frames", "duration_s", "run_s"}. ValueError for bad settings or a log without
    ``/state``."""
    if not (fps > 0 and math.isfinite(fps)) or not (speed > 0 and math.isfinite(speed)):
        raise ValueError(f"fps and speed must be positive, got fps={fps}, speed={speed}")
    if width_px < 64 or height_px < 64:
        raise ValueError(f"the frame must be at least 64 x 64 pixels, got {width_px} x {height_px}")
    out = Path(out)
    suffix = out.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise ValueError(f"{out}: the animation is written as .gif or .mp4, not '{out.suffix}'")
    if suffix == ".mp4" and shutil.which("ffmpeg") is None:
        raise ValueError("an .mp4 needs ffmpeg on the PATH; write a .gif instead")
    log = sb.read_log(log_path)
    if "/state" not in log:
        raise ValueError(f"{log_path}: no /state channel (a robot's telemetry has no true state to draw)")
    params = log_params(log.get("metadata", {}))
    t = np.asarray(log["/state"]["t"], dtype=float)
    q = np.asarray(log["/state"]["q"], dtype=float)
    modes = log["/state"].get("mode")
    shown = _frames(t, fps, speed)

    poses = [sb.pose(params, q[i]) for i in shown]
    meta = log.get("metadata", {}).get("switchblade", {})
    rise = float(meta.get("rise_m", DEFAULT_RISE))
    run, steps = float(meta.get("run_m", figures.STEP_RUN)), int(meta.get("steps", 1))
    sprocket = log["/state"].get("p_S")
    if sprocket is not None:
        period = (run, rise) if steps > 1 else None
        poses = [_placed(pose, np.asarray(sprocket[i], dtype=float), period) for pose, i in zip(poses, shown)]
    eqs = [SimpleNamespace(alpha=float(q[i, 2]), theta=float(q[i, 3])) for i in shown]
    idlers = [figures._idler(params, e, p) for e, p in zip(eqs, poses)]
    floor = min(params.rho - rise, min(float(c[1]) for c in idlers) - params.r)
    points = np.array([p[k] for p in poses for k in ("sprocket", "chassis_com", "com")] + idlers)
    tips = np.array([p["sprocket"] + 1.6 * params.L_C * np.array([math.sin(e.theta), math.cos(e.theta)]) for e, p in zip(eqs, poses)])
    allp = np.vstack([points, tips, [[0.0, floor]]])
    pad = 0.08
    lo, hi = allp.min(axis=0) - pad, allp.max(axis=0) + pad
    # Equal scales: widen the short side to the frame's aspect ratio.
    aspect = width_px / height_px
    span = hi - lo
    if span[0] / span[1] < aspect:
        grow = (span[1] * aspect - span[0]) / 2
        lo[0], hi[0] = lo[0] - grow, hi[0] + grow
    else:
        grow = (span[0] / aspect - span[1]) / 2
        lo[1], hi[1] = lo[1] - grow, hi[1] + grow

    from matplotlib.animation import FFMpegWriter, PillowWriter
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width_px / figures.DPI, height_px / figures.DPI), dpi=figures.DPI)
    ax = fig.add_axes((0, 0, 1, 1))
    writer = PillowWriter(fps=fps) if suffix == ".gif" else FFMpegWriter(fps=fps)
    out.parent.mkdir(parents=True, exist_ok=True)
    scenario = log.get("metadata", {}).get("switchblade", {}).get("scenario", "run")
    with writer.saving(fig, str(out), dpi=figures.DPI):
        for n, i in enumerate(shown):
            ax.clear()
            ax.set_xlim(lo[0], hi[0])
            ax.set_ylim(lo[1], hi[1])
            ax.set_aspect("equal")
            ax.axis("off")
            if steps > 1:
                _draw_stairs(ax, params.rho, rise, run, steps)
            else:
                figures._draw_step(ax, params.rho, floor)
            figures._draw_robot(ax, params, eqs[n], poses[n])
            mode = f"  mode {modes[i]}" if modes is not None else ""
            ax.text(0.02, 0.96, f"{scenario}  t = {t[i]:5.2f} s{mode}", transform=ax.transAxes, va="top", family="monospace", fontsize=9)
            writer.grab_frame()
    return {"frames": float(len(shown)), "duration_s": len(shown) / fps, "run_s": float(t[-1] - t[0])}


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m switchblade.animate", description=__doc__.split("\n\n")[0])
    ap.add_argument("log", type=Path, help="the run's MCAP log")
    ap.add_argument("--out", type=Path, help="the animation (.gif or .mp4; default: the log's name with .gif)")
    ap.add_argument("--fps", type=float, default=20.0, help="frames per second of video (default 20)")
    ap.add_argument("--speed", type=float, default=1.0, help="seconds of the run per second of video (default 1)")
    ap.add_argument("--width", type=int, default=640, help="frame width [px] (default 640)")
    ap.add_argument("--height", type=int, default=400, help="frame height [px] (default 400)")
    a = ap.parse_args(argv)
    out = a.out or a.log.with_suffix(".gif")
    try:
        r = animate(a.log, out, fps=a.fps, speed=a.speed, width_px=a.width, height_px=a.height)
    except (ValueError, OSError) as e:
        print(f"switchblade.animate: {e}", file=sys.stderr)
        return 2
    print(f"{out}: {int(r['frames'])} frames, {r['duration_s']:.1f} s of video for {r['run_s']:.1f} s of run")
    return 0


if __name__ == "__main__":
    sys.exit(main())
