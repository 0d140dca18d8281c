# tests/: GoogleTest suites, labelled `unit` (in-process) or `integration` (real processes on loopback).
find_package(GTest REQUIRED)
include(GoogleTest)

set(SGPLAN_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared CACHE PATH "read-only shared data (paper scenes)")

add_subdirectory(support)
add_library(sgplan_test_support STATIC support/corpus_replay.cc support/hostile_inputs.cc)
target_include_directories(sgplan_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_test_support PUBLIC GTest::gtest sgplan_process_support)

# sgplan_add_test(NAME LABEL SOURCES... [LIBS ...])
function(sgplan_add_test name label)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE GTest::gtest_main sgplan_test_support ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE
    SGPLAN_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
    SGPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SGPLAN_SHARED_DIR="${SGPLAN_SHARED_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

# sgplan_add_fuzz_run(NAME TARGET CORPUS MAX_LEN): a bounded libFuzzer run of TARGET (ctest label `fuzz`) on a
# scratch copy of the CORPUS seeds; crashes land in the build dir as crash-NAME-*. With SGPLAN_FUZZ_RUNS > 0 the
# run is that many inputs from seed 1 (deterministic, for the test command); otherwise SGPLAN_FUZZ_SECONDS long.
if(SGPLAN_FUZZ)
  set(SGPLAN_FUZZ_SECONDS 20 CACHE STRING "seconds each fuzz target runs under ctest -L fuzz")
  set(SGPLAN_FUZZ_RUNS 0 CACHE STRING "inputs each fuzz target runs from seed 1 (0: time-bounded instead)")
endif()
function(sgplan_add_fuzz_run name target corpus max_len)
  if(SGPLAN_FUZZ_RUNS GREATER 0)
    set(bound "-runs=${SGPLAN_FUZZ_RUNS} -seed=1")
  else()
    set(bound "-max_total_time=${SGPLAN_FUZZ_SECONDS}")
  endif()
  set(work ${CMAKE_CURRENT_BINARY_DIR}/fuzz-${name})
  add_test(NAME ${target}
    COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
      sh -c "rm -rf '${work}' && mkdir -p '${work}' && cp '${corpus}'/* '${work}/' && \
{ cp '${work}-extra'/* '${work}/' 2>/dev/null || true; } && \
exec '$<TARGET_FILE:${target}>' ${bound} -max_len=${max_len} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
-artifact_prefix='${CMAKE_CURRENT_BINARY_DIR}/crash-${name}-' '${work}'")
  set_tests_properties(${target} PROPERTIES LABELS fuzz TIMEOUT 600)
endfunction()

add_subdirectory(common)
add_subdirectory(server)
add_subdirectory(guide)
add_subdirectory(llm)
add_subdirectory(search)
add_subdirectory(plan)
add_subdirectory(ltl)
add_subdirectory(scene)
add_subdirectory(render)
add_subdirectory(deploy)
add_subdirectory(fuzz)
add_subdirectory(faults)
add_subdirectory(python_client)
add_subdirectory(viewer)

# The tree is clang-formatted (.clang-format at the root).
add_test(NAME source_format_check COMMAND /bin/bash ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
set_tests_properties(source_format_check PROPERTIES LABELS unit)

# install-deps.sh names every package the tree's Python imports and CMake lookups need (and the check catches
# a package it stops naming).
add_test(NAME package_list_check COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check-packages.py)
add_test(NAME package_list_check_test COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/tools/check_packages_test.py -v)
set_tests_properties(package_list_check package_list_check_test PROPERTIES LABELS unit
  ENVIRONMENT SGPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR})
