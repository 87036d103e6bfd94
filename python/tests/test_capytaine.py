"""A Capytaine run read into ttas (skipped without capytaine): a small box barge computed here
(a coarse mesh, six frequencies, three headings: a few seconds), its RAO read by
`ttas.capytaine.rao_arrays` — from the DataArray and from the NetCDF file Capytaine writes —
drives the same run, bit for bit, as the same RAO written by hand as the crate's CSV table
(conjugate for the time convention: amplitude |X|, lag arg X; headings in degrees)."""

import cmath

import numpy as np
import pytest

import ttas
from conftest import SCENARIOS

NAMES = [name for name, _, _ in ttas.OUTPUTS[1:]]
OMEGA = np.linspace(0.3, 2.0, 6)
DIRECTIONS_DEG = [0.0, 90.0, 180.0]


def bits(a):
    return np.ascontiguousarray(np.asarray(a, dtype=np.float64)).view(np.uint64)


@pytest.fixture(scope="module")
def barge_rao():
    cpt = pytest.importorskip("capytaine")
    import xarray as xr

    mesh = cpt.mesh_parallelepiped(size=(10.0, 4.0, 2.0), center=(0.0, 0.0, 0.0), resolution=(10, 4, 2))
    body = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(rotation_center=(0.0, 0.0, -2.0)),
                            center_of_mass=(0.0, 0.0, -0.5))
    body = body.immersed_part()
    body.inertia_matrix = body.compute_rigid_body_inertia()
    body.hydrostatic_stiffness = body.compute_hydrostatic_stiffness()
    matrix = xr.Dataset(coords={
        "omega": OMEGA,
        "wave_direction": np.radians(DIRECTIONS_DEG),
        "radiating_dof": list(body.dofs),
        "water_depth": [np.inf],
        "rho": [1025.0],
    })
    ds = cpt.BEMSolver().fill_dataset(matrix, body)
    return cpt, ds, cpt.post_pro.rao(ds)


def by_hand_csv(rao):
    """The crate's CSV written directly from Capytaine's array (e^{−iωt}: the lag is arg X)."""
    lines = ["omega_rad_s,heading_deg,dof,amplitude,amplitude_unit,phase_rad"]
    rao = rao.squeeze()
    for w in rao["omega"].values:
        for b in rao["wave_direction"].values:
            for dof in ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"]:
                x = complex(rao.sel(omega=w, wave_direction=b, radiating_dof=dof).values)
                unit = "m/m" if dof in ("Surge", "Sway", "Heave") else "rad/m"
                lines.append(f"{float(w)!r},{float(np.degrees(b))!r},{dof.lower()},{abs(x)!r},{unit},{cmath.phase(x) if x != 0 else 0.0!r}")
    return "\n".join(lines) + "\n"


def run(files):
    spec = (SCENARIOS / "irregular.toml").read_text().replace('rao = "sample_barge"', 'rao = "capy.csv"')
    return ttas.simulate(spec, duration=10.0, files={"capy.csv": files})


def test_a_capytaine_rao_drives_the_same_run_as_its_table(barge_rao, tmp_path):
    cpt, ds, rao = barge_rao
    omega, heading, h = ttas.capytaine.rao_arrays(rao)
    assert np.array_equal(omega, OMEGA) and np.array_equal(heading, DIRECTIONS_DEG)
    mine = run(ttas.rao_table_text(omega, heading, h))
    ref = run(by_hand_csv(rao))
    for name in NAMES:
        assert np.array_equal(bits(mine[name].values), bits(ref[name].values)), name
    assert np.ptp(mine["L1"].values) > 1e-3
    # The NetCDF file Capytaine writes (complex values split on a `complex` dimension).
    path = tmp_path / "barge.nc"
    cpt.export_dataset(path, ds.assign(rao=rao), format="netcdf")
    w2, h2, x2 = ttas.capytaine.rao_arrays(path)
    assert np.array_equal(w2, omega) and np.array_equal(h2, heading) and np.array_equal(x2, h)


def test_a_dataset_without_rao_is_refused(barge_rao):
    _, ds, _ = barge_rao
    with pytest.raises(ttas.TtasError, match="rao"):
        ttas.capytaine.rao_arrays(ds)
