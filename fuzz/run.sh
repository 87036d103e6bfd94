#!/usr/bin/env bash
# Runs one cargo-fuzz (libFuzzer) target for a fixed time: `fuzz/run.sh TARGET SECONDS`;
# `fuzz/run.sh all SECONDS` builds every target in one cargo invocation (in parallel), then runs
# each in turn for SECONDS.
#
# Targets: rao_table, recorded_motion, numeric, scenario (see fuzz_targets/). Each asserts
# "finite value or typed error", so a finding is a crash (panic) or an assertion failure;
# the failing input lands in fuzz/artifacts/TARGET/ and the script exits non-zero.
#
# Needs: a Rust toolchain (stable is enough: RUSTC_BOOTSTRAP=1 unlocks the nightly flags
# cargo-fuzz passes, -Zsanitizer etc.), a C++ compiler for libFuzzer (built by libfuzzer-sys),
# network access to crates.io the first time (cargo-fuzz itself, pinned below, and the fuzz
# crate's dependencies). Inputs that take more than 10 s or more than 2 GB of memory count as
# failures (unbounded work, allocations sized by input).
set -euo pipefail

target=${1:?usage: fuzz/run.sh TARGET SECONDS}
seconds=${2:-20}
cargo_fuzz_version=0.13.1

cd "$(dirname "$0")"
if ! cargo fuzz --version 2>/dev/null | grep -q "$cargo_fuzz_version"; then
    cargo install cargo-fuzz --locked --version "$cargo_fuzz_version"
fi
export RUSTC_BOOTSTRAP=1
# -O: optimised build with debug assertions off, as the library ships; the assertions in the
# targets are plain `assert!`s and stay on.
run() {
    mkdir -p "corpus/$1"
    cargo fuzz run -O "$1" "corpus/$1" -- \
        -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 \
        -print_final_stats=1
}
if [ "$target" = all ]; then
    cargo fuzz build -O
    for t in $(cargo fuzz list); do run "$t"; done
else
    run "$target"
fi
