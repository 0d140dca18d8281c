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

source scripts/phase-timer.sh

# Sanitizer trees (scripts/sanitize.sh): not for a single-label or an ASan-only run. The fuzz runs' bound is part
# of the ASan tree's configuration, so it is set before that tree is configured.
export SGPLAN_FUZZ_RUNS="${SGPLAN_FUZZ_RUNS:-2000}"
sanitizers=${SGPLAN_SANITIZERS:-1}
if [ -n "${SGPLAN_TEST_LABEL:-}" ] || [ "$build_dir" != build ]; then sanitizers=0; fi
case "$sanitizers" in
  0) trees=() ;;
  1) trees=(asan tsan) ;;
  asan | tsan) trees=("$sanitizers") ;;
  *) echo "test.sh: SGPLAN_SANITIZERS must be 0, 1, asan or tsan, not '$sanitizers'" >&2; exit 2 ;;
esac

# Each sanitizer tree is built in the background, at the lowest CPU priority, while the suite before it runs: the
# integration tests spend much of their time waiting on their servers, and the scheduler gives the build only the
# CPU they leave idle. The build runs in its own process group, so that an early exit stops all of it.
bg_pid=""
bg_log=""
start_background_build() {  # start_background_build TREE
  bg_log="$build_dir/sanitize-build-$1.log"
  setsid nice -n 19 bash scripts/sanitize.sh build "$1" >"$bg_log" 2>&1 &
  bg_pid=$!
}
finish_background_build() {  # waits for the background build; shows its log when it failed
  local status=0
  wait "$bg_pid" || status=$?
  bg_pid=""
  if [ "$status" -ne 0 ]; then
    cat "$bg_log"
  else
    tail -n 1 "$bg_log"  # its own time, from the start beside the suite
  fi
  return "$status"
}
on_exit() {
  if [ -n "$bg_pid" ]; then kill -- "-$bg_pid" 2>/dev/null || true; fi
  print_phase_times test.sh
}
trap on_exit EXIT

timed "configure + build" bash -c "cmake -S . -B '$build_dir' ${cmake_args[*]} && cmake --build '$build_dir' -j${SGPLAN_JOBS:-2}"

if [ ${#trees[@]} -gt 0 ]; then start_background_build "${trees[0]}"; fi
ctest_args=(--test-dir "$build_dir" --output-on-failure -j"${SGPLAN_JOBS:-2}" --timeout 600)
if [ -n "${SGPLAN_TEST_LABEL:-}" ]; then ctest_args+=(-L "$SGPLAN_TEST_LABEL"); else ctest_args+=(-LE container); fi
timed "ctest" bash scripts/ctest-checked.sh "${ctest_args[@]}"

# The sanitizer suites: each tree's build finishes (the next one starts beside its suite), then its suite runs.
# Every suite runs even when one before it failed; the command fails at the end.
sanitizer_status=0
for i in "${!trees[@]}"; do
  tree=${trees[$i]}
  built=1
  timed "$tree build, rest" finish_background_build || built=0
  if [ $((i + 1)) -lt ${#trees[@]} ]; then start_background_build "${trees[$((i + 1))]}"; fi
  if [ "$built" = 1 ]; then
    timed "$tree tests" bash scripts/sanitize.sh test "$tree" || sanitizer_status=1
  else
    sanitizer_status=1
  fi
done

# The bounded, deterministic fuzz runs, in the ASan tree built above (scripts/sanitizer-trees.sh).
if [ "${SGPLAN_FUZZ:-1}" = "1" ] && [ -z "${SGPLAN_TEST_LABEL:-}" ]; then
  timed "fuzz" bash scripts/fuzz.sh
fi
exit "$sanitizer_status"
