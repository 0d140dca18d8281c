#!/usr/bin/env bash
# The sanitizer runs of the test command (scripts/test.sh), both with clang 14:
#   1. ASan + UBSan: the whole tree in build-fuzz/ (the tree the fuzz targets need anyway), every unit and
#      integration test run under it; leaks, memory errors and undefined behaviour fail the test.
#   2. TSan: the concurrency tests — the server/deploy/fault integration tests, admission, the LLM client with its
#      caches — in build-tsan/ (tests/support/tsan_absl_sync.cc and scripts/tsan.supp say what TSan is told).
# SGPLAN_SANITIZERS=asan or =tsan runs only one of them. Each phase prints its build and run times.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/sanitizer-trees.sh
jobs=${SGPLAN_JOBS:-2}
which=${SGPLAN_SANITIZERS:-1}
status=0

# The concurrency tests run under TSan: every integration test of the server, its faults and the loopback cluster,
# admission, the LLM client's retries and caches, the precomputation's interruptible field threads, and the load
# generator's smoke run.
tsan_tests=(server_process_test service_scene_test service_plan_test security_test limits_test llm_rpcs_test
  admission_test llm_response_cache_test llm_write_behind_cache_test llm_chat_client_retry_test llm_fault_test
  cache_fault_test stream_fault_test cluster_test plan_precompute_interrupt_test sgplan-load)

# Left to the Release suite, which ran them just before:
# - ServiceLimitsTest compiles a 10-goal mission (a 1024-state automaton) in its suite setup, once per test
#   process: under either sanitizer that takes over its 60 s deadline, so every case would be skipped after
#   minutes of setup.
# - ClusterTest.StreamOnKilledReplica* times a replica's kill against a stream in flight; ASan's slowdown moves the
#   kill past the stream's end ("replica 2's stream ended early").
# - source_format_check reads sources, not code paths.
excluded='^ServiceLimitsTest\.|^ClusterTest\.StreamOnKilledReplica|^source_format_check$'
# ASan + UBSan also leaves out the oracle comparison of every configuration on both paper scenes (5 missions x
# 5 starts x 7 configurations, about half of the whole suite's time under ASan): the same planner runs at paper
# scale under ASan in the other PaperSceneTest cases (both scenes, every mission, own and imported automata).
asan_excluded="$excluded|^Scenes/PaperSceneTest\.EveryConfigurationMatchesTheOracleAndTheExactResults/"

phase() {  # phase NAME SECONDS
  printf 'sanitize: %-28s %4d s\n' "$1" "$2"
}

if [ "$which" = "1" ] || [ "$which" = "asan" ]; then
  start=$SECONDS
  configure_asan_tree
  cmake --build build-fuzz -j"$jobs"
  phase "ASan+UBSan build" $((SECONDS - start))
  start=$SECONDS
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=0 \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    bash scripts/ctest-checked.sh --test-dir build-fuzz --output-on-failure -j"$jobs" --timeout 900 -L 'unit|integration' \
    -E "$asan_excluded" || status=1
  phase "ASan+UBSan tests" $((SECONDS - start))
fi

if [ "$which" = "1" ] || [ "$which" = "tsan" ]; then
  start=$SECONDS
  configure_tsan_tree
  cmake --build build-tsan -j"$jobs" --target sgplan-server sgplan "${tsan_tests[@]}"
  phase "TSan build" $((SECONDS - start))
  start=$SECONDS
  # Only the executables built above have discovered tests; the others show up as *_NOT_BUILT.
  TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/scripts/tsan.supp" \
    bash scripts/ctest-checked.sh --test-dir build-tsan --output-on-failure -j"$jobs" --timeout 900 -LE container \
    -E "_NOT_BUILT\$|$excluded" || status=1
  phase "TSan tests" $((SECONDS - start))
fi
exit "$status"
