#!/usr/bin/env bash
# The release artifacts the CI scripts run: the `ttas` CLI, `build-fmus`, the FFI's C libraries
# and the FMU's shared library, and the two examples the scripts compare against
# (`ffi_reference`, `cosim_reference`). One command for all of them, over the whole workspace
# with examples selected: cargo then resolves the same features as the README's test command
# (`cargo test --release --workspace --all-targets`, whose dev-dependencies enable features of
# shared dependencies), so after that command nothing here is compiled again.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --workspace --lib --bins --example ffi_reference --example cosim_reference "$@"
