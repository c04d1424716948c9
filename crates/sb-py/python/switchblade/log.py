"""Reading MCAP logs of the simulator (or of a robot logging the same channels) back into arrays.

The log's channels and fields are documented in ``crates/sb-sim/src/log.rs``: JSON messages on
``/state``, ``/sensors``, ``/estimate``, ``/command``, ``/mode`` and ``/events``. Reading uses
the stock ``mcap`` package, so any MCAP file with these channels works.
"""

from __future__ import annotations

import io
import json
import warnings
from os import PathLike
from typing import Any, Dict, List, Optional, Tuple, Union

import numpy as np

_MAGIC = b"\x89MCAP0\r\n"


def _complete_prefix(data: bytes) -> Optional[int]:
    """End of the last complete record of an MCAP file's framing (opcode, u64 length, body), or
    None when the file is complete (the closing magic follows a record)."""
    pos = len(_MAGIC)
    while True:
        if len(data) - pos == len(_MAGIC) and data[pos:] == _MAGIC:
            return None
        if pos + 9 > len(data):
            return pos
        end = pos + 9 + int.from_bytes(data[pos + 1 : pos + 9], "little")
        if end > len(data):
            return pos
        pos = end


def _recover(path: Any, data: bytes, end: int) -> Tuple[List[Tuple[str, int, bytes]], int]:
    """The messages of the complete records of a file cut short (every finished chunk), as
    ``mcap recover`` reads them; and how many bytes that is."""
    from mcap.exceptions import EndOfFile
    from mcap.records import Channel, Message
    from mcap.stream_reader import StreamReader

    topics: Dict[int, str] = {}
    out: List[Tuple[str, int, bytes]] = []
    try:
        for record in StreamReader(io.BytesIO(data[:end])).records:
            if isinstance(record, Channel):
                topics[record.id] = record.topic
            elif isinstance(record, Message) and record.channel_id in topics:
                out.append((topics[record.channel_id], record.log_time, record.data))
    except EndOfFile:
        pass  # the prefix ends where the unfinished record began
    return out, end


def read_log(path: Union[str, "PathLike[str]"]) -> Dict[str, Dict[str, Any]]:
    """Every channel of an MCAP log as arrays: ``log["/state"]["q"]`` is (n, 4),
    ``log["/state"]["t"]`` (n,), ``log["/events"]["kind"]`` an array of str, and so on.

    Each channel's dict also holds ``"log_time"`` [ns]. Fields missing from some messages
    (e.g. ``detail`` on events) are None there; JSON ``null`` (a non-finite number) becomes NaN
    in numeric arrays. ``log["metadata"]`` holds the metadata records by name.

    A file cut short (a run killed mid-write, a robot that lost power) is read as far as its
    last complete record, as ``mcap recover`` does: every finished chunk's messages are
    returned, with a ``RuntimeWarning`` that says how many bytes were lost (the metadata, written
    at the end, is then empty).

    Raises ``ValueError`` if the file is not an MCAP file or a message is not JSON.
    """
    from mcap.exceptions import McapError
    from mcap.reader import make_reader

    rows: Dict[str, List[dict]] = {}
    times: Dict[str, List[int]] = {}

    def add(topic: str, log_time: int, data: bytes) -> None:
        try:
            doc = json.loads(data)
        except json.JSONDecodeError as e:
            raise ValueError(f"{path}: message on {topic} is not JSON: {e}") from None
        rows.setdefault(topic, []).append(doc)
        times.setdefault(topic, []).append(log_time)

    with open(path, "rb") as f:
        data = f.read()
    if not data.startswith(_MAGIC):
        raise ValueError(f"{path}: not a readable MCAP file: it does not start with the MCAP magic")
    end = _complete_prefix(data)
    metadata: Dict[str, Dict[str, str]] = {}
    if end is None:
        try:
            reader = make_reader(io.BytesIO(data))
            for _, channel, message in reader.iter_messages(log_time_order=False):
                add(channel.topic, message.log_time, message.data)
            metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
        except McapError as e:
            raise ValueError(f"{path}: not a readable MCAP file: {e}") from None
    else:
        messages, readable = _recover(path, data, end)
        for topic, log_time, payload in messages:
            add(topic, log_time, payload)
        warnings.warn(
            f"{path}: truncated log (a run cut short): recovered {len(messages)} messages from the "
            f"first {readable} of {len(data)} bytes; the last {len(data) - readable} bytes (the "
            "unfinished chunk, the metadata and the summary) are lost",
            RuntimeWarning,
            stacklevel=2,
        )
    out: Dict[str, Dict[str, Any]] = {}
    for topic, docs in rows.items():
        keys: List[str] = []
        for d in docs:
            for k in d:
                if k not in keys:
                    keys.append(k)
        columns: Dict[str, Any] = {"log_time": np.asarray(times[topic], dtype=np.uint64)}
        for k in keys:
            values = [d.get(k) for d in docs]
            columns[k] = _column(values)
        out[topic] = columns
    out["metadata"] = metadata
    return out


def _column(values: List[Any]) -> np.ndarray:
    """A numeric array where the values are numbers or equal-length lists of numbers (None → NaN),
    else an object/str array (e.g. the Foxglove messages' lists of dicts)."""
    present = [v for v in values if v is not None]
    if present and all(isinstance(v, bool) for v in present):
        return np.asarray(values, dtype=bool)
    if present and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
        return np.asarray([np.nan if v is None else v for v in values], dtype=float)
    def numeric(x: Any) -> bool:
        return x is None or (isinstance(x, (int, float)) and not isinstance(x, bool))

    if present and all(isinstance(v, list) and all(numeric(x) for x in v) for v in present):
        width = len(present[0])
        if all(len(v) == width for v in present):
            return np.asarray(
                [[np.nan] * width if v is None else [np.nan if x is None else x for x in v] for v in values],
                dtype=float,
            )
    if present and all(isinstance(v, str) for v in present):
        return np.asarray(values, dtype=object)
    return np.asarray(values, dtype=object)
