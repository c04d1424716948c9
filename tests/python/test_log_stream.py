"""Logs written while the run goes: a run kept only in its log gives the same summaries and
the same log as a kept run; a run killed with SIGKILL leaves a log that read_log recovers (with a
warning saying what was lost); memory stays bounded for long runs; too long a kept run is a
ValueError, not an abort."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import switchblade as sb

ROOT = Path(__file__).resolve().parents[2]

CHUNK_BYTES = 768 * 1024  # sb_sim::log::CHUNK_BYTES


def cli_command(*args):
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    built = target / "debug" / "switchblade"
    if built.is_file():
        return [str(built), *args]
    return ["cargo", "run", "-q", "--bin", "switchblade", "--", *args]


def test_a_run_kept_only_in_its_log_matches_a_kept_run(tmp_path):
    kept = sb.simulate("balance", duration=3.0, out=tmp_path / "kept.mcap")
    bounded = sb.simulate("balance", duration=3.0, out=tmp_path / "bounded.mcap", keep_in_memory=False)
    assert len(kept["t"]) == 301 and len(bounded["t"]) == 1
    assert bounded["t"][0] == kept["t"][-1]
    assert bounded["table2"] == kept["table2"] and bounded["summary"] == kept["summary"]
    np.testing.assert_array_equal(bounded["peak_u"], kept["peak_u"])
    assert (tmp_path / "kept.mcap").read_bytes() == (tmp_path / "bounded.mcap").read_bytes()
    log = sb.read_log(tmp_path / "bounded.mcap")
    np.testing.assert_array_equal(log["/state"]["t"], kept["t"])
    np.testing.assert_array_equal(log["/state"]["q"], kept["q"])
    with pytest.raises(ValueError, match="needs out"):
        sb.simulate("balance", duration=1.0, keep_in_memory=False)


@pytest.mark.parametrize("duration", [1e7, 1e12])
def test_too_long_a_kept_run_is_refused_before_it_starts(duration):
    t0 = time.perf_counter()
    with pytest.raises(ValueError, match="keep_in_memory=False"):
        sb.simulate("balance", duration=duration)
    assert time.perf_counter() - t0 < 2.0


def test_a_killed_run_leaves_a_log_that_read_log_recovers(tmp_path):
    path = tmp_path / "killed.mcap"
    child = subprocess.Popen(cli_command("balance", "--duration", "3600", "--quiet", "--out", str(path)),
                             cwd=ROOT, stdout=subprocess.DEVNULL)
    deadline = time.monotonic() + 300
    while not path.exists() or path.stat().st_size < 3 * CHUNK_BYTES + CHUNK_BYTES // 2:
        assert child.poll() is None, "the one-hour run ended before it was killed"
        assert time.monotonic() < deadline, "the log did not grow"
        time.sleep(0.005)
    child.send_signal(signal.SIGKILL)
    child.wait()
    size = path.stat().st_size
    with pytest.warns(RuntimeWarning, match=r"truncated log .* the last (\d+) bytes") as caught:
        log = sb.read_log(path)
    lost = int(str(caught[0].message).split("the last ")[1].split(" ")[0])
    assert 0 < lost < CHUNK_BYTES + 64 * 1024 and lost < size
    t = log["/state"]["t"]
    assert len(t) > 1000
    np.testing.assert_allclose(t, 0.01 * np.arange(len(t)), atol=1e-9)
    assert abs(len(log["/command"]["t"]) - len(t)) <= 1
    assert log["metadata"] == {}


def test_a_long_run_written_to_its_log_stays_small_in_memory(tmp_path):
    """Peak resident memory of a 30-minute run kept only in its log is within 2x of a 10 s run's
    (each in a fresh interpreter; a kept 30-minute trace would add ~150 MB)."""
    script = (
        "import resource, sys, switchblade as sb\n"
        "sb.simulate('balance', duration=float(sys.argv[1]), out=sys.argv[2], keep_in_memory=False)\n"
        "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)\n"
    )
    peak = {}
    for duration in (10.0, 1800.0):
        out = tmp_path / f"run{duration:.0f}.mcap"
        run = subprocess.run([sys.executable, "-c", script, str(duration), str(out)], check=True,
                             capture_output=True, text=True)
        peak[duration] = int(run.stdout.split()[-1])
        size = out.stat().st_size
        out.unlink()
        assert size > duration * 20_000, f"{duration} s: only {size} bytes of log"
    assert peak[1800.0] < 2 * peak[10.0], peak
