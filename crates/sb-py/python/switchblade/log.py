"""Reading MCAP logs of the simulator (or of a robot logging the same channels) back into arrays.

The log's channels and fields are documented in ``crates/sb-sim/src/log.rs``: JSON messages on
``/state``, ``/sensors``, ``/estimate``, ``/command``, ``/mode`` and ``/events``. Reading uses
the stock ``mcap`` package, so any MCAP file with these channels works.
"""

from __future__ import annotations

import json
from os import PathLike
from typing import Any, Dict, List, Union

import numpy as np


def read_log(path: Union[str, "PathLike[str]"]) -> Dict[str, Dict[str, Any]]:
    """Every channel of an MCAP log as arrays: ``log["/state"]["q"]`` is (n, 4),
    ``log["/state"]["t"]`` (n,), ``log["/events"]["kind"]`` an array of str, and so on.

    Each channel's dict also holds ``"log_time"`` [ns]. Fields missing from some messages
    (e.g. ``detail`` on events) are None there; JSON ``null`` (a non-finite number) becomes NaN
    in numeric arrays. ``log["metadata"]`` holds the metadata records by name.

    Raises ``ValueError`` if the file is not an MCAP file or a message is not JSON.
    """
    from mcap.exceptions import McapError
    from mcap.reader import make_reader

    rows: Dict[str, List[dict]] = {}
    times: Dict[str, List[int]] = {}
    try:
        with open(path, "rb") as f:
            reader = make_reader(f)
            for _, channel, message in reader.iter_messages(log_time_order=False):
                try:
                    doc = json.loads(message.data)
                except json.JSONDecodeError as e:
                    raise ValueError(f"{path}: message on {channel.topic} is not JSON: {e}") from None
                rows.setdefault(channel.topic, []).append(doc)
                times.setdefault(channel.topic, []).append(message.log_time)
            metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
    except McapError as e:
        raise ValueError(f"{path}: not a readable MCAP file: {e}") from None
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
    """A numeric array where the values are numbers or lists of numbers (None → NaN), else an
    object/str array."""
    present = [v for v in values if v is not None]
    if present and all(isinstance(v, bool) for v in present):
        return np.asarray(values, dtype=bool)
    if present and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
        return np.asarray([np.nan if v is None else v for v in values], dtype=float)
    if present and all(isinstance(v, list) for v in present):
        width = len(present[0])
        if all(len(v) == width for v in present):
            return np.asarray(
                [[np.nan] * width if v is None else [np.nan if x is None else x for x in v] for v in values],
                dtype=float,
            )
    if present and all(isinstance(v, str) for v in present):
        return np.asarray(values, dtype=object)
    return np.asarray(values, dtype=object)
