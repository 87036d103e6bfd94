#!/usr/bin/env bash
# The C ABI driven by real C and C++ clients: builds libttas_ffi, compiles the C99 and C++17
# programs of ffi/tests/c against the committed header with strict flags (the C one twice:
# against the shared library and statically against libttas_ffi.a, with the link line of
# docs/embedding.md), runs 60 s of Condition 1 in closed loop through the handles, and checks
# their output equals the same loop run with the crate itself (`--example ffi_reference`,
# `ttas::simulation::simulate`) byte for byte, and that the `command` after each step is the
# CLI's C1-C3 of the step's start (`ttas simulate ffi/tests/ffi_air_damping.toml`); runs the
# refusals program (out-of-range enumerations, the last error cleared) and the plant-state
# program (save at 17.3 s, restore, serialise into a fresh plant: bit for bit) and the plant
# description program (a non-paper crane from TOML text, equal to `ttas simulate` of the same
# file value for value: ffi/tests/c/spec.c, ffi/tests/spec_crane.toml) and the rigid payload
# program (a rigid spec's 29 columns, pose included, equal to `ttas simulate` of the same file:
# ffi/tests/c/rigid.c, ffi/tests/spec_rigid.toml); then runs them under
# valgrind (no error, no leak). Honours CARGO_TARGET_DIR.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
target="${CARGO_TARGET_DIR:-$root/target}"
out="$target/ffi-c"
mkdir -p "$out"
bash .ci/build_release.sh
lib="$target/release"
inc="$root/ffi/include"
gcc -std=c99 -Wall -Wextra -Werror -pedantic -I"$inc" ffi/tests/c/closed_loop.c \
    -L"$lib" -lttas_ffi -Wl,-rpath,"$lib" -o "$out/closed_loop_c"
# The static link line of docs/embedding.md: the archive, then the C library's maths.
gcc -std=c99 -Wall -Wextra -Werror -pedantic -I"$inc" ffi/tests/c/closed_loop.c \
    "$lib/libttas_ffi.a" -lm -o "$out/closed_loop_static"
g++ -std=c++17 -Wall -Wextra -Werror -pedantic -I"$inc" ffi/tests/c/closed_loop.cpp \
    -L"$lib" -lttas_ffi -Wl,-rpath,"$lib" -o "$out/closed_loop_cpp"
gcc -std=c99 -Wall -Wextra -Werror -pedantic -I"$inc" ffi/tests/c/errors.c \
    -L"$lib" -lttas_ffi -Wl,-rpath,"$lib" -o "$out/errors_c"
gcc -std=c99 -Wall -Wextra -Werror -pedantic -I"$inc" ffi/tests/c/state.c \
    -L"$lib" -lttas_ffi -Wl,-rpath,"$lib" -o "$out/state_c"
gcc -std=c99 -Wall -Wextra -Werror -pedantic -I"$inc" ffi/tests/c/spec.c \
    -L"$lib" -lttas_ffi -Wl,-rpath,"$lib" -lm -o "$out/spec_c"
gcc -std=c99 -Wall -Wextra -Werror -pedantic -I"$inc" ffi/tests/c/rigid.c \
    -L"$lib" -lttas_ffi -Wl,-rpath,"$lib" -lm -o "$out/rigid_c"
if ldd "$out/closed_loop_static" | grep -q libttas_ffi; then
    echo "closed_loop_static links libttas_ffi.so"; exit 1
fi
"$lib/examples/ffi_reference" > "$out/rust.txt"
"$out/closed_loop_c" "$out/commands.txt" > "$out/c.txt"
"$out/closed_loop_static" > "$out/static.txt"
"$out/closed_loop_cpp" > "$out/cpp.txt"
lines=$(grep -vc '^#' "$out/rust.txt")
[ "$lines" -eq 6000 ] || { echo "expected 6000 steps from the Rust loop, got $lines"; exit 1; }
cmp "$out/rust.txt" "$out/c.txt"
cmp "$out/rust.txt" "$out/static.txt"
cmp "$out/rust.txt" "$out/cpp.txt"
echo "C99 (shared and static) and C++17 closed loops equal the crate's simulate bit for bit ($lines steps, and the swing measures)"
# `command` after the step to t_k+1 is C1-C3 of the CLI's row t_k (both parsed as doubles:
# %.17g and the CLI's shortest round-trip decimals are exact).
"$lib/ttas" simulate ffi/tests/ffi_air_damping.toml --out "$out/cli.csv" > /dev/null
awk 'NR == FNR { if (FNR > 1) { split($0, f, ","); c1[FNR - 2] = f[16]; c2[FNR - 2] = f[17]; c3[FNR - 2] = f[18]; n = FNR - 1 } next }
     { k = FNR - 1; if ($2 + 0 != c1[k] + 0 || $3 + 0 != c2[k] + 0 || $4 + 0 != c3[k] + 0) { print "row " k ": C " $0 " vs CLI " c1[k] "," c2[k] "," c3[k]; bad = 1; exit } m++ }
     END { if (bad || m != 3000 || n != 3001) { print "commands vs CLI C1-C3: " m " rows of " n; exit 1 } }' \
    FS=, "$out/cli.csv" FS=' ' "$out/commands.txt"
echo "the C loop's command after each step equals the CLI's C1-C3 of the step's start (3000 steps)"
"$out/errors_c" > "$out/errors.txt" || { cat "$out/errors.txt"; exit 1; }
echo "refusals: $(grep -c '^ok' "$out/errors.txt") checks (out-of-range enumerations, a key path named, keys left out, the last error cleared)"
"$out/state_c" > "$out/state.txt" || { cat "$out/state.txt"; exit 1; }
echo "plant states: $(grep -c '^ok' "$out/state.txt") checks (saved at 17.3 s, restored, serialised into a fresh plant: 60 s bit for bit; refusals)"
# The plant description's text: ffi/tests/c/spec.c builds a non-paper crane, its hoist, ship,
# winches and law from ffi/tests/spec_crane.toml and prints every sample's 18 columns with %.17g;
# `ttas simulate` runs the same file. Each value of each row is parsed as a double on both
# sides (%.17g and the CLI's shortest round-trip decimals both name the exact double) and must
# be equal: the same doubles, the CLI's rows 0..n-1 (its last row, t = duration, has no step
# after it in the C loop). At t = 0 the CLI's row holds F_R and T1-T3 with the winches started
# at the first command; the C plant's output before its first step has them unset (zeros):
# those four values of row 0 are not compared (row 1 on, after the first step, they are). The
# time column: the C plant's t_k is the double k·0.02 exactly; the CLI writes the grid time's
# short decimal (0.7 for 35·0.02 = 0.7000000000000001), which must be within 1e-12 s of it.
"$lib/ttas" simulate ffi/tests/spec_crane.toml --out "$out/spec_cli.csv" > /dev/null
"$out/spec_c" ffi/tests/spec_crane.toml > "$out/spec_c.csv"
awk -F, 'NR == FNR { if (FNR > 1) { cli[FNR - 2] = $0; n = FNR - 1 } next }
     { k = FNR - 1; split(cli[k], c, ",")
       if ($1 + 0 != k * 0.02 || c[1] - k * 0.02 > 1e-12 || k * 0.02 - c[1] > 1e-12) { print "row " k ": t = " $1 " (C), " c[1] " (CLI)"; bad = 1; exit }
       for (i = 2; i <= 18; i++) if ((k > 0 || i != 9 && (i < 13 || i > 15)) && $i + 0 != c[i] + 0) { print "row " k " column " i ": C " $i " vs CLI " c[i]; bad = 1; exit } m++ }
     END { if (bad || m != 1000 || n != 1001) { print "spec.c vs the CLI: " m " rows of " n; exit 1 } }' \
    "$out/spec_cli.csv" "$out/spec_c.csv"
echo "a non-paper crane from the spec's text: the C loop's 1000 samples equal the CLI's run of the same file (18 columns, the same doubles)"
# The rigid payload through the spec's text: ffi/tests/c/rigid.c builds the plant and the law
# from ffi/tests/spec_rigid.toml (`[payload] model = "rigid"`, an elastic hoist rope) and prints
# every sample's 29 columns (the 18 above and the pose: yaw, yaw rate, roll, pitch, the
# quaternion, the body rates) with %.17g; `ttas simulate` runs the same file. Compared as for
# spec.c above (the same doubles; row 0's T1-T3 not compared: unset before the first step).
"$lib/ttas" simulate ffi/tests/spec_rigid.toml --out "$out/rigid_cli.csv" > /dev/null
"$out/rigid_c" ffi/tests/spec_rigid.toml > "$out/rigid_c.csv"
awk -F, 'NR == FNR { if (FNR > 1) { cli[FNR - 2] = $0; n = FNR - 1 } next }
     { k = FNR - 1; split(cli[k], c, ",")
       if (NF != 29 || $1 + 0 != k * 0.02 || c[1] - k * 0.02 > 1e-12 || k * 0.02 - c[1] > 1e-12) { print "row " k ": t = " $1 " (C), " c[1] " (CLI)"; bad = 1; exit }
       for (i = 2; i <= 29; i++) if ((k > 0 || i < 13 || i > 15) && $i + 0 != c[i] + 0) { print "row " k " column " i ": C " $i " vs CLI " c[i]; bad = 1; exit } m++ }
     END { if (bad || m != 200 || n != 201) { print "rigid.c vs the CLI: " m " rows of " n; exit 1 } }' \
    "$out/rigid_cli.csv" "$out/rigid_c.csv"
echo "the rigid payload from the spec's text: the C loop's 200 samples equal the CLI's run of the same file (29 columns, the same doubles)"
if ! command -v valgrind > /dev/null; then
    apt-get update -q && apt-get install -y -q valgrind
fi
if command -v valgrind > /dev/null; then
    for p in closed_loop_c closed_loop_cpp; do
        valgrind -q --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect,possible \
            "$out/$p" > "$out/$p.valgrind.txt"
        cmp "$out/rust.txt" "$out/$p.valgrind.txt"
    done
    valgrind -q --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect,possible \
        "$out/errors_c" > "$out/errors.valgrind.txt"
    valgrind -q --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect,possible \
        "$out/state_c" > "$out/state.valgrind.txt"
    valgrind -q --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect,possible \
        "$out/spec_c" ffi/tests/spec_crane.toml > "$out/spec_c.valgrind.csv"
    cmp "$out/spec_c.csv" "$out/spec_c.valgrind.csv"
    valgrind -q --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect,possible \
        "$out/rigid_c" ffi/tests/spec_rigid.toml > "$out/rigid_c.valgrind.csv"
    cmp "$out/rigid_c.csv" "$out/rigid_c.valgrind.csv"
    echo "valgrind: no error, no leak"
else
    echo "valgrind not installed"; exit 1
fi
