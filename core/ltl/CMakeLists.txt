# core/ltl: missions as LTLf formulas — parsers, printers, classification, LTLf -> minimal DFA, HOA, remaining
# mission. Depends on Abseil, and nlohmann-json for the automaton's JSON export.
find_package(nlohmann_json 3 REQUIRED)
add_library(sgplan_ltl STATIC
  atom_binding.cc
  classify.cc
  dfa.cc
  dfa_equivalence.cc
  dfa_export.cc
  formula.cc
  hoa.cc
  infix_parser.cc
  ltlf_to_dfa.cc
  minimize.cc
  mission.cc
  prefix_parser.cc
  printers.cc
  remaining_mission.cc
  syntax_tokens.cc
  word.cc)
add_library(sgplan::ltl ALIAS sgplan_ltl)
target_include_directories(sgplan_ltl PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_ltl PUBLIC
  sgplan::common absl::status absl::statusor absl::strings absl::str_format absl::flat_hash_map absl::node_hash_map
  absl::flat_hash_set absl::span
  PRIVATE nlohmann_json::nlohmann_json)
