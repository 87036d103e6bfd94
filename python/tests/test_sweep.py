"""The sweep: a Dataset over the grid, identical (bit for bit) on threads, on a process pool
and on a local Dask cluster (when dask.distributed is installed), and equal to the single runs."""

from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import ttas
from ttas.sweep import report_quantities

BASE = {
    "simulation": {"duration": 4.0},
    "hoist": {"kind": "constant", "length": 1.2},
    "ship": {"kind": "spectrum", "components": 40},
    "controller": {"kind": "tracking"},
}
AXES = {"ship.hs": [1.0, 2.5], "ship.tp": [6.0, 9.0], "ship.heading_deg": [90.0, 135.0]}


def test_sweep_on_threads_equals_single_runs():
    ds = ttas.sweep(BASE, AXES, progress=False)
    assert ds["max_tension"].dims == ("ship_hs", "ship_tp", "ship_heading_deg")
    assert ds.sizes == {"ship_hs": 2, "ship_tp": 2, "ship_heading_deg": 2}
    one = dict(BASE, ship=dict(BASE["ship"], hs=2.5, tp=6.0, heading_deg=135.0))
    q = report_quantities(ttas.simulate(one))
    for k, v in q.items():
        assert ds[k].sel(ship_hs=2.5, ship_tp=6.0, ship_heading_deg=135.0).item() == v, k
    assert ds["max_abs_theta"].sel(ship_hs=2.5).mean() > ds["max_abs_theta"].sel(ship_hs=1.0).mean()


def test_threads_and_a_process_pool_give_identical_results():
    threads = ttas.sweep(BASE, AXES, progress=False)
    with ProcessPoolExecutor(max_workers=2) as pool:
        procs = ttas.sweep(BASE, AXES, executor=pool, progress=False)
    assert threads.identical(procs)


def test_a_local_dask_cluster_gives_identical_results():
    distributed = pytest.importorskip("dask.distributed")
    threads = ttas.sweep(BASE, AXES, progress=False)
    with distributed.Client(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as client:
        ds = ttas.sweep(BASE, AXES, executor=client.get_executor(), progress=False)
    assert threads.identical(ds)


def test_bad_axes_are_refused():
    with pytest.raises(ttas.SpecError):
        ttas.sweep(BASE, {"hs": [1.0]}, progress=False)
    with pytest.raises(ttas.TtasError):
        ttas.sweep(BASE, {"ship.hs": []}, progress=False)
    with pytest.raises(ttas.SpecError, match="hs"):
        ttas.sweep(BASE, {"ship.hs": [-1.0]}, progress=False)
