"""ttas: the triple-tagline anti-swing system of marine cranes (Sun et al. 2022) from Python.

The plant description is the scenario file's (``docs/scenarios.md``): a path to a TOML (or
``.json``) file, the TOML text itself, or a dict of its tables. One engine runs it, the Rust
crate's, whose numbers these functions return unchanged (bit for bit):

* :func:`simulate` runs a description and returns an :class:`xarray.Dataset`;
* :class:`Plant` steps it one controller sample at a time for a controller written in Python;
* :func:`operability` runs the operability sweep of ``ttas operability`` and returns its
  outcomes and verdicts;
* :class:`Spectrum` evaluates the crate's wave spectra over numpy arrays and draws seeded seas.

Every refusal is a :class:`TtasError` (a :class:`ValueError`) whose message names the key or
field and the value.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any, Mapping, Optional, Tuple, Union

from . import _ttas
from ._ttas import SimulationError, SpecError, TtasError, PlantSnapshot
from .sea import Sea, Spectrum
from . import capytaine, statics
from .sweep import sweep
from .operability import operability
from .vessel import DOFS, motion_record_text, rao_table_text

__all__ = [
    "simulate",
    "Plant",
    "PlantSnapshot",
    "Spectrum",
    "Sea",
    "rao_table_text",
    "motion_record_text",
    "DOFS",
    "statics",
    "capytaine",
    "sweep",
    "operability",
    "TtasError",
    "SpecError",
    "SimulationError",
    "OUTPUTS",
    "POSE_OUTPUTS",
    "PAY_OUT_OUTPUTS",
    "__version__",
]

__version__: str = _ttas.__version__

#: ``(name, unit, long_name)`` of each output column, time first (the CLI's trajectory header).
OUTPUTS: Tuple[Tuple[str, str, str], ...] = tuple(_ttas.output_columns())

#: ``(name, unit, long_name)`` of a rigid payload's attitude columns, after :data:`OUTPUTS`
#: (the CLI's rigid trajectory header): the unwrapped yaw and its rate, roll, pitch, the
#: quaternion (body to inertial) and the body angular velocity.
POSE_OUTPUTS: Tuple[Tuple[str, str, str], ...] = tuple(_ttas.pose_columns())

#: ``(name, unit, long_name)`` of elastic taglines' paid-out (unstretched) lengths, after every
#: other column (a description with ``[taglines]``, as the CLI's trajectory header).
PAY_OUT_OUTPUTS: Tuple[Tuple[str, str, str], ...] = tuple(_ttas.pay_out_columns())

Spec = Union[str, "os.PathLike[str]", Mapping[str, Any]]


def _source(spec: Spec) -> Tuple[str, str]:
    """``(kind, text)`` of a description: ``"path"``, ``"toml"`` or ``"json"``."""
    if isinstance(spec, Mapping):
        try:
            return "json", json.dumps(spec, allow_nan=False)
        except (TypeError, ValueError) as e:
            raise SpecError(f"the spec dict is not plain data (tables of numbers, strings, booleans): {e}") from None
    if isinstance(spec, os.PathLike):
        return "path", os.fspath(spec)
    if isinstance(spec, str):
        # A text has a table header or a newline; a path has neither.
        if "\n" in spec or spec.lstrip().startswith("["):
            return "toml", spec
        return "path", spec
    raise SpecError(
        f"spec must be a path, a TOML text or a dict of the scenario's tables, got {type(spec).__name__}"
    )


def _files(files: Optional[Mapping[str, str]]):
    if files is None:
        return None
    if not isinstance(files, Mapping) or not all(
        isinstance(k, str) and isinstance(v, str) for k, v in files.items()
    ):
        raise SpecError("files must be a dict of file name -> text")
    return list(files.items())


def _base(base_dir: Optional[Union[str, "os.PathLike[str]"]]) -> Optional[str]:
    return None if base_dir is None else os.fspath(base_dir)


def simulate(
    spec: Spec,
    *,
    duration: Optional[float] = None,
    base_dir: Optional[Union[str, "os.PathLike[str]"]] = None,
    files: Optional[Mapping[str, str]] = None,
):
    """Run a plant description and return its trajectory as an :class:`xarray.Dataset`.

    Parameters
    ----------
    spec:
        A scenario file's path (TOML, or JSON when it ends in ``.json``), its TOML text, or a
        dict with the scenario's tables (``{"simulation": {"duration": 10.0}, "hoist": {...},
        "ship": {...}, "controller": {...}}``).
    duration:
        Replaces ``simulation.duration`` [s] (as the CLI's ``--duration``).
    base_dir:
        The folder relative paths in the description (an RAO table, a motion record) are taken
        from: the file's folder for a path, the current folder for a text or a dict.

    Returns
    -------
    xarray.Dataset
        A ``time`` coordinate [s] (the engine's sample times) and one variable per output
        column of ``ttas simulate`` (``theta``, ``psi``, …, ``C3`` — :data:`OUTPUTS` — and, for
        a rigid payload, its attitude, :data:`POSE_OUTPUTS`, and for elastic taglines their
        paid-out lengths, :data:`PAY_OUT_OUTPUTS`; ``units`` and ``long_name``
        attributes), the samples the CLI writes (every ``output.every``-th and the last).
        ``attrs``: ``title``, ``ship``, ``controller``, ``payload_model``, ``sample_period``,
        ``output_every``, ``report`` (a dict: stop, t_end, tallies, integrator counts) and
        ``events``: the CLI's event log (``<out>.events.csv``), a list of dicts ``t, event,
        line, value`` — tension saturation and winch speed limit starts and ends (``line`` 1–3;
        ``value`` the command [N] or the rate [m/s]) and the run's end (``finished``,
        ``slack_rope``, ``singular``; ``line`` ``None``). JSON text of both in
        ``attrs["events_json"]`` and ``attrs["report_json"]`` for NetCDF.

    Raises
    ------
    SpecError
        The description was refused (its text: ``line``/``column``; a value: ``key``).
    SimulationError
        The engine failed (an integrator failure).
    """
    import xarray as xr

    kind, text = _source(spec)
    columns, attrs = _ttas.simulate_columns(kind, text, _base(base_dir), duration, _files(files))
    return _dataset(xr, columns, attrs)


def _dataset(xr, columns, attrs):
    units = {name: (unit, long) for name, unit, long in OUTPUTS + POSE_OUTPUTS + PAY_OUT_OUTPUTS}
    t = columns.pop("t")
    data_vars = {
        name: (("time",), values, {"units": units[name][0], "long_name": units[name][1]})
        for name, values in columns.items()
    }
    coords = {"time": ("time", t, {"units": "s", "long_name": "time"})}
    ds = xr.Dataset(data_vars, coords=coords)
    ds.attrs.update({k: v for k, v in attrs.items() if v is not None})
    ds.attrs["events_json"] = json.dumps(attrs["events"])
    ds.attrs["report_json"] = json.dumps(attrs["report"])
    return ds


class Plant:
    """The closed-loop plant of a description, stepped one controller sample at a time.

    For a controller written in Python::

        plant = ttas.Plant("cli/scenarios/condition1.toml")
        while plant.t < plant.duration and plant.stopped is None:
            m = plant.measure()                    # what the law sees (a dict), None until estimated
            out = plant.step(my_law(m))            # three tensions [N] -> the sample reached (a dict)

    ``command(tensions)`` then ``advance()`` is ``step`` in two halves (``command`` returns
    the sample at the current instant with the tensions acting: the row ``simulate`` logs).
    ``snapshot()`` / ``restore(snap)`` save and put back the whole run state (integrator,
    sensors, estimator, latency ring, the description's law): a restored plant gives the same
    samples again, bit for bit.

    Either payload model runs: a rigid payload's samples carry its attitude too
    (:data:`POSE_OUTPUTS`, the yaw unwrapped from one returned sample to the next, as
    :func:`simulate`'s rows); :attr:`model` names the model, :meth:`state` gives the integrated
    state.
    """

    __slots__ = ("_p",)

    def __init__(
        self,
        spec: Spec,
        *,
        duration: Optional[float] = None,
        base_dir: Optional[Union[str, "os.PathLike[str]"]] = None,
        files: Optional[Mapping[str, str]] = None,
    ) -> None:
        """The plant of ``spec`` (``duration``, ``base_dir``, ``files`` as :func:`simulate`)."""
        kind, text = _source(spec)
        self._p = _ttas.Plant(kind, text, _base(base_dir), duration, _files(files))

    def command(self, tensions) -> dict:
        """Set the three tensions [N] for this sample (non-finite or negative act as 0).

        Returns the sample at the current instant with them acting (keys ``t`` and the
        :data:`OUTPUTS` names).
        """
        try:
            return self._p.command(tensions)
        except (TypeError, ValueError) as e:
            if isinstance(e, TtasError):
                raise
            # Not three numbers (refused before anything ran): a TtasError naming them.
            return self._p.command(_tensions(tensions))

    def advance(self) -> Optional[Tuple[str, Optional[float]]]:
        """Integrate to the next sample; ``None``, or ``(stop, t)`` when an ending event
        (``"slack_rope"``, ``"singular"``) stopped the plant."""
        return self._p.advance()

    def step(self, tensions) -> dict:
        """``command(tensions)`` then ``advance()``; returns the sample reached."""
        try:
            return self._p.step(tensions)
        except (TypeError, ValueError) as e:
            if isinstance(e, TtasError):
                raise  # the engine's refusal: the step ran
            # Not three numbers (refused before anything ran): a TtasError naming them.
            return self._p.step(_tensions(tensions))

    def step_law(self) -> dict:
        """One interval under the description's own controller; returns the sample reached."""
        return self._p.step_law()

    def sample(self) -> dict:
        """The sample at the current instant."""
        return self._p.sample()

    def measure(self) -> Optional[dict]:
        """What the law sees now: ``t``, ``swing`` (θ, ψ, θ̇, ψ̇), ``hoist`` (length, rate,
        acceleration), ``lengths``, ``rates``, ``tensions``, ``ship_angle``,
        ``ship_angle_rate``, ``ship_position``; ``None`` until the estimator's first estimate
        (with a sensor suite)."""
        return self._p.measure()

    def law_command(self) -> Optional[Tuple[float, float, float]]:
        """The description's controller's command for the current measurement (no step)."""
        c = self._p.law_command()
        return None if c is None else tuple(c)

    def reset(self) -> None:
        """Back to the initial state."""
        self._p.reset()

    def snapshot(self) -> PlantSnapshot:
        """The whole run state now (see :meth:`restore`)."""
        return self._p.snapshot()

    def restore(self, snapshot: PlantSnapshot) -> None:
        """Back to ``snapshot`` (taken from this plant or one of the same description)."""
        self._p.restore(snapshot)

    def state(self) -> Tuple[float, ...]:
        """The integrated state now: the payload's (``θ, ψ, θ̇, ψ̇`` for the point mass;
        position, velocity, quaternion ``w, x, y, z``, body angular velocity for the rigid
        body) then the three winch tensions [N]."""
        return tuple(self._p.state())

    @property
    def model(self) -> str:
        """The payload model: ``"point mass"`` or ``"rigid body"``."""
        return self._p.model

    def report(self) -> dict:
        """The run's report so far (as ``simulate``'s ``attrs["report"]``)."""
        return self._p.report()

    @property
    def t(self) -> float:
        """The time [s]."""
        return self._p.t

    @property
    def steps(self) -> int:
        """Controller samples advanced."""
        return self._p.steps

    @property
    def sample_period(self) -> float:
        """The controller period [s]."""
        return self._p.sample_period

    @property
    def duration(self) -> float:
        """The description's duration [s]."""
        return self._p.duration

    @property
    def bounds(self) -> Tuple[Tuple[float, float, float], Tuple[float, float, float]]:
        """``(t_min, t_max)``, each three tensions [N]."""
        lo, hi = self._p.bounds
        return tuple(lo), tuple(hi)

    @property
    def stopped(self) -> Optional[Tuple[str, Optional[float]]]:
        """``(stop, t)`` once an ending event stopped the plant, else ``None``."""
        return self._p.stopped


def _tensions(tensions) -> Tuple[float, float, float]:
    try:
        values = [float(x) for x in tensions]
    except (TypeError, ValueError) as e:
        raise TtasError(f"tensions must be three numbers [N], got {tensions!r}: {e}") from None
    if len(values) != 3:
        raise TtasError(f"tensions must be three numbers [N], got {len(values)}")
    return values[0], values[1], values[2]
