"""`ttas.Plant` stepped from Python against the Rust engine's own run (`simulate`), bit for bit
over 60 s, and its snapshots.

The engine's run logs at each sample the command its law gave (`C1..C3`); a plant commanded
from Python with those tensions, sample by sample, must reproduce every logged output exactly
(`command` returns the row the run logs; `advance` integrates as the run does).
"""

import numpy as np
import pytest

import ttas
from conftest import SCENARIOS

NAMES = [name for name, _, _ in ttas.OUTPUTS[1:]]


def bits(a):
    return np.ascontiguousarray(np.asarray(a, dtype=np.float64)).view(np.uint64)


@pytest.mark.parametrize("name", ["condition1", "condition3", "hoisting"])
def test_plant_commanded_from_python_is_the_engine_bit_for_bit_over_60_s(name):
    scenario = SCENARIOS / f"{name}.toml"
    ds = ttas.simulate(scenario, duration=60.0)
    assert ds.attrs["output_every"] == 1  # every sample logged, its command with it
    plant = ttas.Plant(scenario, duration=60.0)
    commands = np.stack([ds[f"C{j}"].values for j in (1, 2, 3)], axis=1)
    rows = {k: [] for k in ["t"] + NAMES}
    for k, c in enumerate(commands.tolist()):
        plant.measure()  # what a controller reads (the sensors are sampled once per sample)
        row = plant.command(c)
        for key, v in row.items():
            rows[key].append(v)
        if k + 1 < len(commands):
            assert plant.advance() is None
    assert np.array_equal(bits(rows["t"]), bits(ds["time"].values))
    for key in NAMES:
        assert np.array_equal(bits(rows[key]), bits(ds[key].values)), key
    assert plant.report()["n_eval"] == ds.attrs["report"]["n_eval"]


def test_step_is_command_then_advance():
    a = ttas.Plant(SCENARIOS / "condition1.toml")
    b = ttas.Plant(SCENARIOS / "condition1.toml")
    for _ in range(100):
        c = a.law_command()
        s = a.step(c)
        b.command(c)
        b.advance()
        assert s == b.sample()
    assert a.t == b.t == pytest.approx(2.0, abs=0)  # 100 · 0.02, the grid's time


def test_snapshot_and_restore_replay_bit_for_bit():
    plant = ttas.Plant(SCENARIOS / "sensors.toml")
    for _ in range(50):
        plant.step_law()
    snap = plant.snapshot()
    assert snap.t == plant.t
    first = [plant.step_law() for _ in range(100)]
    plant.restore(snap)
    again = [plant.step_law() for _ in range(100)]
    assert first == again
    other = ttas.Plant(SCENARIOS / "condition3.toml")
    with pytest.raises(ttas.SimulationError):
        other.restore(snap)


def test_step_law_is_simulate():
    ds = ttas.simulate(SCENARIOS / "condition1.toml", duration=5.0)
    plant = ttas.Plant(SCENARIOS / "condition1.toml", duration=5.0)
    rows = [plant.sample()]
    for _ in range(250):
        rows.append(plant.step_law())
    # step_law returns the reached state before its next command: the state columns match.
    for key in ["theta", "psi", "theta_dot", "psi_dot", "xP", "yP", "zP", "L1", "L2", "L3"]:
        assert np.array_equal(bits([r[key] for r in rows]), bits(ds[key].values)), key


def test_bad_tensions_are_refused_as_value_errors():
    plant = ttas.Plant(SCENARIOS / "condition1.toml")
    with pytest.raises(ttas.TtasError):
        plant.step([1.0, 2.0])
    with pytest.raises(ValueError):
        plant.step("abc")
    # Non-finite and negative commands act as 0 (the engine's rule), never NaN in the outputs.
    s = plant.step([float("nan"), -1.0, 10.0])
    assert all(np.isfinite(v) for v in s.values())


RIGID = SCENARIOS / "rigid_pipe_spool.toml"


def test_a_rigid_plant_commanded_from_python_is_the_engine_bit_for_bit():
    ds = ttas.simulate(RIGID, duration=5.0)
    every = ds.attrs["output_every"]
    plant = ttas.Plant(RIGID, duration=5.0)
    assert plant.model == "rigid body"
    assert len(plant.state()) == 13 + 3
    names = ["t"] + [name for name, _, _ in ttas.OUTPUTS[1:] + ttas.POSE_OUTPUTS]
    rows = {k: [] for k in names}
    n = round(plant.duration / plant.sample_period)
    for k in range(n + 1):
        row = plant.command(plant.law_command())
        if k % every == 0 or k == n:
            for key in names:
                rows[key].append(row[key])
        if k < n:
            assert plant.advance() is None
    assert np.array_equal(bits(rows["t"]), bits(ds["time"].values))
    for key in names[1:]:
        assert np.array_equal(bits(rows[key]), bits(ds[key].values)), key
    assert plant.report()["n_eval"] == ds.attrs["report"]["n_eval"]


def test_a_rigid_plant_snapshot_replays_bit_for_bit():
    plant = ttas.Plant(RIGID)
    for _ in range(20):
        plant.step_law()
    snap = plant.snapshot()
    first = [plant.step_law() for _ in range(30)]
    assert {"yaw", "qw", "wz"} <= set(first[0])
    plant.restore(snap)
    assert [plant.step_law() for _ in range(30)] == first
    # A point-mass plant's snapshot does not fit a rigid one.
    other = ttas.Plant(SCENARIOS / "condition1.toml")
    with pytest.raises(ttas.SimulationError):
        plant.restore(other.snapshot())


ELASTIC = SCENARIOS / "elastic_taglines.toml"


def test_an_elastic_tagline_plant_gives_the_paid_out_lengths_bit_for_bit():
    """A plant with elastic taglines carries their paid-out lengths in its samples, as
    ``simulate`` does (both the engine's numbers, bit for bit)."""
    ds = ttas.simulate(ELASTIC, duration=2.0)
    every = ds.attrs["output_every"]
    pay = [name for name, _, _ in ttas.PAY_OUT_OUTPUTS]
    assert pay == ["pay_out_1", "pay_out_2", "pay_out_3"]
    plant = ttas.Plant(ELASTIC, duration=2.0)
    rows = {k: [] for k in pay}
    n = round(plant.duration / plant.sample_period)
    for k in range(n + 1):
        row = plant.command(plant.law_command())
        if k % every == 0 or k == n:
            for key in pay:
                rows[key].append(row[key])
        if k < n:
            assert plant.advance() is None
    for key in pay:
        assert np.array_equal(bits(rows[key]), bits(ds[key].values)), key
        assert np.all(ds[key].values > 0.0), key
    assert ds["pay_out_1"].attrs["units"] == "m"
    # A run without elastic taglines has none.
    assert "pay_out_1" not in ttas.simulate(SCENARIOS / "condition1.toml", duration=1.0)
    assert "pay_out_1" not in ttas.Plant(SCENARIOS / "condition1.toml").step_law()
