#!/usr/bin/env bash
# Bounded fuzzing of the LTL parsers and HOA import: builds the libFuzzer targets with clang into build-fuzz/
# and runs each for SGPLAN_FUZZ_SECONDS (default 20) through ctest (label `fuzz`). A crash leaves its input in
# build-fuzz/tests/ltl/crash-*; copy it into tests/ltl/fuzz/corpus/<kind>/ so the regression test replays it.
set -euo pipefail
cd "$(dirname "$0")/.."

build_dir=build-fuzz
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSGPLAN_WERROR=ON -DSGPLAN_FUZZ=ON \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DSGPLAN_FUZZ_SECONDS="${SGPLAN_FUZZ_SECONDS:-20}"
cmake --build "$build_dir" -j"${SGPLAN_JOBS:-2}" \
  --target ltl_fuzz_infix ltl_fuzz_spot_prefix ltl_fuzz_word_prefix ltl_fuzz_hoa
ctest --test-dir "$build_dir" -L fuzz --output-on-failure -j"${SGPLAN_JOBS:-2}"
