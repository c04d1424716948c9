"""`python -m switchblade.figures --out DIR` writes every registered file; each PNG is non-empty
and of its registered pixel size."""

import struct
import subprocess
import sys

from switchblade import figures


def png_size(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    width, height = struct.unpack(">II", data[16:24])
    return width, height


def test_registry_has_the_model_figures():
    assert {"fig3", "fig4"} <= set(figures.FIGURES)
    assert len({s.filename for s in figures.FIGURES.values()}) == len(figures.FIGURES)


def test_figures_command_writes_every_file(tmp_path):
    out = tmp_path / "figs"
    run = subprocess.run(
        [sys.executable, "-m", "switchblade.figures", "--out", str(out)],
        capture_output=True, text=True, timeout=600, check=False,
    )
    assert run.returncode == 0, run.stderr
    for spec in figures.FIGURES.values():
        path = out / spec.filename
        assert path.is_file(), spec.name
        assert path.stat().st_size > 10_000 if spec.size_px else path.stat().st_size > 0
        if spec.size_px is not None:
            assert png_size(path) == spec.size_px, spec.name
    assert sorted(p.name for p in out.iterdir()) == sorted(s.filename for s in figures.FIGURES.values())


def test_figures_list_and_only(tmp_path):
    run = subprocess.run([sys.executable, "-m", "switchblade.figures", "--list"], capture_output=True, text=True, check=True)
    assert "fig3" in run.stdout and "fig4" in run.stdout
    assert figures.main(["--out", str(tmp_path), "--only", "fig3"]) == 0
    assert [p.name for p in tmp_path.iterdir()] == [figures.FIGURES["fig3"].filename]
