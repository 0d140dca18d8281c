#!/usr/bin/env bash
# The test command: installs dependencies, builds (warnings as errors) and runs the whole suite with ctest.
#   SGPLAN_SANITIZE=1  build with ASan + UBSan into build-asan/ instead
#   SGPLAN_TEST_LABEL  run only tests with this ctest label (unit, integration, container); without it every
#                      label but `container` runs (that one builds the container image: scripts/container-test.sh)
#   SGPLAN_SANITIZERS  after the Release suite, the sanitizer runs (scripts/sanitize.sh, clang 14): the unit +
#                      integration suite under ASan + UBSan in build-fuzz/, the concurrency tests under TSan in
#                      build-tsan/ (default 1: both; =asan or =tsan runs one of them, =0 none)
#   SGPLAN_FUZZ=0      skip the bounded fuzz runs that follow (scripts/fuzz.sh: the same build-fuzz/ tree, each
#                      target SGPLAN_FUZZ_RUNS inputs (default 2000) from seed 1, so the outcome is reproducible)
# Each phase prints its wall time at the end ("test.sh: phase ... s").
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh

build_dir=build
cmake_args=(-DCMAKE_BUILD_TYPE=Release -DSGPLAN_WERROR=ON)
if [ "${SGPLAN_SANITIZE:-0}" = "1" ]; then
  build_dir=build-asan
  cmake_args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DSGPLAN_WERROR=ON -DSGPLAN_SANITIZE=ON)
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
fi

times=()
timed() {  # timed NAME COMMAND...: runs it, records its wall time
  local name=$1 start=$SECONDS
  shift
  "$@"
  times+=("$(printf '%-24s %5d s' "$name" $((SECONDS - start)))")
}
report_times() { printf 'test.sh: phase %s\n' "${times[@]}"; }
trap report_times EXIT

timed "configure + build" bash -c "cmake -S . -B '$build_dir' ${cmake_args[*]} && cmake --build '$build_dir' -j${SGPLAN_JOBS:-2}"

ctest_args=(--test-dir "$build_dir" --output-on-failure -j"${SGPLAN_JOBS:-2}" --timeout 600)
if [ -n "${SGPLAN_TEST_LABEL:-}" ]; then ctest_args+=(-L "$SGPLAN_TEST_LABEL"); else ctest_args+=(-LE container); fi
timed "ctest" bash scripts/ctest-checked.sh "${ctest_args[@]}"

# Sanitizers and the bounded, deterministic fuzz runs (not for a single-label or an ASan-only run). Both use the
# clang build-fuzz/ tree, configured alike (scripts/sanitizer-trees.sh).
export SGPLAN_FUZZ_RUNS="${SGPLAN_FUZZ_RUNS:-2000}"
if [ "${SGPLAN_SANITIZERS:-1}" != "0" ] && [ -z "${SGPLAN_TEST_LABEL:-}" ] && [ "$build_dir" = build ]; then
  timed "sanitizers" bash scripts/sanitize.sh
fi
if [ "${SGPLAN_FUZZ:-1}" = "1" ] && [ -z "${SGPLAN_TEST_LABEL:-}" ]; then
  timed "fuzz" bash scripts/fuzz.sh
fi
