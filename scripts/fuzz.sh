#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (clang, ASan + UBSan) and runs them one after the
# other, each from its seed corpus for FUZZ_SECONDS (or FUZZ_RUNS executions); fails on the first
# crash, sanitizer report, leak or timeout. docs/development.md, "Fuzzing".
#
#   scripts/fuzz.sh                          every target, 20 s each
#   FUZZ_SECONDS=600 scripts/fuzz.sh fuzz_ply    one target, longer
#   FUZZ_RUNS=1000000 scripts/fuzz.sh        a number of executions per target instead of a time
#
# Environment: FUZZ_SECONDS (20), FUZZ_RUNS (unset), FUZZ_MAX_LEN (4096 bytes), FUZZ_TIMEOUT
# (10 s for one input), BUILD_DIR (build-fuzz), JOBS (nproc), CC/CXX (clang-14/clang++-14).
# New inputs the fuzzer finds go to BUILD_DIR/fuzz-corpus/<target> (kept between runs, never
# into the committed seeds); a crashing input to BUILD_DIR/fuzz-artifacts/<target>/.
set -euo pipefail
cd "$(dirname "$0")/.."

ALL_TARGETS=(fuzz_pcd fuzz_ply fuzz_obj fuzz_stl fuzz_off fuzz_gripper fuzz_map)
BUILD_DIR="${BUILD_DIR:-build-fuzz}"
JOBS="${JOBS:-$(nproc)}"
FUZZ_SECONDS="${FUZZ_SECONDS:-20}"
FUZZ_RUNS="${FUZZ_RUNS:-}"
FUZZ_MAX_LEN="${FUZZ_MAX_LEN:-4096}"
FUZZ_TIMEOUT="${FUZZ_TIMEOUT:-10}"
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${ALL_TARGETS[@]}")
for t in "${targets[@]}"; do
  [[ " ${ALL_TARGETS[*]} " == *" $t "* ]] || { echo "fuzz: unknown target '$t' (${ALL_TARGETS[*]})" >&2; exit 2; }
done

# A new build folder is configured for the fuzz targets only; an existing one (such as the one
# of scripts/ci_sanitizers.sh) is used as it is configured, if it is a GRASPMAP_FUZZ build.
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_C_COMPILER="${CC:-clang-14}" \
    -DCMAKE_CXX_COMPILER="${CXX:-clang++-14}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRASPMAP_FUZZ=ON \
    -DGRASPMAP_BUILD_TESTS=OFF -DGRASPMAP_BUILD_BENCH=OFF -DGRASPMAP_BUILD_PYTHON=OFF >/dev/null
fi
if ! grep -q '^GRASPMAP_FUZZ:BOOL=ON$' "$BUILD_DIR/CMakeCache.txt"; then
  echo "fuzz: $BUILD_DIR is not a GRASPMAP_FUZZ build (remove it, or set BUILD_DIR)" >&2
  exit 2
fi
cmake --build "$BUILD_DIR" -j"$JOBS" --target "${targets[@]}"

limit=(-max_total_time="$FUZZ_SECONDS")
[ -n "$FUZZ_RUNS" ] && limit=(-runs="$FUZZ_RUNS")
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
summary=()
for t in "${targets[@]}"; do
  format="${t#fuzz_}"
  corpus="$BUILD_DIR/fuzz-corpus/$t" artifacts="$BUILD_DIR/fuzz-artifacts/$t" log="$BUILD_DIR/fuzz-logs/$t.log"
  mkdir -p "$corpus" "$artifacts" "$(dirname "$log")"
  dict=()
  [ -f "tests/fuzz/dict/$format.dict" ] && dict=(-dict="tests/fuzz/dict/$format.dict")
  echo "fuzz: $t (${limit[*]})"
  start=$(date +%s%N)
  status=0
  "$BUILD_DIR/tests/fuzz/$t" "${limit[@]}" "${dict[@]}" -max_len="$FUZZ_MAX_LEN" \
    -timeout="$FUZZ_TIMEOUT" -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "$corpus" "tests/fuzz/corpus/$t" >"$log" 2>&1 || status=$?
  seconds=$(awk -v a="$start" -v b="$(date +%s%N)" 'BEGIN { printf "%.1f", (b - a) / 1e9 }')
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  if [ "$status" -ne 0 ]; then
    tail -n 60 "$log" >&2
    echo "fuzz: $t FAILED (exit $status); input in $artifacts/, log in $log" >&2
    exit 1
  fi
  summary+=("$(printf '%-13s %10s executions %8s s' "$t" "${runs:-?}" "$seconds")")
done
printf 'fuzz: %s\n' "${summary[@]}"
