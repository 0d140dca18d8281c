# tests/ltl: parsers, LTLf semantics, DFA construction and minimality, HOA, paper missions, remaining mission.
add_library(sgplan_ltl_test_support STATIC ltlf_reference.cc)
target_include_directories(sgplan_ltl_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_ltl_test_support PUBLIC sgplan::ltl)

sgplan_add_test(ltl_syntax_test unit SOURCES syntax_test.cc LIBS sgplan::ltl GTest::gmock)
sgplan_add_test(ltl_semantics_test unit SOURCES ltlf_semantics_test.cc LIBS sgplan_ltl_test_support)
sgplan_add_test(ltl_random_formula_property_test unit SOURCES random_formula_property_test.cc
  LIBS sgplan_ltl_test_support)
sgplan_add_test(ltl_paper_missions_test unit SOURCES paper_missions_test.cc LIBS sgplan::ltl)
sgplan_add_test(ltl_hoa_test unit SOURCES hoa_test.cc LIBS sgplan::ltl GTest::gmock)
sgplan_add_test(ltl_dfa_contract_test unit SOURCES dfa_contract_test.cc LIBS sgplan::ltl GTest::gmock)
sgplan_add_test(ltl_remaining_mission_test unit SOURCES remaining_mission_test.cc LIBS sgplan::ltl)
sgplan_add_test(ltl_atom_binding_test unit SOURCES atom_binding_test.cc LIBS sgplan::ltl GTest::gmock)
