"""Sweeps: the same rows, seed for seed, run here, on threads, on processes, on a real Dask
LocalCluster and on sb-sim's rayon pool; a sweep with bad points returns every good result with
the bad ones marked."""

import concurrent.futures

import numpy as np
import pandas as pd
import pytest

import switchblade as sb

POINTS = [
    {"scenario": "balance", "duration": 1.0, "seed": seed, "params": {"sigma_S": 4.0 + 0.2 * seed}}
    for seed in range(1, 7)
] + [
    {"scenario": "balance", "duration": 1.0, "seed": 3, "ideal_sensors": True},
    {"scenario": "balance", "duration": 1.0, "params": {"m_C": -1.0}},  # invalid: negative mass
    {"scenario": "hover", "duration": 1.0},  # invalid: no such scenario
    {"scenario": "balance", "duration": 1.0, "frobnicate": 2},  # invalid: unknown setting
]
BAD = [7, 8, 9]
NUMERIC = ["t_end", "rms_tread_error", "rms_tread_rate", "rms_u1", "peak_u1", "peak_u2", "energy_residual"]


@pytest.fixture(scope="module")
def serial():
    return sb.sweep(POINTS)


def test_rows_and_bad_points(serial):
    assert isinstance(serial, pd.DataFrame) and list(serial["index"]) == list(range(len(POINTS)))
    good = serial.drop(index=BAD)
    assert good["error"].isna().all() and good["completed"].all()
    assert (good["t_end"] == 1.0).all()
    assert "params.sigma_S" in serial.columns and serial.loc[0, "params.sigma_S"] == 4.2
    bad = serial.loc[BAD]
    assert not bad["completed"].any()
    assert "m_C" in bad.loc[7, "error"] and "hover" in bad.loc[8, "error"] and "frobnicate" in bad.loc[9, "error"]
    # Seeds and parameters matter: the rows are different runs.
    assert len(set(good["rms_tread_rate"])) == len(good)
    # A row is what simulate reports for the same settings.
    run = sb.simulate("balance", duration=1.0, seed=2, params=sb.Params(sigma_S=4.4))
    assert serial.loc[1, "rms_tread_rate"] == run["table2"]["rms_tread_rate"]
    assert serial.loc[1, "switches"] == run["switches"] and serial.loc[1, "steps"] == run["steps"]


def same(a, b):
    pd.testing.assert_frame_equal(a.drop(columns=["error"]), b.drop(columns=["error"]))
    assert list(a["error"].isna()) == list(b["error"].isna())


def test_threads_processes_and_rayon_give_the_same_rows(serial):
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        same(sb.sweep(POINTS, executor=pool), serial)
    with concurrent.futures.ProcessPoolExecutor(2) as pool:
        same(sb.sweep(POINTS, executor=pool), serial)
    for threads in (1, 2):
        same(sb.sweep(POINTS, executor="rayon", threads=threads), serial)
    with pytest.raises(ValueError, match="executor must be"):
        sb.sweep(POINTS, executor="spark")


def test_a_dask_local_cluster_gives_the_same_rows(serial):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            assert len(client.scheduler_info()["workers"]) == 2
            same(sb.sweep(POINTS, executor=client), serial)
            same(sb.sweep(POINTS, executor=client.get_executor()), serial)
    for column in NUMERIC:
        assert np.isfinite(serial.drop(index=BAD)[column]).all()


def test_the_throughput_example_runs_and_agrees(tmp_path):
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parents[2] / "examples" / "python" / "sweep_throughput.py"
    out = subprocess.run([sys.executable, str(script), "--runs", "8", "--duration", "1"], check=True,
                         capture_output=True, text=True, cwd=tmp_path).stdout
    assert "identical rows from every runner; 8 of 8 runs completed" in out
    assert out.count("runs/s") == 4


def test_the_design_study_throughput_example_runs_and_agrees(tmp_path):
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parents[2] / "examples" / "python" / "design_study_throughput.py"
    out = subprocess.run([sys.executable, str(script), "--seeds", "2", "--candidates", "3"], check=True,
                         capture_output=True, text=True, cwd=tmp_path).stdout
    assert "identical rows from every runner; 6 of 6 runs completed" in out, out
    assert out.count("runs/s") == 4
    assert "Table I" in out and "m_C x0.9" in out
