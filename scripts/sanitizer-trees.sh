# Sourced by scripts/fuzz.sh and scripts/sanitize.sh: the cmake configuration of the two clang sanitizer trees,
# kept in one place so that both scripts configure them identically (no reconfigure, no rebuild between them).
#   build-fuzz/  ASan + UBSan (+ libFuzzer coverage): the fuzz targets and the whole unit + integration suite
#   build-tsan/  ThreadSanitizer: the concurrency tests only
# -O1 and line tables only: most of the speed, a fraction of the compile and link time of -O2 -g.
sanitizer_flags="-O1 -gline-tables-only"

configure_asan_tree() {
  cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSGPLAN_WERROR=ON -DSGPLAN_FUZZ=ON -DSGPLAN_BENCHMARKS=OFF \
    -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=$sanitizer_flags" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=$sanitizer_flags" \
    -DSGPLAN_FUZZ_SECONDS="${SGPLAN_FUZZ_SECONDS:-20}" -DSGPLAN_FUZZ_RUNS="${SGPLAN_FUZZ_RUNS:-0}" >/dev/null
}

configure_tsan_tree() {
  cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSGPLAN_WERROR=ON -DSGPLAN_TSAN=ON -DSGPLAN_BENCHMARKS=OFF \
    -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=$sanitizer_flags" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=$sanitizer_flags" >/dev/null
}

# The sanitizers' symbolizer (llvm-14, scripts/install-deps.sh). Without it a report has no function names, and
# scripts/tsan.supp, which matches frames by name, silently matches nothing: so its absence is an error, not a
# degraded run. Prints the path for the *SAN_OPTIONS external_symbolizer_path.
sanitizer_symbolizer() {
  local path=/usr/lib/llvm-14/bin/llvm-symbolizer
  if [ ! -x "$path" ]; then
    echo "sanitizer-trees: $path is missing (Debian package llvm-14, named in scripts/install-deps.sh):" \
      "sanitizer reports would have no function names and scripts/tsan.supp would match nothing" >&2
    return 1
  fi
  echo "$path"
}
