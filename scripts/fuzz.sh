#!/usr/bin/env bash
# scripts/fuzz.sh [SECONDS [TARGET...]]: builds snell's libFuzzer targets with clang (build-fuzz,
# or $SNELL_FUZZ_BUILD) and runs each for SECONDS (default 30) from its seed corpus
# fuzz/corpus/<target>. New inputs go to <build>/corpus/<target>, never into the committed seeds.
# A crash, a hang (-timeout), an escaping exception other than snell::InvalidInput or a huge
# allocation stops the target; the reproducer is left in <build>/artifacts/ and the script fails.
# Targets run side by side, one per core (SNELL_FUZZ_PARALLEL to change).
# Needs Debian's clang and libclang-rt-14-dev. docs/RELIABILITY.md describes the targets.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
shift || true
build=${SNELL_FUZZ_BUILD:-build-fuzz}
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_scene fuzz_snell_lens fuzz_lens_json fuzz_zmx fuzz_mesh_ply
                                     fuzz_mesh_obj fuzz_mesh_stl fuzz_mesh_off fuzz_jsonl)
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DSNELL_BUILD_FUZZ=ON \
  -DSNELL_BUILD_DESIGN=OFF -DSNELL_BUILD_VIZ=OFF -DSNELL_BUILD_APPS=OFF \
  -DSNELL_BUILD_TESTS=OFF -DSNELL_BUILD_BENCHMARKS=OFF
cmake --build "$build" -j "${SNELL_JOBS:-2}" --target "${targets[@]}"
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# The same third-party leak suppressions as the sanitizer run (OpenMesh, see the file).
export LSAN_OPTIONS="suppressions=$PWD/scripts/sanitize.supp:print_suppressions=0"
mkdir -p "$build/artifacts"
# One target per core at a time (SNELL_FUZZ_PARALLEL, default: the number of cores); each writes
# its own log, and its exit status to <build>/<target>.status.
run_target() {
  local t=$1 status=0
  mkdir -p "$build/corpus/$t"
  "$build/fuzz/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
    -print_final_stats=1 -artifact_prefix="$build/artifacts/$t-" \
    "$build/corpus/$t" "fuzz/corpus/$t" > "$build/$t.log" 2>&1 || status=$?
  echo "$status" > "$build/$t.status"
}
parallel=${SNELL_FUZZ_PARALLEL:-$(nproc)}
echo "fuzz.sh: ${#targets[@]} targets, ${seconds}s each, $parallel at a time"
for t in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$parallel" ]; do wait -n || true; done
  run_target "$t" &
done
wait
failed=()
for t in "${targets[@]}"; do
  runs=$(grep -E '^stat::number_of_executed_units' "$build/$t.log" | awk '{print $2}' || true)
  echo "fuzz.sh: $t: ${runs:-?} executions, exit $(cat "$build/$t.status")"
  if [ "$(cat "$build/$t.status")" != 0 ]; then
    failed+=("$t")
    tail -40 "$build/$t.log"
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: findings in ${failed[*]} (reproducers in $build/artifacts/)" >&2
  exit 1
fi
echo "fuzz.sh: ${#targets[@]} targets, ${seconds}s each, no findings"
