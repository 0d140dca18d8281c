# bench/: benchmark executables (Release figures; see docs/benchmarks.md). Each prints its figures and ratios.

add_executable(ltl_dfa_bench ltl_dfa_bench.cc)
target_include_directories(ltl_dfa_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(ltl_dfa_bench PRIVATE sgplan::ltl)
target_compile_definitions(ltl_dfa_bench PRIVATE SGPLAN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
