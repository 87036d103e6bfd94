"""Sweeps: one description run over a grid of values of some of its keys (``ship.hs``,
``ship.tp``, ``ship.heading_deg``, ``hoist.length``, …), each case through :func:`ttas.simulate`
and reduced to a few numbers, the results an :class:`xarray.Dataset` over the grid's axes.

The cases run on threads by default (the engine releases the GIL, so they run in parallel), or
on any :class:`concurrent.futures.Executor` passed as ``executor``: a process pool, or a Dask
distributed client's executor (``client.get_executor()``) to go beyond one machine. Every case
is the same pure function of its description, so the results are identical whatever the
executor (the cases are gathered by their grid index, not in completion order). Progress is
shown with tqdm when it is installed and ``progress`` is true.
"""

from __future__ import annotations

import copy
import itertools
import os
from concurrent.futures import Executor, ThreadPoolExecutor
from typing import Any, Callable, Dict, Mapping, Optional, Sequence

import numpy as np

from ._ttas import SpecError, TtasError

__all__ = ["sweep", "report_quantities"]

#: The default reduction's variables: the run's report (the CLI's summary line).
REPORT_VARIABLES = {
    "min_hoist_tension": ("N", "smallest hoist tension over the run"),
    "min_tension": ("N", "smallest tagline tension over the run"),
    "max_tension": ("N", "largest tagline tension over the run"),
    "saturated_samples": ("1", "controller samples with a command at a tension bound"),
    "speed_limit_events": ("1", "located winch speed-limit crossings"),
    "t_end": ("s", "end of the run (earlier than the duration: a slack rope or singular state)"),
    "max_abs_theta": ("rad", "largest |theta| over the run"),
    "max_abs_psi": ("rad", "largest |psi| over the run"),
}


def report_quantities(ds) -> Dict[str, float]:
    """The default reduction of one run: its report's extremes and tallies, and the largest
    rope angles (the samples' own values)."""
    r = ds.attrs["report"]
    out = {k: float(r[k]) for k in REPORT_VARIABLES if k in r}
    out["max_abs_theta"] = float(np.max(np.abs(ds["theta"].values)))
    out["max_abs_psi"] = float(np.max(np.abs(ds["psi"].values)))
    return out


def _set_key(spec: dict, dotted: str, value: Any) -> None:
    table, _, key = dotted.partition(".")
    if not key or "." in key:
        raise SpecError(f"a swept key is `table.key` (e.g. `ship.hs`), got {dotted!r}")
    spec.setdefault(table, {})[key] = value


def _run_case(spec: dict, files: Optional[Mapping[str, str]], reduce: Callable) -> Dict[str, float]:
    from . import simulate

    return reduce(simulate(spec, files=files))


def _as_dict(base) -> dict:
    if isinstance(base, Mapping):
        return copy.deepcopy(dict(base))
    import tomllib  # Python ≥ 3.11; older Pythons pass a dict

    text = base
    if isinstance(base, (str, os.PathLike)) and not (isinstance(base, str) and ("\n" in base or base.lstrip().startswith("["))):
        with open(base, "rb") as f:
            return tomllib.load(f)
    return tomllib.loads(text)


def sweep(
    base,
    axes: Mapping[str, Sequence[Any]],
    *,
    reduce: Callable = report_quantities,
    executor: Optional[Executor] = None,
    max_workers: Optional[int] = None,
    files: Optional[Mapping[str, str]] = None,
    progress: bool = True,
):
    """Run ``base`` (a description: a dict, or a TOML path or text) at every point of the
    grid ``axes`` (``{"ship.hs": [1, 2, 3], "ship.tp": [6, 8, 10]}``) and return an
    :class:`xarray.Dataset` over the axes (named by their keys with ``.`` as ``_``: ``ship_hs``)
    of the values ``reduce(dataset)`` returns for each case (a dict of numbers; default
    :func:`report_quantities`).

    ``executor``: where the cases run (default a thread pool of ``max_workers`` threads,
    ``os.cpu_count()`` by default); a process pool needs ``reduce`` to be picklable (a
    module-level function). ``files`` as :func:`ttas.simulate`'s (sent to each case).
    """
    import xarray as xr

    spec0 = _as_dict(base)
    names = list(axes)
    values = [list(axes[n]) for n in names]
    if not names or any(len(v) == 0 for v in values):
        raise TtasError("a sweep needs at least one axis, each with at least one value")
    cases = []
    for point in itertools.product(*values):
        spec = copy.deepcopy(spec0)
        for name, v in zip(names, point):
            _set_key(spec, name, v.item() if isinstance(v, np.generic) else v)
        cases.append(spec)
    own = executor is None
    pool = ThreadPoolExecutor(max_workers=max_workers or os.cpu_count() or 1) if own else executor
    try:
        futures = [pool.submit(_run_case, spec, files, reduce) for spec in cases]
        results = _gather(futures, progress)
    finally:
        if own:
            pool.shutdown()
    keys = list(results[0])
    shape = tuple(len(v) for v in values)
    dims = [n.replace(".", "_") for n in names]
    data_vars = {}
    for k in keys:
        arr = np.array([r[k] for r in results], dtype=float).reshape(shape)
        unit, long_name = REPORT_VARIABLES.get(k, ("", k))
        data_vars[k] = (dims, arr, {"units": unit, "long_name": long_name} if unit else {"long_name": long_name})
    coords = {d: (d, np.asarray(v), {"long_name": n}) for d, n, v in zip(dims, names, values)}
    return xr.Dataset(data_vars, coords=coords, attrs={"cases": len(cases)})


def _gather(futures, progress: bool):
    bar = None
    if progress:
        try:
            from tqdm.auto import tqdm

            bar = tqdm(total=len(futures), desc="ttas sweep", unit="case")
        except ImportError:
            bar = None
    results = []
    try:
        for f in futures:  # in grid order: the same Dataset whatever finishes first
            results.append(f.result())
            if bar is not None:
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    return results
