# tests/: GoogleTest suites, labelled `unit` (in-process) or `integration` (real processes on loopback).
find_package(GTest REQUIRED)
include(GoogleTest)

set(SGPLAN_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared CACHE PATH "read-only shared data (paper scenes)")

add_library(sgplan_test_support STATIC support/server_process.cc support/corpus_replay.cc)
target_include_directories(sgplan_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_test_support PUBLIC GTest::gtest)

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

add_subdirectory(server)
add_subdirectory(guide)
add_subdirectory(llm)
add_subdirectory(plan)
add_subdirectory(ltl)
add_subdirectory(scene)
add_subdirectory(deploy)
add_subdirectory(fuzz)

# The tree is clang-formatted (.clang-format at the root).
add_test(NAME source_format_check COMMAND /bin/bash ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
set_tests_properties(source_format_check PROPERTIES LABELS unit)
