"""MCAP logs written by the Rust CLI are read back by Python's stock `mcap` reader: every
message, in order, with the same payload the Rust reader sees, and with JSON that matches the
channel's JSON schema's required fields."""

import json
import os
import subprocess
from pathlib import Path

from mcap.reader import make_reader

ROOT = Path(__file__).resolve().parents[2]


def run_built(kind, name, *args):
    """Runs the binary or example that `cargo test --workspace` built (scripts/test runs it just
    before this suite), found in CARGO_TARGET_DIR or target/. A plain `cargo run` would rebuild
    the workspace: it selects one package, so shared dependencies get other features."""
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    built = target / "debug" / ("examples" if kind == "example" else "") / name
    if built.is_file():
        command = [str(built), *args]
    else:
        command = ["cargo", "run", "-q", f"--{kind}", name, "--", *args]
    return subprocess.run(command, cwd=ROOT, check=True, capture_output=True, text=True).stdout


def test_python_reads_every_message_the_rust_reader_reads(tmp_path):
    log = tmp_path / "balance.mcap"
    run_built("bin", "switchblade", "balance", "--duration", "1.5", "--quiet", "--out", str(log))
    rust = [line.split("\t", 2) for line in run_built("example", "mcap_dump", str(log)).splitlines()]
    with open(log, "rb") as f:
        reader = make_reader(f)
        python = [(ch.topic, str(msg.log_time), msg.data.decode()) for _, ch, msg in reader.iter_messages(log_time_order=False)]
        summary = reader.get_summary()
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}
    assert [tuple(r) for r in rust] == python
    topics = [t for t, _, _ in python]
    steps = 151
    for topic in ("/state", "/sensors", "/estimate", "/command"):
        assert topics.count(topic) == steps, topic
    assert python[-1][0] == "/events" and json.loads(python[-1][2])["kind"] == "end"
    # Every payload is JSON with the fields its schema requires.
    schemas = {ch.topic: json.loads(summary.schemas[ch.schema_id].data) for ch in summary.channels.values()}
    for topic, _, data in python:
        doc = json.loads(data)
        assert set(schemas[topic]["required"]) <= set(doc), (topic, doc)
    assert all(ch.message_encoding == "json" for ch in summary.channels.values())
    assert metadata["switchblade"]["scenario"] == "balance"
    assert metadata["switchblade"]["param.m_C"] == "3.662"
