#!/usr/bin/env bash
# The sanitizer runs of the test command (scripts/test.sh), both with clang 14:
#   1. ASan + UBSan: the whole tree in build-fuzz/ (the tree the fuzz targets need anyway), every unit and
#      integration test run under it; leaks, memory errors and undefined behaviour fail the test.
#   2. TSan: the concurrency tests — the server/deploy/fault integration tests, admission, the LLM client with its
#      caches — in build-tsan/ (tests/support/tsan_absl_sync.cc and scripts/tsan.supp say what TSan is told).
# Usage: sanitize.sh STEP TREE, STEP build or test, TREE asan or tsan (test.sh runs each build beside the suite
# before it); without arguments, all four in order (SGPLAN_SANITIZERS=asan or =tsan: only that tree's).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/sanitizer-trees.sh
jobs=${SGPLAN_JOBS:-2}
which=${SGPLAN_SANITIZERS:-1}

# The concurrency tests run under TSan: every integration test of the server, its faults and the loopback cluster,
# admission, the LLM client's retries and caches, the precomputation's interruptible field threads, the HTTP door and
# the load generator's smoke run.
tsan_tests=(server_process_test service_scene_test service_plan_test service_scene_update_test security_test limits_test llm_rpcs_test
  offload_stop_test admission_test llm_response_cache_test llm_write_behind_cache_test llm_chat_client_retry_test llm_fault_test
  cache_fault_test stream_fault_test cluster_test plan_precompute_interrupt_test scene_registry_test shared_registry_test
  http_door_test shared_tables_test sgplan-load)

# Left to the Release suite, which ran them just before:
# - ServiceLimitsTest compiles a 10-goal mission (a 1024-state automaton) in its suite setup, once per test
#   process: under either sanitizer that takes over its 60 s deadline, so every case would be skipped after
#   minutes of setup.
# - ClusterTest.StreamOnKilledReplica* times a replica's kill against a stream in flight; ASan's slowdown moves the
#   kill past the stream's end ("replica 2's stream ended early").
# - source_format_check and package_list_check* read sources and the package database, not code paths.
excluded='^ServiceLimitsTest\.|^ClusterTest\.StreamOnKilledReplica|^source_format_check$|^package_list_check'
# ASan + UBSan also leaves out the oracle comparison of every configuration on both paper scenes (5 missions x
# 5 starts x 7 configurations, about half of the whole suite's time under ASan): the same planner runs at paper
# scale under ASan in the other PaperSceneTest cases (both scenes, every mission, own and imported automata).
# Likewise the hard missions' every-configuration comparison (11 missions, walked and searched): their consistency
# and warm / cold / over-budget cases run under ASan.
asan_excluded="$excluded|^Scenes/PaperSceneTest\.EveryConfigurationMatchesTheOracleAndTheExactResults/"
asan_excluded="$asan_excluded|^Scenes/HardMissionTest\.EveryConfigurationWalkedOrSearchedEndsAtTheOracleAndTheFile/"

phase() {  # phase NAME SECONDS
  printf 'sanitize: %-28s %4d s\n' "$1" "$2"
}

build_asan() {
  configure_asan_tree
  cmake --build build-fuzz -j"$jobs"
}
test_asan() {
  local symbolizer
  symbolizer=$(sanitizer_symbolizer) || return 1
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=0:external_symbolizer_path=$symbolizer \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:external_symbolizer_path=$symbolizer \
    bash scripts/ctest-checked.sh --test-dir build-fuzz --output-on-failure -j"$jobs" --timeout 900 \
    -L 'unit|integration' -E "$asan_excluded"
}
build_tsan() {
  configure_tsan_tree
  cmake --build build-tsan -j"$jobs" --target sgplan-server sgplan "${tsan_tests[@]}"
}
test_tsan() {
  # Only the executables built above have discovered tests; the others show up as *_NOT_BUILT.
  local symbolizer
  symbolizer=$(sanitizer_symbolizer) || return 1
  TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/scripts/tsan.supp external_symbolizer_path=$symbolizer" \
    bash scripts/ctest-checked.sh --test-dir build-tsan --output-on-failure -j"$jobs" --timeout 900 -LE container \
    -E "_NOT_BUILT\$|$excluded"
}

run_step() {  # run_step build|test asan|tsan: runs it and prints its time; returns its status
  local start=$SECONDS label status=0
  case "$2" in asan) label="ASan+UBSan" ;; tsan) label="TSan" ;; *) echo "sanitize: no tree '$2'" >&2; return 2 ;; esac
  case "$1" in build | test) "$1_$2" || status=$? ;; *) echo "sanitize: no step '$1'" >&2; return 2 ;; esac
  phase "$label $1" $((SECONDS - start))
  return "$status"
}

if [ $# -gt 0 ]; then
  [ $# -eq 2 ] || { echo "usage: sanitize.sh [build|test asan|tsan]" >&2; exit 2; }
  run_step "$1" "$2"
  exit
fi
status=0
for tree in asan tsan; do
  if [ "$which" = "1" ] || [ "$which" = "$tree" ]; then
    if run_step build "$tree"; then run_step test "$tree" || status=1; else status=1; fi
  fi
done
exit "$status"
