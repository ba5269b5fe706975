#!/usr/bin/env bash
# CI: the unit tests under AddressSanitizer + UndefinedBehaviorSanitizer, then a short run of
# every fuzz target (docs/development.md). One clang-14 build in build-sanitizers/ serves both:
# GRASPMAP_SANITIZE and GRASPMAP_FUZZ together compile the project once, with
# -fsanitize=fuzzer-no-link,address,undefined, and only the targets needed are built.
# Installs clang-14 with its runtimes (and the build dependencies, as scripts/setup.sh does) when
# missing; safe to rerun (apt skips what is installed, the build is incremental).
# Environment: BUILD_DIR (build-sanitizers), FUZZ_SECONDS (10, per target), JOBS (nproc), UNITY
# (ON: a unity build, as scripts/setup.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${BUILD_DIR:-build-sanitizers}"
JOBS="${JOBS:-$(nproc)}"
FUZZ_SECONDS="${FUZZ_SECONDS:-10}"
start=$(date +%s)

PACKAGES=(
  clang-14 libclang-rt-14-dev llvm-14  # compiler, ASan/UBSan/libFuzzer runtimes, llvm-symbolizer
  cmake ninja-build pkg-config
  libeigen3-dev libnanoflann-dev libtbb-dev libqhull-dev libyaml-cpp-dev libhdf5-dev
  libfmt-dev libcli11-dev nlohmann-json3-dev libembree-dev libmujoco-dev libgtest-dev
)
./scripts/install_packages.sh ci_sanitizers "${PACKAGES[@]}"

# Compiling is most of the run: -O1 with line tables only takes about 40 % less than
# RelWithDebInfo's -O2 -g (src/grasp/wrench.cpp: 32 s instead of 53 s) and still gives
# symbolised stack traces. -O0 would halve it again, but the slowest unit tests then run about
# 3 times longer: much of their work is Eigen code inlined into them.
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -DNDEBUG" \
  -DGRASPMAP_SANITIZE=ON -DGRASPMAP_FUZZ=ON -DGRASPMAP_BUILD_TESTS=ON -DGRASPMAP_BUILD_BENCH=OFF \
  -DGRASPMAP_BUILD_PYTHON=OFF -DCMAKE_UNITY_BUILD="${UNITY:-ON}" >/dev/null
cmake --build "$BUILD_DIR" -j"$JOBS" --target graspmap_unit_tests graspmap_fuzz
built=$(date +%s)

# Any ASan/LSan/UBSan report fails its test: ASan and LSan exit non-zero, UBSan aborts
# (-fno-sanitize-recover=undefined). Nothing is suppressed.
# The unit tests run as JOBS GoogleTest shards, one process each, not one process per test as
# ctest runs them: each process pays the sanitizers' start-up, and a suite's shared fixture
# (SetUpTestSuite: the acceptance tests' maps) is built once per shard instead of once per test.
# Tests that repeat whole maps or plans to compare them (thread counts, every cluster) take
# 30-120 s each here against 0.5-1 s in the Release build (Eigen code at -O1 with instrumented
# stack frames); the Release build runs them, and the code they reach is reached here by the
# smaller map-builder, acceptance and planner tests. SANITIZER_EXCLUDE='' runs them too
# (a GoogleTest filter: names separated by ':').
SANITIZER_EXCLUDE="${SANITIZER_EXCLUDE-MapBuilderBox.SameBitsForOneAndTwoThreads:AcceptanceBox.SingleViewCloudsAreExemptUnlessAsked:Acceptance.NoisyScansKeepTheirGraspsThroughTheNoiseBand:Planner.SameGraspsForAnyThreadCount:PlanAll.PlansEveryClusterOnTheTableAsItsClusterIdWould}"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
unit_tests="$(cd "$BUILD_DIR/tests" && pwd)/graspmap_unit_tests"
pids=()
for ((shard = 0; shard < JOBS; ++shard)); do
  (cd "$BUILD_DIR/tests" && GTEST_TOTAL_SHARDS="$JOBS" GTEST_SHARD_INDEX="$shard" \
     timeout 1800 "$unit_tests" ${SANITIZER_EXCLUDE:+"--gtest_filter=-$SANITIZER_EXCLUDE"} \
     >"unit-shard-$shard.log" 2>&1) &
  pids+=("$!")
done
failed=0
for shard in "${!pids[@]}"; do
  log="$BUILD_DIR/tests/unit-shard-$shard.log"
  if wait "${pids[$shard]}"; then
    grep -h '^\[  PASSED  \]' "$log" | sed "s/^/ci_sanitizers: shard $shard: /"
  else
    failed=1
    echo "ci_sanitizers: unit-test shard $shard of $JOBS failed (its log, $log):"
    cat "$log"
  fi
done
[ "$failed" -eq 0 ] || exit 1
tested=$(date +%s)

BUILD_DIR="$BUILD_DIR" JOBS="$JOBS" FUZZ_SECONDS="$FUZZ_SECONDS" ./scripts/fuzz.sh
end=$(date +%s)
echo "ci_sanitizers: build $((built - start)) s, unit tests $((tested - built)) s," \
     "fuzzing $((end - tested)) s, total $((end - start)) s"
