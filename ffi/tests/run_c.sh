#!/usr/bin/env bash
# The C ABI driven by real C and C++ clients: builds libttas_ffi, compiles the C99 and C++17
# programs of ffi/tests/c against the committed header with strict flags, runs 60 s of
# Condition 1 in closed loop through the handles, and checks their output equals the same loop
# run with the crate itself (`--example ffi_reference`, `ttas::simulation::simulate`) byte for
# byte; then runs both under valgrind (no error, no leak).
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
out="$root/target/ffi-c"
mkdir -p "$out"
bash .ci/build_release.sh
lib="$root/target/release"
inc="$root/ffi/include"
gcc -std=c99 -Wall -Wextra -Werror -pedantic -I"$inc" ffi/tests/c/closed_loop.c \
    -L"$lib" -lttas_ffi -Wl,-rpath,"$lib" -o "$out/closed_loop_c"
g++ -std=c++17 -Wall -Wextra -Werror -pedantic -I"$inc" ffi/tests/c/closed_loop.cpp \
    -L"$lib" -lttas_ffi -Wl,-rpath,"$lib" -o "$out/closed_loop_cpp"
"$lib/examples/ffi_reference" > "$out/rust.txt"
"$out/closed_loop_c" > "$out/c.txt"
"$out/closed_loop_cpp" > "$out/cpp.txt"
lines=$(grep -vc '^#' "$out/rust.txt")
[ "$lines" -eq 6000 ] || { echo "expected 6000 steps from the Rust loop, got $lines"; exit 1; }
cmp "$out/rust.txt" "$out/c.txt"
cmp "$out/rust.txt" "$out/cpp.txt"
echo "C99 and C++17 closed loops equal the crate's simulate bit for bit ($lines steps)"
if ! command -v valgrind > /dev/null; then
    apt-get update -q && apt-get install -y -q valgrind
fi
if command -v valgrind > /dev/null; then
    for p in closed_loop_c closed_loop_cpp; do
        valgrind -q --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect,possible \
            "$out/$p" > "$out/$p.valgrind.txt"
        cmp "$out/rust.txt" "$out/$p.valgrind.txt"
    done
    echo "valgrind: no error, no leak"
else
    echo "valgrind not installed"; exit 1
fi
