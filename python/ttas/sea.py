"""Wave spectra over numpy arrays, and seeded irregular seas as arrays.

Every spectrum of the crate (``ttas::waves``): Pierson–Moskowitz, JONSWAP, TMA, Ochi–Hubble,
Torsethaugen. ``density(omega)`` is ``S(ω)`` [m²·s/rad] at angular frequencies [rad/s];
``density_hz(f)`` is ``S_f(f) = 2π S(2πf)`` [m²/Hz] at frequencies [Hz]. Both take any
array-like of any shape (converted to float64) and return an array of that shape, each value
the crate's own. A NaN frequency, a value that is not a number, or a parameter out of range is
refused with :class:`ttas.TtasError` (a ``ValueError``) naming it.
"""

from __future__ import annotations

from typing import NamedTuple, Optional

import numpy as np

from . import _ttas
from ._ttas import TtasError

__all__ = ["Spectrum", "Sea"]


def _float_array(x, name: str) -> np.ndarray:
    """``x`` as a C-contiguous float64 array: real numbers only (integers, floats), never a
    complex value cut to its real part or a boolean taken for a number."""
    a = np.asarray(x) if not isinstance(x, np.ndarray) else x
    if a.dtype.kind not in "iuf":
        if a.dtype.kind != "O":
            raise TtasError(f"`{name}` must be an array of real numbers, got dtype {a.dtype}")
        try:
            a = a.astype(np.float64)
        except (TypeError, ValueError) as e:
            raise TtasError(f"`{name}` must be an array of real numbers: {e}") from None
    return np.require(a, dtype=np.float64, requirements="C")


class Sea(NamedTuple):
    """A seeded long-crested irregular sea: its harmonic components (1-D arrays)."""

    omega: np.ndarray
    """Angular frequency of each component [rad/s]."""
    amplitude: np.ndarray
    """Amplitude [m]."""
    phase: np.ndarray
    """Phase [rad]."""
    wavenumber: np.ndarray
    """Wavenumber [rad/m]."""
    heading: float
    """Heading the waves travel towards [rad] (from +X towards +Y)."""

    def elevation(self, t) -> np.ndarray:
        """The surface elevation at the origin at times ``t`` [s] (1-D), the crate's ``Sea::elevation``."""
        t = _float_array(t, "t").ravel()
        return _ttas.sea_elevation(
            self.omega, self.amplitude, self.phase, self.wavenumber, float(self.heading), t
        )


class Spectrum:
    """A wave spectrum of the crate; build one with a class method::

        s = ttas.Spectrum.jonswap(hs=2.0, tp=9.0, gamma=3.3)
        S = s.density(np.linspace(0.1, 3.0, 1000))   # m²·s/rad
    """

    __slots__ = ("_s",)

    def __init__(self, inner) -> None:
        self._s = inner

    @classmethod
    def pierson_moskowitz(cls, hs: float, tp: float) -> "Spectrum":
        """Pierson–Moskowitz (DNV two-parameter form): ``hs`` [m], ``tp`` [s]."""
        return cls(_ttas.Spectrum.pierson_moskowitz(float(hs), float(tp)))

    @classmethod
    def jonswap(
        cls,
        hs: float,
        tp: float,
        gamma: float = 3.3,
        sigma_a: float = 0.07,
        sigma_b: float = 0.09,
        normalisation: str = "exact",
    ) -> "Spectrum":
        """JONSWAP: ``gamma`` ∈ [1, 20], widths ``sigma_a``/``sigma_b``; ``normalisation``
        ``"exact"`` (m0 = Hs²/16 by quadrature) or ``"dnv"`` (1 − 0.287 ln γ)."""
        return cls(
            _ttas.Spectrum.jonswap(
                float(hs), float(tp), float(gamma), float(sigma_a), float(sigma_b), normalisation
            )
        )

    @classmethod
    def tma(
        cls,
        hs: float,
        tp: float,
        depth: float,
        gamma: float = 3.3,
        depth_function: str = "exact",
        normalisation: str = "exact",
        g: Optional[float] = None,
    ) -> "Spectrum":
        """TMA: JONSWAP times the depth function at ``depth`` [m] (``"exact"`` or
        ``"thompson_vincent"``); ``g`` [m/s²] (default 9.81)."""
        return cls(
            _ttas.Spectrum.tma(
                float(hs), float(tp), float(depth), float(gamma), depth_function, normalisation,
                None if g is None else float(g),
            )
        )

    @classmethod
    def ochi_hubble(
        cls, hs1: float, wp1: float, lambda1: float, hs2: float, wp2: float, lambda2: float
    ) -> "Spectrum":
        """Ochi–Hubble: two peaks, each ``hs`` [m], peak frequency ``wp`` [rad/s], shape ``lambda``."""
        return cls(
            _ttas.Spectrum.ochi_hubble(
                float(hs1), float(wp1), float(lambda1), float(hs2), float(wp2), float(lambda2)
            )
        )

    @classmethod
    def torsethaugen(
        cls, hs: float, tp: float, normalisation: str = "exact", g: Optional[float] = None
    ) -> "Spectrum":
        """Torsethaugen (DNV-RP-C205), double-peaked: ``hs`` [m], ``tp`` [s]."""
        return cls(
            _ttas.Spectrum.torsethaugen(float(hs), float(tp), normalisation, None if g is None else float(g))
        )

    @property
    def kind(self) -> str:
        """``"pierson_moskowitz"``, ``"jonswap"``, ``"tma"``, ``"ochi_hubble"`` or ``"torsethaugen"``."""
        return self._s.kind

    def density(self, omega) -> np.ndarray:
        """``S(ω)`` [m²·s/rad] at each angular frequency of ``omega`` [rad/s] (0 for ω ≤ 0)."""
        a = _float_array(omega, "omega")
        return self._s.density(a.ravel(), False).reshape(a.shape)

    def density_hz(self, f) -> np.ndarray:
        """``S_f(f) = 2π S(2πf)`` [m²/Hz] at each frequency of ``f`` [Hz]."""
        a = _float_array(f, "f")
        return self._s.density(a.ravel(), True).reshape(a.shape)

    def moments(self) -> dict:
        """``m0`` [m²], ``hs`` [m], ``tm01``, ``tz``, ``te`` [s] (the crate's spectral moments)."""
        m0, hs, tm01, tz, te = self._s.moments()
        return {"m0": m0, "hs": hs, "tm01": tm01, "tz": tz, "te": te}

    def peak_frequency(self) -> float:
        """The peak's angular frequency [rad/s]."""
        return self._s.peak_frequency()

    def sea(
        self,
        n: int,
        omega_min: float,
        omega_max: float,
        seed: int,
        *,
        heading: float = 0.0,
        method: str = "equal_delta_omega",
        jitter: bool = False,
        rayleigh: bool = False,
        depth: float = float("inf"),
    ) -> Sea:
        """A seeded long-crested irregular sea of ``n`` components on ``[omega_min, omega_max]``
        rad/s (the crate's ``discretise``: the same seed gives the same sea on every machine)."""
        if not isinstance(seed, (int, np.integer)) or seed < 0:
            raise TtasError(f"parameter `seed` must be an integer >= 0, got {seed!r}")
        if not isinstance(n, (int, np.integer)) or n < 0:
            raise TtasError(f"parameter `n` must be an integer >= 0, got {n!r}")
        w, a, p, k = self._s.sea(
            int(n), float(omega_min), float(omega_max), int(seed), float(heading), method,
            bool(jitter), bool(rayleigh), float(depth),
        )
        return Sea(w, a, p, k, float(heading))

    def __repr__(self) -> str:
        return repr(self._s)
