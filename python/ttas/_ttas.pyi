"""Type stubs of the extension module ``ttas._ttas`` (the Rust side of the package; use the
``ttas`` package's functions and classes, which wrap these)."""

from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

__version__: str

class TtasError(ValueError):
    """A value the ttas library refused (the message names the field or key and the value)."""

class SpecError(TtasError):
    """A plant description the library refused."""

    key: Optional[str]
    line: Optional[int]
    column: Optional[int]
    file: Optional[str]

class SimulationError(TtasError):
    """The engine refused a state or a setting, or its integrator failed."""

def output_columns() -> List[Tuple[str, str, str]]:
    """``(name, unit, long_name)`` of the output columns, time first."""

def pose_columns() -> List[Tuple[str, str, str]]:
    """``(name, unit, long_name)`` of a rigid payload's attitude columns."""

def pay_out_columns() -> List[Tuple[str, str, str]]:
    """``(name, unit, long_name)`` of elastic taglines' paid-out lengths."""

class OperabilitySweep:
    """The operability sweep of ``ttas operability`` (the crate's ``operability::Sweep``)."""

    def __init__(
        self, hs: Sequence[float], tp: Sequence[float], heading_deg: Sequence[float],
        hoist: Sequence[float], *, seeds: int = 1, base_seed: int = 1146, gamma: float = 3.3,
        components: int = 100, sea: str = "tabulated", duration: float = 60.0,
        measure_from: float = 10.0, max_swing_deg: float = 2.0, max_extent: Optional[float] = None,
        rao: Optional[str] = None,
    ) -> None: ...
    def __len__(self) -> int: ...
    def cases(self) -> List[Tuple[int, float, float, float, float, int, int, str]]: ...
    def run(self, index: int) -> Dict[str, Any]: ...
    def limits(
        self, operable: Sequence[bool]
    ) -> Tuple[
        List[Tuple[int, int, int, int, Optional[float], bool]],
        List[Tuple[int, int, int, Optional[float], bool, int]],
    ]: ...

def simulate_columns(
    kind: str,
    text: str,
    base: Optional[str] = None,
    duration: Optional[float] = None,
    files: Optional[List[Tuple[str, str]]] = None,
) -> Tuple[Dict[str, npt.NDArray[np.float64]], Dict[str, Any]]:
    """One run: the output columns and the run's attributes."""

class PlantSnapshot:
    """A saved run state of a plant (and its law's memory)."""

    @property
    def t(self) -> float: ...

class Plant:
    """The engine's plant of a description."""

    def __init__(
        self,
        kind: str,
        text: str,
        base: Optional[str] = None,
        duration: Optional[float] = None,
        files: Optional[List[Tuple[str, str]]] = None,
    ) -> None: ...
    def command(self, tensions: Sequence[float]) -> Dict[str, float]: ...
    def advance(self) -> Optional[Tuple[str, Optional[float]]]: ...
    def step(self, tensions: Sequence[float]) -> Dict[str, float]: ...
    def step_law(self) -> Dict[str, float]: ...
    def sample(self) -> Dict[str, float]: ...
    def measure(self) -> Optional[Dict[str, Any]]: ...
    def law_command(self) -> Optional[List[float]]: ...
    def reset(self) -> None: ...
    def snapshot(self) -> PlantSnapshot: ...
    def restore(self, snapshot: PlantSnapshot) -> None: ...
    def report(self) -> Dict[str, Any]: ...
    def state(self) -> List[float]: ...
    @property
    def model(self) -> str: ...
    @property
    def t(self) -> float: ...
    @property
    def steps(self) -> int: ...
    @property
    def sample_period(self) -> float: ...
    @property
    def duration(self) -> float: ...
    @property
    def bounds(self) -> Tuple[List[float], List[float]]: ...
    @property
    def stopped(self) -> Optional[Tuple[str, Optional[float]]]: ...

class Spectrum:
    """A wave spectrum of the crate."""

    @staticmethod
    def pierson_moskowitz(hs: float, tp: float) -> "Spectrum": ...
    @staticmethod
    def jonswap(
        hs: float, tp: float, gamma: float = 3.3, sigma_a: float = 0.07, sigma_b: float = 0.09,
        normalisation: str = "exact",
    ) -> "Spectrum": ...
    @staticmethod
    def tma(
        hs: float, tp: float, depth: float, gamma: float = 3.3, depth_function: str = "exact",
        normalisation: str = "exact", g: Optional[float] = None,
    ) -> "Spectrum": ...
    @staticmethod
    def ochi_hubble(
        hs1: float, wp1: float, lambda1: float, hs2: float, wp2: float, lambda2: float
    ) -> "Spectrum": ...
    @staticmethod
    def torsethaugen(hs: float, tp: float, normalisation: str = "exact", g: Optional[float] = None) -> "Spectrum": ...
    @property
    def kind(self) -> str: ...
    def density(self, x: npt.NDArray[np.float64], hz: bool = False) -> npt.NDArray[np.float64]: ...
    def moments(self) -> Tuple[float, float, float, float, float]: ...
    def peak_frequency(self) -> float: ...
    def sea(
        self, n: int, omega_min: float, omega_max: float, seed: int, heading: float = 0.0,
        method: str = "equal_delta_omega", jitter: bool = False, rayleigh: bool = False,
        depth: float = ...,
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...

def sea_elevation(
    omega: npt.NDArray[np.float64], amplitude: npt.NDArray[np.float64], phase: npt.NDArray[np.float64],
    wavenumber: npt.NDArray[np.float64], heading: float, t: npt.NDArray[np.float64],
) -> npt.NDArray[np.float64]: ...

def statics_solve(
    jib_head: npt.NDArray[np.float64], payload: npt.NDArray[np.float64], exits: npt.NDArray[np.float64],
    f_des: npt.NDArray[np.float64], mass: float, gravity: float, t_min: float, t_max: float,
    hoist_min: float, mean_tension: Optional[float] = None,
) -> Dict[str, Any]: ...
