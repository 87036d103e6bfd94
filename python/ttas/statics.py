"""The statics of the taglines over arrays of states (the paper's Eq. 31–40).

For each state — jib head D, payload P and the three tagline exits Q₁..₃, inertial [m] — the
hoist tensions ``F_R`` for which every tagline tension lies within ``[t_min, t_max]`` and the
hoist above ``hoist_min`` (the feasible interval), and the allocation of the tensions that
produce a wanted resultant ``f_des`` across the rope (zeros: hold the payload statically) with
the widest margin, or around a preferred mean tension. The crate's ``StaticsProblem`` and
``allocate``, one state after the other with the GIL released.
"""

from __future__ import annotations

from typing import Optional

import numpy as np

from . import _ttas
from ._ttas import TtasError
from .sea import _float_array

__all__ = ["solve"]


def _points(x, name: str, n: Optional[int], tail) -> np.ndarray:
    a = _float_array(x, name)
    if a.shape == tail:
        a = a[None]
    if a.ndim != len(tail) + 1 or a.shape[1:] != tail or (n is not None and a.shape[0] not in (1, n)):
        raise TtasError(f"`{name}` has shape {a.shape}, expected {tail} or (n, {', '.join(map(str, tail))})")
    bad = ~np.isfinite(a)
    if bad.any():
        raise TtasError(f"`{name}`{list(map(int, np.argwhere(bad)[0]))} is not finite")
    return a


def solve(
    jib_head,
    payload,
    exits,
    *,
    mass: float = 25.0,
    gravity: float = 9.8,
    t_min: float = 5.0,
    t_max: float = 150.0,
    hoist_min: float = 0.0,
    f_des=None,
    mean_tension: Optional[float] = None,
) -> dict:
    """The feasible hoist-tension interval and the allocation at each of ``n`` states.

    ``jib_head``, ``payload``: ``(3,)`` or ``(n, 3)``; ``exits``: ``(3, 3)`` or ``(n, 3, 3)``
    (row ``l``: tagline ``l + 1``); ``f_des``: ``(3,)`` or ``(n, 3)`` [N] (default zeros). A
    single state is broadcast against the others. The defaults are the paper's (25 kg, 9.8
    m/s², [5, 150] N). Returns a dict of arrays over the states: ``feasible`` (bool),
    ``hoist_lo``, ``hoist_hi`` [N] (NaN where ``feasible`` is False: no interval),
    ``tensions`` ``(n, 3)`` [N], ``hoist`` [N], ``lambda`` (the share of ``f_des`` produced, in
    [0, 1]), ``saturated`` (bool), ``margin`` [N] (the smallest slack of the seven bounds).

    Raises :class:`ttas.TtasError` naming the argument, the state or the parameter refused.
    """
    d = _points(jib_head, "jib_head", None, (3,))
    p = _points(payload, "payload", None, (3,))
    q = _points(exits, "exits", None, (3, 3))
    f = _points(np.zeros(3) if f_des is None else f_des, "f_des", None, (3,))
    try:
        n = np.broadcast_shapes((d.shape[0],), (p.shape[0],), (q.shape[0],), (f.shape[0],))[0]
    except ValueError:
        raise TtasError(
            f"the numbers of states differ: jib_head {d.shape[0]}, payload {p.shape[0]}, "
            f"exits {q.shape[0]}, f_des {f.shape[0]}"
        ) from None
    c = lambda a, tail: np.require(np.broadcast_to(a, (n,) + tail), dtype=np.float64, requirements="C")
    out = _ttas.statics_solve(
        c(d, (3,)), c(p, (3,)), c(q, (3, 3)), c(f, (3,)),
        float(mass), float(gravity), float(t_min), float(t_max), float(hoist_min),
        None if mean_tension is None else float(mean_tension),
    )
    out["feasible"] = np.array(out["feasible"], dtype=bool)
    out["saturated"] = np.array(out["saturated"], dtype=bool)
    return out
