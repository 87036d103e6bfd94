"""RAOs from Capytaine (optional: reading a file needs xarray's NetCDF engine; no Capytaine
import is needed to read its output).

Capytaine's RAO (``capytaine.post_pro.rao(dataset)``) is an :class:`xarray.DataArray` with
dimensions ``omega`` [rad/s], ``wave_direction`` [rad] and ``radiating_dof`` (``Surge`` …
``Yaw``), complex; the NetCDF file it writes (``capytaine.io.xarray.separate_complex_values``
then ``to_netcdf``) stores each complex variable as a real one with an extra ``complex``
dimension (``re``, ``im``). Its conventions, and the conversion to the crate's
(:mod:`ttas.vessel`), made explicit:

====================  =================================  ===============================
                      Capytaine                          ttas
====================  =================================  ===============================
time dependence       ``Re(X e^{−iωt})``                 ``Re(H e^{+iωt})``: ``H = conj(X)``
wave direction        ``wave_direction`` [rad], the      ``heading_deg`` [deg], towards:
                      direction the waves travel to      ``degrees(wave_direction)``
                      (0: towards +x)                    (0°: towards the bow, +x)
phase reference       the incident wave at x = y = 0     the wave at the table's origin
rotations             rad per m of wave amplitude        rad/m (written as such)
====================  =================================  ===============================

So ``H = conj(X)``, and the table written (:func:`ttas.rao_table_text`) has ``|H| = |X|``
and the lag ``−arg H = arg X``. The body's axes must be the crate's ship axes (x forward,
y to port, z up) and the RAOs given about the point the description's ``ship.origin``
names (the sample format's (0, 0, −2) m when left out). Headings outside [0°, 180°] are
dropped (the library mirrors port–starboard); wave directions are wrapped to [0°, 360°).
"""

from __future__ import annotations

from typing import Tuple

import numpy as np

from ._ttas import TtasError
from .vessel import DOFS

__all__ = ["rao_arrays", "read_rao"]

_CAPY_DOFS = {"Surge": "surge", "Sway": "sway", "Heave": "heave", "Roll": "roll", "Pitch": "pitch", "Yaw": "yaw"}


def _merge_complex(da):
    if "complex" in da.dims:
        re = da.sel(complex="re").values
        im = da.sel(complex="im").values
        return da.isel(complex=0, drop=True).copy(data=re + 1j * im)
    return da


def read_rao(path):
    """The ``rao`` DataArray of a NetCDF file Capytaine wrote (complex values merged)."""
    import xarray as xr

    try:
        ds = xr.open_dataset(path)
    except (OSError, ValueError) as e:
        raise TtasError(f"cannot read the Capytaine file {path}: {e}") from None
    with ds:
        if "rao" not in ds:
            raise TtasError(f"the Capytaine file {path} has no `rao` variable (has {sorted(ds.data_vars)})")
        return _merge_complex(ds["rao"]).load()


def rao_arrays(rao) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(omega, heading_deg, H)`` in the crate's convention (for :func:`ttas.rao_table_text`)
    from Capytaine's RAO: a DataArray, a Dataset with a ``rao`` variable, or a NetCDF path."""
    import xarray as xr

    if isinstance(rao, xr.Dataset):
        if "rao" not in rao:
            raise TtasError("the dataset has no `rao` variable: pass capytaine.post_pro.rao(dataset)")
        rao = rao["rao"]
    elif not isinstance(rao, xr.DataArray):
        rao = read_rao(rao)
    rao = _merge_complex(rao)
    for d in ("omega", "wave_direction", "radiating_dof"):
        if d not in rao.dims:
            raise TtasError(f"Capytaine's RAO has dimensions {rao.dims}; `{d}` is missing")
    extra = [d for d in rao.dims if d not in ("omega", "wave_direction", "radiating_dof")]
    for d in extra:  # a single value (e.g. water_depth, forward_speed): drop it
        if rao.sizes[d] != 1:
            raise TtasError(f"Capytaine's RAO varies over `{d}` ({rao.sizes[d]} values): select one")
        rao = rao.isel({d: 0})
    dofs = [str(x) for x in rao["radiating_dof"].values]
    missing = [d for d in _CAPY_DOFS if d not in dofs]
    if missing:
        raise TtasError(f"Capytaine's RAO lacks the rigid-body dofs {missing}")
    rao = rao.sel(radiating_dof=list(_CAPY_DOFS)).transpose("omega", "wave_direction", "radiating_dof")
    heading = np.mod(np.degrees(np.asarray(rao["wave_direction"].values, dtype=float)), 360.0)
    keep = heading <= 180.0 + 1e-9
    order = np.argsort(heading[keep])
    omega = np.asarray(rao["omega"].values, dtype=float)
    w_order = np.argsort(omega)
    x = np.asarray(rao.values)[w_order][:, keep][:, order]
    h = np.conj(x)  # e^{−iωt} → e^{+iωt}
    assert [_CAPY_DOFS[d] for d in _CAPY_DOFS] == list(DOFS)
    return omega[w_order], np.minimum(heading[keep][order], 180.0), h
