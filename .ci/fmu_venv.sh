#!/usr/bin/env bash
# The FMU test's Python tools, pinned, in a venv under target/ (made once, reused while the
# versions match): fmpy (validate_fmu, simulate_fmu) and libcosimpy (DNV's libcosim).
# `.ci/run` starts it in the background at the beginning; `.ci/fmu_test.sh` calls it again
# (a no-op when the venv is there).
set -euo pipefail
cd "$(dirname "$0")/.."
FMPY_VERSION=0.3.32
LIBCOSIMPY_VERSION=0.0.6
venv=target/fmu-venv
if ! "$venv/bin/python" -c "import fmpy, libcosimpy, sys; from importlib.metadata import version as v; \
sys.exit(not (v('fmpy') == '$FMPY_VERSION' and v('libcosimpy') == '$LIBCOSIMPY_VERSION'))" 2> /dev/null; then
    rm -rf "$venv"
    mkdir -p target
    python3 -m venv "$venv"
    "$venv/bin/pip" install -q --disable-pip-version-check "fmpy==$FMPY_VERSION" "libcosimpy==$LIBCOSIMPY_VERSION"
fi
