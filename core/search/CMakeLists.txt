# core/search: the anytime search kernel — AMRA* over an abstract SearchDomain, its heaps and queues, its flat
# per-state tables and its validated options. Knows nothing of scenes or automata.
add_library(sgplan_search STATIC amra_star.cc search_options.cc)
add_library(sgplan::search ALIAS sgplan_search)
target_include_directories(sgplan_search PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_search PUBLIC sgplan::common absl::status absl::statusor absl::strings)
