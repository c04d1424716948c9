"""Sweeps: many simulations, on this process, on any ``concurrent.futures.Executor``, on a Dask
cluster, or on sb-sim's rayon pool; one row of summary statistics a run, in a pandas DataFrame.

Each point is a dict: ``{"scenario": "climb", "params": {...} or a Params, **simulate
settings}`` (``scenario`` defaults to "balance"). A point whose settings are invalid is not
lost work for the others: its row has ``error`` set (and ``completed`` False); every other row
is the run's summary. Results are identical, seed for seed, whatever runs them: each run is
independent, and every runner calls the same Rust summary (``switchblade._core._summarize``).
"""

from __future__ import annotations

from typing import Any, Dict, Iterable, List, Mapping, Optional, Tuple, Union

from . import _core

#: The summary columns of a row, after ``index`` and before ``error``.
SUMMARY_COLUMNS = (
    "completed",
    "end",
    "t_end",
    "rms_tread_error",
    "rms_tread_rate",
    "rms_u1",
    "peak_u1",
    "peak_u2",
    "switches",
    "energy_residual",
    "steps",
    "rhs_evals",
)


def _split(point: Mapping[str, Any]) -> Tuple[str, Optional[Dict[str, float]], Dict[str, Any]]:
    """(scenario, params overrides as a plain dict, the other settings): picklable for workers."""
    if not isinstance(point, Mapping):
        raise TypeError(f"a sweep point must be a dict of settings, got {type(point).__name__}")
    settings = dict(point)
    scenario = settings.pop("scenario", "balance")
    params = settings.pop("params", None)
    if isinstance(params, _core.Params):
        params = params.to_dict()
    elif params is not None and not isinstance(params, Mapping):
        raise TypeError(f"params must be a Params or a dict, got {type(params).__name__}")
    return scenario, (dict(params) if params is not None else None), settings


def _failed(message: str) -> Dict[str, Any]:
    row: Dict[str, Any] = {c: None for c in SUMMARY_COLUMNS}
    row["completed"] = False
    row["error"] = message
    return row


def run_point(point: Mapping[str, Any]) -> Dict[str, Any]:
    """One sweep point's row (what the executors run): the summary, or ``error`` set."""
    try:
        scenario, params, settings = _split(point)
        p = _core.Params(**params) if params is not None else None
        row = dict(_core._summarize(scenario, p, settings))
        row["error"] = None
        return row
    except (ValueError, TypeError) as e:
        return _failed(f"{type(e).__name__}: {e}")


def run_points(points: List[Mapping[str, Any]]) -> List[Dict[str, Any]]:
    """Rows of several points (one executor task: fewer round trips than one task a point)."""
    return [run_point(p) for p in points]


def _rayon(points: List[Mapping[str, Any]], threads: Optional[int]) -> List[Dict[str, Any]]:
    args = []
    pre: List[Optional[str]] = []
    for point in points:
        try:
            scenario, params, settings = _split(point)
            args.append((scenario, _core.Params(**params) if params is not None else None, settings))
            pre.append(None)
        except (ValueError, TypeError) as e:
            pre.append(f"{type(e).__name__}: {e}")
    results = iter(_core._sweep_rayon(args, threads))
    rows = []
    for error in pre:
        if error is not None:
            rows.append(_failed(error))
            continue
        r = next(results)
        if isinstance(r, str):
            rows.append(_failed(f"ValueError: {r}"))
        else:
            row = dict(r)
            row["error"] = None
            rows.append(row)
    return rows


def sweep(
    points: Iterable[Mapping[str, Any]],
    *,
    executor: Union[None, str, Any] = None,
    threads: Optional[int] = None,
    chunksize: int = 8,
    progress: Optional[bool] = None,
) -> "Any":
    """Runs every point and returns a pandas DataFrame, one row a point in the given order:
    ``index``, the point's settings (``scenario``, the settings, ``params.<name>`` for parameter
    overrides), the summary columns (:data:`SUMMARY_COLUMNS`) and ``error`` (None, or why the
    point could not run).

    ``executor``: None runs here, one point after another; any ``concurrent.futures.Executor``
    (threads: ``simulate`` releases the GIL; processes); a Dask ``distributed.Client`` (or its
    ``get_executor()``); or ``"rayon"`` for sb-sim's thread pool (``threads`` threads, default
    one per core). On an executor, ``chunksize`` points make one task (fewer round trips to
    the workers). ``progress``: a tqdm bar (default: on for more than 50 points when tqdm is
    installed and ``executor`` is not "rayon").
    """
    import pandas as pd

    points = list(points)
    if executor == "rayon":
        rows = _rayon(points, threads)
    elif isinstance(executor, str):
        raise ValueError(f"executor must be None, 'rayon', an Executor or a Dask Client, got '{executor}'")
    else:
        if executor is not None and hasattr(executor, "get_executor"):
            executor = executor.get_executor()  # a Dask Client
        bar = _progress(len(points), progress)
        rows = []
        if executor is None:
            for point in points:
                rows.append(run_point(point))
                if bar is not None:
                    bar.update(1)
        else:
            if chunksize < 1:
                raise ValueError(f"chunksize must be at least 1, got {chunksize}")
            chunks = [points[i : i + chunksize] for i in range(0, len(points), chunksize)]
            futures = [executor.submit(run_points, chunk) for chunk in chunks]
            for future in futures:
                done = future.result()
                rows.extend(done)
                if bar is not None:
                    bar.update(len(done))
        if bar is not None:
            bar.close()
    table = []
    for i, (point, row) in enumerate(zip(points, rows)):
        entry: Dict[str, Any] = {"index": i}
        if isinstance(point, Mapping):
            for key, value in point.items():
                if key == "params" and value is not None:
                    overrides = value.to_dict() if isinstance(value, _core.Params) else dict(value)
                    for name, v in overrides.items():
                        entry[f"params.{name}"] = v
                else:
                    entry[key] = value
        entry.setdefault("scenario", "balance")
        for column in SUMMARY_COLUMNS + ("error",):
            entry[column] = row.get(column)
        table.append(entry)
    return pd.DataFrame(table)


def _progress(total: int, progress: Optional[bool]) -> Any:
    if progress is False or (progress is None and total <= 50):
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        if progress:
            raise
        return None
    return tqdm(total=total, desc="sweep", unit="run")
