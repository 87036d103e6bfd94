"""`ttas.simulate` against the built CLI: every sample scenario, every column, bit for bit.

The CLI writes each value as its shortest round-trip decimal (`{x}` in Rust), so `float()` of
its text is the engine's double exactly; the comparison is on the bits (`view(uint64)`), no
tolerance. The time column is the grid time `k·ts` in decimal (the CLI's definition, its
module docs): on the grid the test checks that decimal exactly (`Decimal`), off it (a located
event) the time itself.
"""

import csv
import subprocess
from decimal import Decimal
from pathlib import Path

import numpy as np
import pytest

import ttas
from conftest import SCENARIOS

# The point-mass scenarios (the package runs the point-mass payload; a rigid one is refused by
# name, `test_a_rigid_payload_is_refused_by_name`).
SCENARIO_FILES = sorted(p for p in SCENARIOS.glob("*.toml") if 'model = "rigid"' not in p.read_text())
RIGID_FILES = sorted(p for p in SCENARIOS.glob("*.toml") if 'model = "rigid"' in p.read_text())


def run_cli(cli, scenario, out):
    subprocess.run(
        [str(cli), "simulate", str(scenario), "--out", str(out), "--quiet", "--force"],
        check=True,
        capture_output=True,
    )
    with open(out, newline="") as f:
        rows = list(csv.reader(f))
    with open(str(out) + ".events.csv", newline="") as f:
        events = list(csv.DictReader(f))
    return rows[0], rows[1:], events


def bits(a):
    return np.ascontiguousarray(np.asarray(a, dtype=np.float64)).view(np.uint64)


def test_every_sample_scenario_is_there():
    assert len(SCENARIO_FILES) >= 9, SCENARIO_FILES


@pytest.mark.parametrize("scenario", SCENARIO_FILES, ids=lambda p: p.stem)
def test_simulate_gives_the_cli_numbers_bit_for_bit(cli, scenario, tmp_path):
    header, rows, events = run_cli(cli, scenario, tmp_path / "run.csv")
    ds = ttas.simulate(scenario)
    assert header == [name for name, _, _ in ttas.OUTPUTS]
    assert ds.sizes["time"] == len(rows)
    table = list(zip(*rows))
    for j, name in enumerate(header[1:], start=1):
        cli_values = np.array([float(x) for x in table[j]])
        assert np.array_equal(bits(ds[name].values), bits(cli_values)), name
        assert ds[name].attrs["units"] == ttas.OUTPUTS[j][1]
        assert ds[name].attrs["long_name"] == ttas.OUTPUTS[j][2]
    period = ds.attrs["sample_period"]
    ts = Decimal(repr(period))
    for t, text in zip(ds["time"].values.tolist(), table[0]):
        k = round(t / period)
        if t == period * k and Decimal(text) == ts * k:
            continue  # on the grid: the CLI writes k·ts in decimal
        assert float(text) == t, (text, t)
    # The run's end as the event log closes it.
    last = events[-1]
    mine = ds.attrs["events"][-1]
    assert last["event"] == mine["event"] == ds.attrs["report"]["stop"]
    assert float(last["value"]) == mine["value"]


@pytest.mark.parametrize("scenario", RIGID_FILES, ids=lambda p: p.stem)
def test_a_rigid_payload_is_refused_by_name(scenario):
    with pytest.raises(ttas.SpecError) as e:
        ttas.simulate(scenario)
    assert e.value.key == "payload.model"
    assert isinstance(e.value, ValueError)
    with pytest.raises(ttas.SpecError):
        ttas.Plant(scenario)


def test_to_dataframe_has_a_column_per_output():
    ds = ttas.simulate(SCENARIOS / "condition1.toml", duration=1.0)
    df = ds.to_dataframe()
    assert list(df.columns) == [name for name, _, _ in ttas.OUTPUTS[1:]]
    assert df.index.name == "time"
    assert len(df) == 51
    assert ds.attrs["report"]["t_end"] == 1.0


def test_a_spec_as_text_a_dict_and_a_path_give_the_same_run(tmp_path):
    text = (SCENARIOS / "condition2.toml").read_text()
    a = ttas.simulate(SCENARIOS / "condition2.toml", duration=2.0)
    b = ttas.simulate(text, duration=2.0)
    spec = {
        "simulation": {"duration": 2.0},
        "hoist": {"kind": "constant", "length": 1.2},
        "ship": {"kind": "sine", "condition": 2},
        "controller": {"kind": "tracking"},
        "output": {"rate_hz": 10.0},
    }
    c = ttas.simulate(spec)
    assert a.equals(b)
    assert a.sizes == c.sizes
    json_file = tmp_path / "spec.json"
    import json

    json_file.write_text(json.dumps(spec))
    d = ttas.simulate(json_file)
    assert c.equals(d)


def test_refusals_are_value_errors_naming_the_key_and_value():
    spec = {
        "simulation": {"duration": 2.0},
        "hoist": {"kind": "constant", "length": 1.2},
        "ship": {"kind": "still"},
        "controller": {"kind": "none"},
        "actuator": {"tau": -0.1},
    }
    with pytest.raises(ttas.SpecError) as e:
        ttas.simulate(spec)
    assert isinstance(e.value, ValueError)
    assert e.value.key == "actuator.tau"
    assert "-0.1" in str(e.value) and "actuator.tau" in str(e.value)
    with pytest.raises(ttas.SpecError) as e:
        ttas.simulate("[simulation]\nduration = 1.0\n[crane]\nl_mm = 0.6\n")
    assert e.value.line == 4 and "l_mm" in str(e.value)
    with pytest.raises(ttas.SpecError):
        ttas.simulate(Path("/nonexistent/scenario.toml"))
    with pytest.raises(ttas.SpecError):
        ttas.simulate({"simulation": {"duration": float("nan")}})
    with pytest.raises(ttas.SpecError):
        ttas.simulate(42)
    with pytest.raises(ttas.TtasError):
        ttas.simulate(SCENARIOS / "condition1.toml", duration=-1.0)
