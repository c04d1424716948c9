"""`python -m switchblade.animate`: an animation of any scenario's log (issue 16's pictures)."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import switchblade as sb
from switchblade.animate import animate, log_params

CAPTURE = Path(__file__).resolve().parents[1] / "fixtures" / "firmware_balance.frames"


@pytest.fixture(scope="module")
def climb_log(tmp_path_factory):
    out = tmp_path_factory.mktemp("animate") / "climb.mcap"
    sb.simulate("climb", params=sb.Params(sigma_S=8.0), out=out)
    return out


def frames_of(path):
    with Image.open(path) as im:
        out = []
        for i in range(im.n_frames):
            im.seek(i)
            out.append(np.asarray(im.convert("RGB"), dtype=np.int16))
    return out


def test_a_climb_animates_and_the_robot_moves(tmp_path, climb_log):
    gif = tmp_path / "climb.gif"
    r = animate(climb_log, gif, fps=5, speed=10, width_px=160, height_px=100)
    # At 10x with 5 frames a second of video: a frame every 2 s of run, from its start.
    t = sb.read_log(climb_log)["/state"]["t"]
    assert r["run_s"] == pytest.approx(t[-1] - t[0])
    assert r["frames"] == int(r["run_s"] / 2.0 + 1e-9) + 1
    frames = frames_of(gif)
    assert len(frames) == r["frames"]
    assert frames[0].shape == (100, 160, 3)
    # The robot climbs a quarter metre up the tread: first and last frames differ in many
    # pixels, neighbouring ones in fewer (it moves smoothly), and the step (the left edge of
    # the picture) stays where it is.
    changed = lambda a, b: float(np.mean(np.any(a != b, axis=2)))
    assert changed(frames[0], frames[-1]) > 0.02
    assert changed(frames[5], frames[6]) < changed(frames[0], frames[-1])


def test_any_scenario_with_a_state_channel(tmp_path):
    log = tmp_path / "balance.mcap"
    sb.simulate("balance", out=log, duration=1.0)
    r = animate(log, tmp_path / "balance.gif", fps=10, speed=1, width_px=120, height_px=80)
    assert r["frames"] == 11


def test_the_drawn_robot_is_the_plant_of_a_robustness_run(tmp_path):
    log = tmp_path / "drawn.mcap"
    sb.simulate("balance", out=log, duration=0.2, plant_params={"L_C": 0.15})
    p = log_params(sb.read_log(log)["metadata"])
    assert p.L_C == pytest.approx(0.15)


def test_bad_input_is_a_clear_error(tmp_path, climb_log):
    with pytest.raises(ValueError, match="fps"):
        animate(climb_log, tmp_path / "x.gif", fps=0)
    with pytest.raises(ValueError, match=".gif or .mp4"):
        animate(climb_log, tmp_path / "x.avi")
    telemetry = tmp_path / "fw.mcap"
    sb.decode_telemetry(CAPTURE, telemetry)
    with pytest.raises(ValueError, match="no /state"):
        animate(telemetry, tmp_path / "x.gif")


def test_the_command_line(tmp_path, climb_log):
    gif = tmp_path / "cli.gif"
    done = subprocess.run(
        [sys.executable, "-m", "switchblade.animate", str(climb_log), "--out", str(gif), "--fps", "2", "--speed", "20",
         "--width", "100", "--height", "80"],
        capture_output=True, text=True, check=False,
    )
    assert done.returncode == 0, done.stderr
    assert "frames" in done.stdout and gif.exists()
    with Image.open(gif) as im:
        assert im.size == (100, 80)
    missing = subprocess.run([sys.executable, "-m", "switchblade.animate", str(tmp_path / "nope.mcap")],
                             capture_output=True, text=True, check=False)
    assert missing.returncode == 2 and "switchblade.animate" in missing.stderr
