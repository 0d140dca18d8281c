# tests/ltl: parsers, LTLf semantics, DFA construction and minimality, HOA, paper missions, remaining mission.
find_package(nlohmann_json 3 REQUIRED)
add_library(sgplan_ltl_test_support STATIC ltlf_reference.cc)
target_include_directories(sgplan_ltl_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_ltl_test_support PUBLIC sgplan::ltl)

sgplan_add_test(ltl_syntax_test unit SOURCES syntax_test.cc LIBS sgplan::ltl GTest::gmock)
sgplan_add_test(ltl_spot_lexing_test unit SOURCES spot_lexing_test.cc LIBS sgplan::ltl GTest::gmock)
sgplan_add_test(ltl_semantics_test unit SOURCES ltlf_semantics_test.cc LIBS sgplan_ltl_test_support)
sgplan_add_test(ltl_random_formula_property_test unit SOURCES random_formula_property_test.cc
  LIBS sgplan_ltl_test_support)
sgplan_add_test(ltl_paper_missions_test unit SOURCES paper_missions_test.cc LIBS sgplan::ltl)
sgplan_add_test(ltl_hoa_test unit SOURCES hoa_test.cc LIBS sgplan::ltl GTest::gmock nlohmann_json::nlohmann_json)
sgplan_add_test(ltl_dfa_contract_test unit SOURCES dfa_contract_test.cc LIBS sgplan::ltl GTest::gmock)
sgplan_add_test(ltl_remaining_mission_test unit SOURCES remaining_mission_test.cc LIBS sgplan::ltl)
sgplan_add_test(ltl_atom_binding_test unit SOURCES atom_binding_test.cc LIBS sgplan::ltl GTest::gmock)

# Fuzzing: the checks are shared by the libFuzzer targets (fuzz builds) and the replay of saved inputs (all builds).
add_library(sgplan_ltl_fuzz_checks STATIC fuzz/fuzz_checks.cc)
target_include_directories(sgplan_ltl_fuzz_checks PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_ltl_fuzz_checks PUBLIC sgplan::ltl)
sgplan_add_test(ltl_fuzz_regression_test unit SOURCES fuzz_regression_test.cc LIBS sgplan_ltl_fuzz_checks)

if(SGPLAN_FUZZ)
  set(fuzz_kinds infix spot_prefix word_prefix hoa)  # index = SGPLAN_FUZZ_TARGET
  foreach(target IN LISTS fuzz_kinds)
    list(FIND fuzz_kinds ${target} index)
    set(name ltl_fuzz_${target})
    add_executable(${name} fuzz/ltl_fuzzer.cc)
    target_compile_definitions(${name} PRIVATE SGPLAN_FUZZ_TARGET=${index})
    target_link_libraries(${name} PRIVATE sgplan_ltl_fuzz_checks)
    sgplan_fuzz_coverage(${name})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    sgplan_add_fuzz_run(${target} ${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${target} 4096)
  endforeach()
endif()

sgplan_add_test(ltl_cli_test integration SOURCES ltl_cli_test.cc LIBS GTest::gmock nlohmann_json::nlohmann_json)
add_dependencies(ltl_cli_test sgplan)
sgplan_add_test(ltl_construction_interrupt_test unit SOURCES construction_interrupt_test.cc
  LIBS sgplan::ltl GTest::gmock)
