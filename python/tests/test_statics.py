"""The statics over arrays of states: the allocation produces the wanted resultant across the
rope (the taglines' pull less its component along the rope, 1e-9 N: a few ulps of tensions of
tens of newtons through a 3×3 solve), the tensions within their bounds, the interval ordered, the vectorised call equals the one-state calls bit for bit, and no input
array crashes or gives a NaN silently (hypothesis)."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from hypothesis.extra import numpy as hnp

import ttas

D = np.array([0.0, 0.0, 1.2])
EXITS = np.array([[0.6, 0.0, 0.4], [-0.3, 0.52, 0.4], [-0.3, -0.52, 0.4]])


def states(n, seed=1):
    rng = np.random.default_rng(seed)
    p = np.zeros((n, 3))
    p[:, :2] = rng.uniform(-0.15, 0.15, (n, 2))
    return p


def unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


@pytest.mark.parametrize("f_des", [np.zeros(3), np.array([8.0, -3.0, 0.0])])
def test_allocation_produces_the_wanted_resultant_within_the_bounds(f_des):
    p = states(200)
    r = ttas.statics.solve(D, p, EXITS, f_des=f_des, mean_tension=30.0)
    assert r["feasible"].all() and not r["saturated"].any()
    h = unit(D - p)
    pull = np.einsum("nl,nlk->nk", r["tensions"], unit(EXITS[None] - p[:, None, :]))
    perp = pull - h * np.sum(pull * h, axis=1, keepdims=True)
    want = f_des - h * (h @ f_des)[:, None]  # the wanted force across the rope
    assert np.abs(perp - want).max() < 1e-9
    assert np.all(r["hoist_lo"] <= r["hoist_hi"])
    assert np.all((r["tensions"] >= 5.0 - 1e-9) & (r["tensions"] <= 150.0 + 1e-9))


def test_vectorised_equals_one_state_at_a_time():
    p = states(20, seed=3)
    r = ttas.statics.solve(D, p, EXITS, mean_tension=30.0)
    for i in range(len(p)):
        one = ttas.statics.solve(D, p[i], EXITS, mean_tension=30.0)
        for k in ("hoist_lo", "hoist_hi", "hoist", "lambda", "margin"):
            assert one[k][0] == r[k][i], k
        assert np.array_equal(one["tensions"][0], r["tensions"][i])


def test_an_infeasible_state_says_so():
    # A payload far outside the exits: the taglines cannot hold it within [5, 150] N.
    r = ttas.statics.solve(D, [3.0, 0.0, 0.0], EXITS, t_max=6.0)
    assert not r["feasible"][0]
    assert np.isnan(r["hoist_lo"][0]) and np.isnan(r["hoist_hi"][0])
    assert np.all(np.isfinite(r["tensions"]))


def test_refusals_name_the_argument():
    with pytest.raises(ttas.TtasError, match="exits"):
        ttas.statics.solve(D, states(2), EXITS[:2])
    with pytest.raises(ttas.TtasError, match="mass"):
        ttas.statics.solve(D, states(2), EXITS, mass=-1.0)
    with pytest.raises(ttas.TtasError, match="differ"):
        ttas.statics.solve(np.zeros((3, 3)) + D, states(2), EXITS)
    with pytest.raises(ttas.TtasError, match=r"state \[0\]"):
        ttas.statics.solve(D, D, EXITS)  # the payload at the jib head: no hoist direction


@settings(max_examples=100, deadline=None)
@given(
    hnp.arrays(np.float64, hnp.array_shapes(min_dims=1, max_dims=3, max_side=4),
               elements=st.floats(allow_nan=True, allow_infinity=True, width=64)),
)
def test_no_payload_array_crashes_or_gives_a_silent_nan(p):
    try:
        r = ttas.statics.solve(D, p, EXITS)
    except ValueError:
        return
    for k in ("tensions", "hoist", "lambda", "margin"):
        assert np.all(np.isfinite(r[k])), k
    assert np.array_equal(np.isnan(r["hoist_lo"]), ~r["feasible"])
