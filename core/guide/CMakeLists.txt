# core/guide: the LLM guide table (room, automaton state) -> motion calls, and its llm_heuristic.yaml I/O.
add_library(sgplan_guide STATIC guide_table.cc guide_yaml.cc)
add_library(sgplan::guide ALIAS sgplan_guide)
target_include_directories(sgplan_guide PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_guide PUBLIC sgplan::common sgplan::common_io absl::status absl::statusor absl::strings absl::btree PRIVATE yaml-cpp)
