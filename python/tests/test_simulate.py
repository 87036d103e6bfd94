"""`ttas.simulate` against the built CLI: every sample scenario, every column, bit for bit.

The CLI writes each value as its shortest round-trip decimal (`{x}` in Rust), so `float()` of
its text is the engine's double exactly; the comparison is on the bits (`view(uint64)`), no
tolerance. The time column is the grid time `k·ts` in decimal (the CLI's definition, its
module docs): on the grid the test checks that decimal exactly (`Decimal`), off it (a located
event) the time itself.
"""

import csv
import json
import subprocess
from decimal import Decimal
from pathlib import Path

import numpy as np
import pytest

import ttas
from conftest import SCENARIOS

# Every sample scenario, the rigid payload's too (its attitude columns after the 17 of every
# model).
SCENARIO_FILES = sorted(SCENARIOS.glob("*.toml"))
RIGID_FILES = [p for p in SCENARIO_FILES if 'model = "rigid"' in p.read_text()]
# Elastic taglines: their paid-out lengths after every other column.
ELASTIC_FILES = [p for p in SCENARIO_FILES if "[taglines]" in p.read_text()]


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
    assert len(SCENARIO_FILES) >= 10, SCENARIO_FILES
    assert RIGID_FILES, "a rigid payload's sample scenario"
    assert ELASTIC_FILES, "an elastic-tagline sample scenario"


def on_grid(text, t, period):
    """The CLI's time text of the float time ``t``: ``k·ts`` in decimal on the grid, else the
    time itself."""
    k = round(t / period)
    if t == period * k and Decimal(text) == Decimal(repr(period)) * k:
        return True
    return float(text) == t


@pytest.mark.parametrize("scenario", SCENARIO_FILES, ids=lambda p: p.stem)
def test_simulate_gives_the_cli_numbers_bit_for_bit(cli, scenario, tmp_path):
    header, rows, events = run_cli(cli, scenario, tmp_path / "run.csv")
    ds = ttas.simulate(scenario)
    rigid = scenario in RIGID_FILES
    elastic = scenario in ELASTIC_FILES
    columns = (
        ttas.OUTPUTS
        + (ttas.POSE_OUTPUTS if rigid else ())
        + (ttas.PAY_OUT_OUTPUTS if elastic else ())
    )
    assert header == [name for name, _, _ in columns]
    assert ds.attrs["payload_model"] == ("rigid body" if rigid else "point mass")
    assert ds.sizes["time"] == len(rows)
    table = list(zip(*rows))
    for j, name in enumerate(header[1:], start=1):
        cli_values = np.array([float(x) for x in table[j]])
        assert np.array_equal(bits(ds[name].values), bits(cli_values)), name
        assert ds[name].attrs["units"] == columns[j][1]
        assert ds[name].attrs["long_name"] == columns[j][2]
    period = ds.attrs["sample_period"]
    for t, text in zip(ds["time"].values.tolist(), table[0]):
        assert on_grid(text, t, period), (text, t)
    # The event log: the CLI's, event by event (saturation, speed limit, the run's end).
    mine = ds.attrs["events"]
    assert len(mine) == len(events)
    for e, m in zip(events, mine):
        assert e["event"] == m["event"]
        assert on_grid(e["t"], m["t"], period), (e, m)
        assert e["line"] == ("" if m["line"] is None else str(m["line"]))
        assert np.array_equal(bits([float(e["value"])]), bits([m["value"]])), (e, m)
    assert mine[-1]["event"] == ds.attrs["report"]["stop"]
    assert json.loads(ds.attrs["events_json"]) == mine


def test_the_events_are_saturation_and_speed_limit_starts_and_ends():
    # A scenario whose law hits its bounds: the log pairs each start with an end (or the run's
    # end), line by line.
    found = set()
    for scenario in SCENARIO_FILES:
        events = ttas.simulate(scenario, duration=20.0).attrs["events"]
        state = {}
        for e in events[:-1]:
            kind, _, edge = e["event"].rpartition("_")
            assert e["line"] in (1, 2, 3)
            key = (kind, e["line"])
            assert state.get(key, "end") != edge, e  # starts and ends alternate
            state[key] = edge
            found.add(kind)
    assert "saturation" in found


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
