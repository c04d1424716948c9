"""The worked analyses of examples/python run, on small settings, and say what they should."""

import subprocess
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "python"


def run(script, *args, cwd):
    return subprocess.run([sys.executable, str(EXAMPLES / script), *args], check=True, capture_output=True,
                          text=True, cwd=cwd, timeout=600).stdout


def test_climb_and_plot(tmp_path):
    out = run("climb_and_plot.py", "--out", str(tmp_path), "--move-time", "10", cwd=tmp_path)
    assert "plan: feasible" in out and "climb: completed" in out, out
    assert (tmp_path / "climb.mcap").stat().st_size > 100_000
    png = (tmp_path / "climb.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20_000


def test_identify_from_log(tmp_path):
    out = run("identify_from_log.py", "--out", str(tmp_path), "--supported", "3", "--edge", "4", cwd=tmp_path)
    assert "excitation:" in out and "condition number" in out, out
    # Each of the eleven parameters is printed with its error against Table I.
    rows = [line.split() for line in out.splitlines() if line.split() and line.split()[-1].endswith("%")]
    assert len(rows) == 11, out
    assert "[params]" in (tmp_path / "params.toml").read_text()
    assert "balance designed with the identified parameters, on the Table I robot: completed" in out, out


def test_identification_bindings_check_their_input(tmp_path):
    import pytest

    import switchblade as sb

    with pytest.raises(ValueError, match="no log given"):
        sb.identify([])
    with pytest.raises(ValueError, match="source must be"):
        sb.identify([tmp_path / "x.mcap"], source="truth")
    with pytest.raises(ValueError, match="cannot|No such file|not"):
        sb.identify([tmp_path / "missing.mcap"])
    with pytest.raises(ValueError, match="both durations are 0"):
        sb.excite(tmp_path / "e.mcap", supported_duration=0.0, edge_duration=0.0)
    with pytest.raises(ValueError, match="non-negative"):
        sb.excite(tmp_path / "e.mcap", supported_duration=-1.0)
    # Too little excitation (the fixture alone, briefly): the missing parameters are named.
    sb.excite(tmp_path / "short.mcap", supported_duration=1.0, edge_duration=0.0, ideal_sensors=True)
    with pytest.raises(ValueError, match="J_T"):
        sb.identify([tmp_path / "short.mcap"])


def test_robustness_sweep(tmp_path):
    out = run("robustness_sweep.py", "--draws", "4", "--move-time", "10", cwd=tmp_path)
    assert "planned climb, sigma_S = 8.0:" in out and "of 4 drawn plants (+/-10 %) completed" in out, out


def test_robustness_diagnosis(tmp_path):
    """The failure mechanism the example documents: early falls, split by the chassis's centre
    of mass. Tipping toward alpha = 180 deg comes with L_C below nominal, rolling off the start
    of the tread with L_C above it."""
    out = run("robustness_diagnosis.py", "--draws", "20", cwd=tmp_path)
    lines = out.splitlines()
    kalman = lines.index(next(l for l in lines if l.startswith("Kalman filter: completed")))
    head = lines[kalman].split()
    failed, early = int(head[5].rstrip(",")), int(head[6])
    assert failed > 0 and early >= 0.8 * failed, out
    means = {}
    for line in lines[kalman + 1:]:
        if not line.startswith("  "):
            break
        name, _, rest = line.strip().partition(":")
        means[name] = float(rest.split("factor")[1])
    assert means["tipped to alpha = 180 deg"] < 1.0 < means["rolled off the start of the tread"], out
    assert "nominal gain on the drawn linearizations: unstable for" in out
    # Drawn robots with no balance at the start point mostly fail (they start off balance).
    line = next(l for l in lines if l.startswith("no balance at the start point"))
    none, failed_none = int(line.split(": ")[1].split("/")[0]), int(line.split("failed in ")[1].split(",")[0])
    assert none > 0 and failed_none >= 0.7 * none, line
    # The perch calibration (the default) completes more of the same draws with the filter.
    cal = next(l for l in lines if l.startswith("with the perch calibration"))
    calibrated = int(cal.split("completed ")[1].split("/")[0])
    assert calibrated > int(head[3].split("/")[0]), (cal, lines[kalman])


def test_parameter_sensitivity(tmp_path):
    """What the example documents: inertias do not enter the balance (eq 17), so a drawn J_C never
    leaves the paper's path without one; a drawn L_C does, and with the chassis reserve most of
    those robots still climb and descend (before it, 8 of 9 failed)."""
    draws = 10
    out = run("parameter_sensitivity.py", "--draws", str(draws), "--params", "L_C,J_C", cwd=tmp_path)
    rows = {}
    for line in out.splitlines()[2:]:
        cells = line.split()
        drawn, kind, done = cells[0], cells[1], int(cells[2].split("/")[0])
        none, none_failed = int(cells[3]), int(cells[4].strip("()"))
        factors = [float(x) for x in cells[5:] if x != "-"]
        rows[drawn, kind] = (done, none, none_failed, factors)
    assert set(rows) == {(d, k) for d in ("L_C", "J_C", "all") for k in ("climb", "descend")}, out
    for kind in ("climb", "descend"):
        assert rows["J_C", kind][1] == 0, out
        for drawn in ("L_C", "all"):
            done, none, none_failed, factors = rows[drawn, kind]
            assert none > 0 and 2 * none_failed <= none, out
        done, _, _, factors = rows["L_C", kind]
        assert len(factors) == draws - done, out
    bad = subprocess.run([sys.executable, str(EXAMPLES / "parameter_sensitivity.py"), "--params", "L_T"],
                         capture_output=True, text=True, cwd=tmp_path, timeout=60)
    assert bad.returncode != 0 and "not a drawn parameter: L_T" in bad.stderr, bad.stderr


def test_edge_friction(tmp_path):
    """Issue 16's finding, as the example prints it: both climbs slide off a rubber-on-wood edge
    (mu = 0.8); the planned one climbs with 1.2; told 0.8 the planner has no climb, told 1.2 it
    has one that the floating base flies within that friction."""
    out = run("edge_friction.py", "--mu", "0.8,1.2", cwd=tmp_path)
    rows = [line for line in out.splitlines() if line.startswith(("main climb", "planned climb"))]
    assert len(rows) == 4, out
    main_08, _, planned_08, planned_12 = rows
    assert " False " in main_08 and "left the tread" in main_08, out
    assert " False " in planned_08 and "left the tread" in planned_08, out
    assert " True " in planned_12, out
    part2 = out.split("part 2")[1].splitlines()
    assert any(line.split()[:2] == ["0.80", "none"] and "no climb can start" in line for line in part2), out
    row = next(line.split() for line in part2 if line.split()[:1] == ["1.20"])
    assert row[1] == "feasible" and row[4] == "True" and float(row[5]) <= 1.2, out
