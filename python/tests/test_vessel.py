"""RAO tables and ship-motion records from numpy arrays, read by the library as it reads the
files: the sample barge's table rebuilt from arrays drives the same run as the shipped table
(the deg→rad and modulus/phase round trip costs a few ulps: 1e-9 relative over 20 s), the
sample motion record rebuilt from arrays drives the same run bit for bit (every value is
written as its shortest round-trip decimal)."""

import csv

import numpy as np
import pytest

import ttas
from conftest import REPO, SCENARIOS

NAMES = [name for name, _, _ in ttas.OUTPUTS[1:]]


def bits(a):
    return np.ascontiguousarray(np.asarray(a, dtype=np.float64)).view(np.uint64)


def sample_barge_arrays(case="roll_5pct_critical"):
    with open(REPO / "data" / "raos_barge80.csv", newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["damping_case"] == case]
    omega = np.unique([float(r["omega_rad_s"]) for r in rows])
    heading = np.unique([float(r["heading_deg"]) for r in rows])
    rao = np.zeros((omega.size, heading.size, 6), dtype=complex)
    for r in rows:
        i = np.searchsorted(omega, float(r["omega_rad_s"]))
        j = np.searchsorted(heading, float(r["heading_deg"]))
        k = ttas.DOFS.index(r["dof"])
        amp = float(r["amplitude"])
        if r["amplitude_unit"] == "deg/m":
            amp = np.deg2rad(amp)
        rao[i, j, k] = amp * np.exp(-1j * float(r["phase_rad"]))  # the table's phase is a lag
    return omega, heading, rao


def test_an_rao_table_from_arrays_is_the_shipped_table():
    omega, heading, rao = sample_barge_arrays()
    text = ttas.rao_table_text(omega, heading, rao)
    spec = (SCENARIOS / "irregular.toml").read_text().replace('rao = "sample_barge"', 'rao = "barge.csv"')
    assert 'rao = "barge.csv"' in spec
    mine = ttas.simulate(spec, duration=20.0, files={"barge.csv": text})
    ref = ttas.simulate(SCENARIOS / "irregular.toml", duration=20.0)
    for name in NAMES:
        np.testing.assert_allclose(mine[name].values, ref[name].values, rtol=1e-9, atol=1e-12, err_msg=name)
    assert np.ptp(mine["L1"].values) > 1e-3  # the sea moves the ship (the tagline lengths)


def test_a_motion_record_from_arrays_drives_the_same_run_bit_for_bit():
    with open(SCENARIOS / "ship_motion.csv", newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    header, values = rows[0], np.array(rows[1:], dtype=float)
    assert list(header) == ["t", "angle_x", "angle_y", "angle_z", "x", "y", "z"]
    text = ttas.motion_record_text(values[:, 0], values[:, 1:4], values[:, 4:7])
    spec = (SCENARIOS / "timeseries.toml").read_text().replace('"ship_motion.csv"', '"rec.csv"')
    mine = ttas.simulate(spec, files={"rec.csv": text})
    ref = ttas.simulate(SCENARIOS / "timeseries.toml")
    for name in NAMES:
        assert np.array_equal(bits(mine[name].values), bits(ref[name].values)), name


def test_bad_arrays_are_refused_naming_them():
    omega, heading, rao = sample_barge_arrays()
    with pytest.raises(ttas.TtasError, match="shape"):
        ttas.rao_table_text(omega, heading, rao[:, :, :5])
    bad = rao.copy()
    bad[3, 2, 1] = np.nan
    with pytest.raises(ttas.TtasError, match=r"\[3, 2, 1\]"):
        ttas.rao_table_text(omega, heading, bad)
    with pytest.raises(ttas.TtasError):
        ttas.motion_record_text([0.0, 1.0], np.zeros((2, 3)), np.zeros((3, 3)))
    # A table the library refuses (headings beyond 180°, frequencies not ascending) is a SpecError
    # naming the file.
    text = ttas.rao_table_text(omega[::-1], heading, rao)
    spec = (SCENARIOS / "irregular.toml").read_text().replace('rao = "sample_barge"', 'rao = "b.csv"')
    with pytest.raises(ttas.SpecError) as e:
        ttas.simulate(spec, duration=1.0, files={"b.csv": text})
    assert e.value.key.startswith("ship.")
