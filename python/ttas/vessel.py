"""Vessel data from numpy arrays: RAO tables and recorded ship motion, as the texts the
library reads (the files ``ship.rao`` and ``ship.path`` of a description name).

Pass them to :func:`ttas.simulate` or :class:`ttas.Plant` with ``files={name: text}`` and the
description naming ``name``: the library parses and validates them exactly as it does the
files (a value it refuses is a :class:`ttas.SpecError` naming the file and line).

RAO convention (the crate's, ``docs/waves.md``): the complex RAO ``H`` of a degree of freedom
gives its motion ``Re(H · a · e^{iωt})`` for a wave of amplitude ``a`` (per amplitude, not per
height) whose elevation at the reference point is ``Re(a · e^{iωt})``; translations in m/m,
rotations in rad/m; the table's phase is written as a lag (``phase_rad = −arg H``); headings
in degrees, the direction the waves travel *towards* (0° = towards the bow, 90° = towards
port), given on 0°–180° (the library mirrors port–starboard); the reference point is the
sample format's (0, 0, −2) m unless the description's ``ship.origin`` says otherwise.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from ._ttas import TtasError
from .sea import _float_array

__all__ = ["DOFS", "rao_table_text", "motion_record_text"]

#: The six degrees of freedom, in the order of an RAO array's last axis.
DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")


def _finite(a: np.ndarray, name: str) -> None:
    bad = ~np.isfinite(a)
    if bad.any():
        i = tuple(int(k) for k in np.argwhere(bad)[0])
        raise TtasError(f"`{name}`{list(i)} is not finite: {a[i]!r}")


def rao_table_text(omega, heading_deg, rao, dofs: Sequence[str] = DOFS) -> str:
    """The RAO table's text from arrays.

    Parameters
    ----------
    omega:
        Angular frequencies [rad/s], 1-D, ascending, > 0 (``n_omega``).
    heading_deg:
        Wave headings [deg] (travelling towards), 1-D, ascending, within [0, 180] (``n_heading``).
    rao:
        Complex RAOs, shape ``(n_omega, n_heading, len(dofs))``, in the convention above.
    dofs:
        The degrees of freedom of the last axis (names of :data:`DOFS`).
    """
    w = _float_array(omega, "omega")
    h = _float_array(heading_deg, "heading_deg")
    try:
        r = np.asarray(rao, dtype=np.complex128)
    except (TypeError, ValueError) as e:
        raise TtasError(f"`rao` must be an array of complex numbers: {e}") from None
    if w.ndim != 1 or h.ndim != 1 or w.size == 0 or h.size == 0:
        raise TtasError(f"`omega` and `heading_deg` must be non-empty 1-D arrays, got shapes {w.shape}, {h.shape}")
    dofs = tuple(dofs)
    unknown = [d for d in dofs if d not in DOFS]
    if unknown or len(set(dofs)) != len(dofs):
        raise TtasError(f"`dofs` must be distinct names of {DOFS}, got {dofs}")
    if r.shape != (w.size, h.size, len(dofs)):
        raise TtasError(f"`rao` has shape {r.shape}, expected (n_omega, n_heading, n_dof) = {(w.size, h.size, len(dofs))}")
    _finite(w, "omega")
    _finite(h, "heading_deg")
    _finite(r.real, "rao (real part)")
    _finite(r.imag, "rao (imaginary part)")
    lines = ["omega_rad_s,heading_deg,dof,amplitude,amplitude_unit,phase_rad"]
    # Element by element through the C library's hypot and atan2 (numpy's vectorised loops
    # may round differently from one build to the next): lag convention H = |H| e^{−iε},
    # ε = −arg H (0 for a zero RAO).
    for i, wi in enumerate(w.tolist()):
        for j, hj in enumerate(h.tolist()):
            for k, d in enumerate(dofs):
                x = complex(r[i, j, k])
                amp = abs(x)
                lag = -math.atan2(x.imag, x.real) if amp > 0 else 0.0
                unit = "m/m" if d in ("surge", "sway", "heave") else "rad/m"
                lines.append(f"{wi!r},{hj!r},{d},{amp!r},{unit},{lag!r}")
    return "\n".join(lines) + "\n"


def motion_record_text(t, angle, position) -> str:
    """A recorded ship motion's text from arrays: times ``t`` [s] (1-D, increasing), the
    ship's angles ``angle`` [rad] and the origin's position ``position`` [m], each of shape
    ``(len(t), 3)`` (about / along x, y, z; the crate's frames, ``docs/conventions.md``)."""
    t = _float_array(t, "t")
    a = _float_array(angle, "angle")
    p = _float_array(position, "position")
    if t.ndim != 1 or a.shape != (t.size, 3) or p.shape != (t.size, 3):
        raise TtasError(f"`t` must be 1-D and `angle`, `position` of shape (len(t), 3); got {t.shape}, {a.shape}, {p.shape}")
    for x, name in ((t, "t"), (a, "angle"), (p, "position")):
        _finite(x, name)
    lines = ["t,angle_x,angle_y,angle_z,x,y,z"]
    for i, ti in enumerate(t.tolist()):
        row = [ti, *a[i].tolist(), *p[i].tolist()]
        lines.append(",".join(repr(float(v)) for v in row))
    return "\n".join(lines) + "\n"
