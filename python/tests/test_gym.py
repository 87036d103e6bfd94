"""The Gymnasium environment (skipped without gymnasium): the API checker passes, a seeded
reset repeats an episode exactly, the description's own law earns more than no control, and
the package imports without gymnasium."""

import subprocess
import sys

import numpy as np
import pytest

import ttas

SPEC = {
    "simulation": {"duration": 2.0},
    "hoist": {"kind": "constant", "length": 1.2},
    "ship": {"kind": "spectrum", "components": 40},
    "controller": {"kind": "tracking"},
}


def test_the_package_works_without_gymnasium(tmp_path):
    # Run from a neutral folder: `python -c` puts the working directory first on the path,
    # and the source tree's `ttas/` (without the built extension) must not shadow the package.
    code = "import sys; sys.modules['gymnasium'] = None; import ttas; ttas.simulate({'simulation': {'duration': 0.1}, 'hoist': {'kind': 'constant', 'length': 1.2}, 'ship': {'kind': 'still'}, 'controller': {'kind': 'none'}})"
    subprocess.run([sys.executable, "-c", code], check=True, cwd=tmp_path)


def test_environment_api_and_seeded_episodes():
    pytest.importorskip("gymnasium")
    from gymnasium.utils.env_checker import check_env

    from ttas.gym import TtasEnv

    env = TtasEnv(SPEC)
    check_env(env, skip_render_check=True)

    def episode(seed, policy):
        obs, _ = env.reset(seed=seed)
        total, frames = 0.0, [obs]
        done = False
        while not done:
            obs, r, term, trunc, info = env.step(policy(env))
            total += r
            frames.append(obs)
            done = term or trunc
        return total, np.array(frames)

    law = lambda e: np.array(e._plant.law_command() or e.action_space.low)
    a, fa = episode(7, law)
    b, fb = episode(7, law)
    assert a == b and np.array_equal(fa, fb)
    c, _ = episode(8, law)
    assert c != a
    idle, _ = episode(7, lambda e: e.action_space.low)
    assert a > idle
