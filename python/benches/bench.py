"""The Python layer's cost over the engine's own (not part of the tests: timing depends on the
machine). Run after `pip install ./python` from the repository's root:

    python python/benches/bench.py

Prints, each the best of a few repetitions:

* ``simulate``: the 60 s run of ``cli/scenarios/condition1.toml`` through ``ttas.simulate``
  (engine + the xarray Dataset) over the extension's bare call (the engine and its columns);
* ``Plant.step``: 3000 steps commanded from Python over the engine's own 3000-sample run;
* the spectra: ``Spectrum.density`` on 10⁶ frequencies (ns per value).
"""

import time
from pathlib import Path

import numpy as np

import ttas
from ttas import _ttas

SCENARIO = str(Path(__file__).resolve().parents[2] / "cli" / "scenarios" / "condition1.toml")


def best(f, n=7):
    times = []
    for _ in range(n):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def main():
    engine = best(lambda: _ttas.simulate_columns("path", SCENARIO))
    full = best(lambda: ttas.simulate(SCENARIO))
    print(f"simulate (60 s): engine {engine * 1e3:.2f} ms, ttas.simulate {full * 1e3:.2f} ms, ratio {full / engine:.3f}")
    ds = ttas.simulate(SCENARIO)
    commands = np.stack([ds[f"C{j}"].values for j in (1, 2, 3)], axis=1).tolist()[:-1]

    def steps():
        plant = ttas.Plant(SCENARIO)
        for c in commands:
            plant.step(c)

    stepped = best(steps)
    print(f"Plant.step x{len(commands)}: {stepped * 1e3:.2f} ms, ratio to the engine's run {stepped / engine:.3f}")
    s = ttas.Spectrum.jonswap(2.0, 9.0)
    w = np.linspace(0.01, 5.0, 10**6)
    t = best(lambda: s.density(w))
    print(f"JONSWAP on 1e6 frequencies: {t * 1e3:.2f} ms ({t * 1e3:.0f} ns per value)")


if __name__ == "__main__":
    main()
