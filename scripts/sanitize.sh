#!/usr/bin/env bash
# Builds snell's core and geometry tests and the snell command (its batch subcommands: refract,
# intersect, lens) with AddressSanitizer + UndefinedBehaviorSanitizer in a separate build folder
# (default build-asan, or $1) and runs their suites. Any report fails the run: UBSan does not
# recover, ASan (with LeakSanitizer) aborts on the first error. docs/RELIABILITY.md describes it.
# Left out: snell::design and snell::viz (Ceres, VTK: slow to build, not parsers of outside data),
# the benchmarks, the MeshRobustness sweep (minutes under ASan, no new code paths) and the package
# tests (they link an outside, unsanitized project against the installed libraries).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-asan}
flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DSNELL_BUILD_DESIGN=OFF -DSNELL_BUILD_VIZ=OFF -DSNELL_BUILD_BENCHMARKS=OFF \
  -DSNELL_BUILD_APPS=ON -DSNELL_BUILD_TESTS=ON
cmake --build "$build" -j "${SNELL_JOBS:-2}"
supp="$PWD/scripts/sanitize.supp"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1:detect_stack_use_after_return=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$supp:print_suppressions=0"
ctest --test-dir "$build" --output-on-failure -j2 -E '^(MeshRobustness|Placements/MeshRobustness|package_)'
