# core/plan: hierarchical product domain, h_LTL, h_LLM, the mission planner over core/search's AMRA*, Dijkstra oracle
# and path validator.
add_library(sgplan_plan STATIC
  cost_to_go_walk.cc
  automaton_table.cc
  dijkstra_oracle.cc
  forbidden_exits.cc
  euclidean_distance.cc
  distance_fields.cc
  llm_heuristic.cc
  ltl_heuristic.cc
  mission_planner.cc
  mission_progress.cc
  path_validator.cc
  product_domain.cc
  planner_config.cc
  product_graph.cc
  scene_field_cache.cc
  start_cell.cc
  start_position.cc
  unreachable_goals.cc)
add_library(sgplan::plan ALIAS sgplan_plan)
target_include_directories(sgplan_plan PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_plan PUBLIC sgplan::common sgplan::search sgplan::scene sgplan::ltl sgplan::guide
  absl::flat_hash_map absl::status absl::statusor absl::strings Eigen3::Eigen Threads::Threads)
