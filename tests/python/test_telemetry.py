"""Firmware telemetry to MCAP (issue 17).

The capture `tests/fixtures/firmware_balance.frames` is what the interrupt-driven firmware
image sends over its UART in QEMU (`scripts/firmware` checks, byte for byte, that it still is).
Here it is read twice, independently: by Python's struct and zlib (the frame layout of
sb-control's `telemetry` module and the standard CRC-32), and by `sb.decode_telemetry` into an
MCAP log that `sb.read_log` reads channel for channel like a simulated run's.
"""

import struct
import zlib
from pathlib import Path

import numpy as np
import pytest

import switchblade as sb

CAPTURE = Path(__file__).resolve().parents[1] / "fixtures" / "firmware_balance.frames"
FRAME = 144
CLOCK_HZ = 40e6

# The layout of sb-control's telemetry.rs (version 1), written out again here.
LAYOUT = struct.Struct("<2sBBIQIHHHBB3f2i2f6f6f2f2f2f2fII")


def parse(blob):
    """The frames of a clean capture, by struct; checks magic, version, length and CRC-32."""
    assert len(blob) % FRAME == 0
    frames = []
    for off in range(0, len(blob), FRAME):
        raw = blob[off : off + FRAME]
        v = LAYOUT.unpack(raw)
        magic, version, length = v[0], v[1], v[2]
        assert (magic, version, length) == (b"SB", 1, FRAME)
        crc = v[-1]
        assert crc == zlib.crc32(raw[:-4]), f"frame at {off}: CRC-32 mismatch"
        frames.append(
            {
                "k": v[3],
                "now": v[4],
                "flags": v[5],
                "tread_edges": v[6],
                "motor_edges": v[7],
                "mode": v[9],
                "gyro": v[11],
                "accel": v[12:14],
                "tread_counts": v[14],
                "motor_counts": v[15],
                "tread_velocity": v[16],
                "motor_velocity": v[17],
                "x_hat": v[18:24],
                "x_ref": v[24:30],
                "u": v[30:32],
                "u_feedback": v[32:34],
                "u_friction": v[34:36],
                "u_ref": v[36:38],
            }
        )
    return frames


@pytest.fixture(scope="module")
def capture():
    return CAPTURE.read_bytes()


@pytest.fixture(scope="module")
def decoded(tmp_path_factory, capture):
    out = tmp_path_factory.mktemp("telemetry") / "firmware.mcap"
    report = sb.decode_telemetry(CAPTURE, out)
    return report, sb.read_log(out)


def test_every_frame_carries_the_standard_crc32(capture):
    frames = parse(capture)
    assert len(frames) == 300
    assert [f["k"] for f in frames] == list(range(300))
    assert [f["now"] for f in frames] == [400_000 * k for k in range(300)]


def test_the_log_has_the_simulators_channels_and_fields(tmp_path, decoded):
    report, log = decoded
    assert report == {"frames": 300, "skipped_bytes": 0, "rejected_frames": 0, "gaps": 0, "messages": report["messages"]}
    sim = sb.read_log(_simulated(tmp_path))
    for topic in ("/sensors", "/estimate", "/command", "/mode"):
        assert set(log[topic]) == set(sim[topic]), topic
    # Events: a simulated run has a mode on its contact events, not on its end event.
    assert {"t", "kind", "detail"} <= set(sim["/events"]) and set(log["/events"]) == {"log_time", "t", "kind", "mode", "detail"}
    for topic in ("/sensors", "/estimate", "/command"):
        assert len(log[topic]["t"]) == 300
    # A robot has no true state.
    assert "/state" not in log
    assert log["/events"]["kind"][-1] == "end"


def _simulated(tmp_path):
    out = tmp_path / "sim.mcap"
    sb.simulate("balance", out=out, duration=0.3)
    return out


def test_the_log_holds_the_firmwares_numbers_exactly(capture, decoded):
    frames = parse(capture)
    _, log = decoded
    u = np.array([f["u"] for f in frames], dtype=np.float32)
    x = np.array([f["x_hat"] for f in frames], dtype=np.float32)
    # JSON carries the f32 values widened to f64: back to f32 they are the firmware's bits.
    assert np.array_equal(log["/command"]["u"].astype(np.float32), u)
    assert np.array_equal(log["/estimate"]["x"].astype(np.float32), x)
    assert np.array_equal(log["/command"]["x_ref"].astype(np.float32), np.array([f["x_ref"] for f in frames], dtype=np.float32))
    assert np.array_equal(log["/sensors"]["tread_counts"], [f["tread_counts"] for f in frames])
    assert np.allclose(log["/command"]["t"], np.arange(300) * 0.01, rtol=0, atol=1e-12)


def test_the_firmware_balanced(capture):
    """Physics, not bookkeeping: the recorded run starts 0.05 rad off in θ and the firmware's
    own estimate brings it back. θ̂ within 0.06 rad of θ* over the last second, |u| < 1, the
    filter's estimate of the chassis rate consistent with the gyro it reads."""
    frames = parse(capture)
    theta = np.array([f["x_hat"][2] - f["x_ref"][2] for f in frames])
    assert np.max(np.abs(theta[:20])) > 0.03
    assert np.max(np.abs(theta[-100:])) < 0.06
    u = np.array([f["u"] for f in frames])
    assert np.all(np.abs(u) < 1.0)
    assert np.any(u != 0.0)
    gyro = np.array([f["gyro"] for f in frames])
    theta_dot = np.array([f["x_hat"][5] for f in frames])
    assert np.sqrt(np.mean((gyro[1:] - theta_dot[1:]) ** 2)) < 0.1


def test_a_damaged_capture_loses_only_the_damaged_frames(tmp_path, capture):
    blob = bytearray(capture)
    blob[10 * FRAME + 70] ^= 0x08  # a flipped bit in frame 10
    damaged = bytes(blob[: 20 * FRAME]) + b"\x00garbage\x53" + bytes(blob[20 * FRAME : 299 * FRAME + 50])  # cut at the end
    path = tmp_path / "damaged.frames"
    path.write_bytes(damaged)
    report = sb.decode_telemetry(path, tmp_path / "damaged.mcap")
    assert report["frames"] == 298  # frame 10 and the cut frame 299 are lost
    assert report["skipped_bytes"] == FRAME + 9 + 50
    assert report["gaps"] == 1
    log = sb.read_log(tmp_path / "damaged.mcap")
    frames = parse(capture)
    kept = [f for f in frames if f["k"] not in (10, 299)]
    assert np.array_equal(log["/command"]["u"].astype(np.float32), np.array([f["u"] for f in kept], dtype=np.float32))


def test_bad_input_is_a_value_error(tmp_path):
    with pytest.raises(ValueError, match="telemetry"):
        sb.decode_telemetry(tmp_path / "missing.frames", tmp_path / "x.mcap")
    with pytest.raises(ValueError, match="clock_hz"):
        sb.decode_telemetry(CAPTURE, tmp_path / "x.mcap", clock_hz=0.0)
    with pytest.raises(TypeError):
        sb.decode_telemetry(CAPTURE)
