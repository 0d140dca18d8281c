#!/usr/bin/env bash
# Bounded fuzzing of untrusted inputs: the LTL parsers and HOA import (tests/ltl/fuzz), the native scene decoder,
# the reference-grid importer and LLM answer parsing (tests/fuzz). Builds the libFuzzer targets with clang into
# build-fuzz/ and runs each through ctest (label `fuzz`): SGPLAN_FUZZ_RUNS inputs from seed 1 when set (deterministic:
# what the test command does), else for SGPLAN_FUZZ_SECONDS (default 20). Seeds come from
# the checked-in corpora, plus the paper scenes' building.yaml files when SGPLAN_SHARED_DIR (default /work/shared)
# has them. libFuzzer's final stats (executions, coverage) are written to build-fuzz/fuzz-stats.txt.
# A crash leaves its input in build-fuzz/tests/*/crash-*; copy it into the target's corpus directory so the
# regression tests (ltl_fuzz_regression_test, input_fuzz_regression_test) replay it in every build.
set -euo pipefail
cd "$(dirname "$0")/.."

build_dir=build-fuzz
shared_dir=${SGPLAN_SHARED_DIR:-/work/shared}
source scripts/sanitizer-trees.sh  # the same tree the ASan + UBSan suite run uses (scripts/sanitize.sh)
configure_asan_tree
cmake --build "$build_dir" -j"${SGPLAN_JOBS:-2}" \
  --target ltl_fuzz_infix ltl_fuzz_spot_prefix ltl_fuzz_word_prefix ltl_fuzz_hoa \
  input_fuzz_scene_binary input_fuzz_scene_json input_fuzz_grid_yaml input_fuzz_grid_png input_fuzz_llm_answer \
  input_fuzz_guide_yaml input_fuzz_spark_dsg

# Extra seeds from the shared data (read-only there, so copied into the scratch corpus).
if [ -d "$shared_dir/data/paper-scenes" ]; then
  work="$build_dir/tests/fuzz/fuzz-grid_yaml-extra"
  mkdir -p "$work"
  for yaml in "$shared_dir"/data/paper-scenes/*/building.yaml; do
    [ -f "$yaml" ] && cp -n "$yaml" "$work/$(basename "$(dirname "$yaml")").yaml"
  done
fi

log="$build_dir/fuzz-log.txt"
status=0
# A crash's report names its frames (the fuzz runs set their own ASAN_OPTIONS, so the path goes by ASan's variable).
ASAN_SYMBOLIZER_PATH=$(sanitizer_symbolizer)
export ASAN_SYMBOLIZER_PATH
ctest --test-dir "$build_dir" -L fuzz --output-on-failure -V -j"${SGPLAN_JOBS:-2}" >"$log" 2>&1 || status=$?
# One line per target: executions, speed, peak RSS and the coverage (edges and features) at the end.
grep -E "Test command:.*fuzz|stat::number_of_executed_units|stat::average_exec_per_sec|stat::peak_rss_mb|DONE" \
  "$log" | sed -E 's/^[0-9]+: //' >"$build_dir/fuzz-stats.txt" || true
grep -E "^[0-9]+: #[0-9]+[[:space:]]+DONE" "$log" | sed -E 's/^([0-9]+): /test \1: /' || true
tail -n 5 "$log"
exit "$status"
