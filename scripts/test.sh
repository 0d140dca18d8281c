#!/usr/bin/env bash
# The test command: installs dependencies, builds (warnings as errors) and runs the whole suite with ctest.
#   SGPLAN_SANITIZE=1  build with ASan + UBSan into build-asan/ instead
#   SGPLAN_TEST_LABEL  run only tests with this ctest label (unit, integration, container); without it every
#                      label but `container` runs (that one builds the container image: scripts/container-test.sh)
#   SGPLAN_FUZZ=0      skip the bounded fuzz runs that follow the suite (scripts/fuzz.sh: clang, build-fuzz/, each
#                      target SGPLAN_FUZZ_RUNS inputs (default 2000) from seed 1, so the outcome is reproducible)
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

cmake -S . -B "$build_dir" "${cmake_args[@]}"
cmake --build "$build_dir" -j"${SGPLAN_JOBS:-2}"

ctest_args=(--test-dir "$build_dir" --output-on-failure -j"${SGPLAN_JOBS:-2}" --timeout 600)
if [ -n "${SGPLAN_TEST_LABEL:-}" ]; then ctest_args+=(-L "$SGPLAN_TEST_LABEL"); else ctest_args+=(-LE container); fi
ctest "${ctest_args[@]}"

# The bounded, deterministic fuzz runs (not for a single-label run).
if [ "${SGPLAN_FUZZ:-1}" = "1" ] && [ -z "${SGPLAN_TEST_LABEL:-}" ]; then
  SGPLAN_FUZZ_RUNS="${SGPLAN_FUZZ_RUNS:-2000}" bash scripts/fuzz.sh
fi
