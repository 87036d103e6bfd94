"""Shared fixtures: the repository's folders and the built `ttas` CLI binary.

The CLI is the one `cargo build -p ttas-cli` made: ``TTAS_CLI`` names it, else the first of
``$CARGO_TARGET_DIR`` (or ``target/``) ``release/ttas``, ``debug/ttas`` that exists.
"""

import os
import shutil
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SCENARIOS = REPO / "cli" / "scenarios"


def _cli():
    named = os.environ.get("TTAS_CLI")
    if named:
        return Path(named)
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    for profile in ("release", "debug"):
        exe = target / profile / "ttas"
        if exe.is_file():
            return exe
    found = shutil.which("ttas")
    return Path(found) if found else None


@pytest.fixture(scope="session")
def cli():
    exe = _cli()
    if exe is None or not exe.is_file():
        pytest.fail("the ttas CLI binary is not built (cargo build -p ttas-cli, or set TTAS_CLI)")
    return exe


@pytest.fixture(scope="session")
def scenarios():
    return sorted(SCENARIOS.glob("*.toml"))
