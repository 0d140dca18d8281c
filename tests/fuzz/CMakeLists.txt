# Fuzzing of untrusted inputs beyond LTL: native scene files, the reference-grid importer and LLM answers.
# The checks are shared by the libFuzzer targets (SGPLAN_FUZZ builds) and the corpus replay (all builds).
add_library(sgplan_input_fuzz_checks STATIC input_checks.cc)
target_include_directories(sgplan_input_fuzz_checks PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_input_fuzz_checks PUBLIC sgplan::scene sgplan::llm sgplan_scene_test_util)
sgplan_add_test(input_fuzz_regression_test unit SOURCES input_regression_test.cc LIBS sgplan_input_fuzz_checks)

if(SGPLAN_FUZZ)
  set(SGPLAN_FUZZ_SECONDS 20 CACHE STRING "seconds each fuzz target runs under ctest -L fuzz")
  set(input_fuzz_kinds scene_binary scene_json grid_yaml grid_png llm_answer)  # index = SGPLAN_FUZZ_TARGET
  foreach(target IN LISTS input_fuzz_kinds)
    list(FIND input_fuzz_kinds ${target} index)
    set(name input_fuzz_${target})
    add_executable(${name} input_fuzzer.cc)
    target_compile_definitions(${name} PRIVATE SGPLAN_FUZZ_TARGET=${index})
    target_link_libraries(${name} PRIVATE sgplan_input_fuzz_checks)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set(work ${CMAKE_CURRENT_BINARY_DIR}/fuzz-${target})
    add_test(NAME ${name}
      COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
        sh -c "mkdir -p '${work}' && cp -n '${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}'/* '${work}/' ; \
exec '$<TARGET_FILE:${name}>' -max_total_time=${SGPLAN_FUZZ_SECONDS} -max_len=65536 -timeout=10 \
-rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix='${CMAKE_CURRENT_BINARY_DIR}/crash-${target}-' '${work}'")
    set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  endforeach()
endif()
