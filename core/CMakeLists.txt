# core/: the planner library — scene graph, LTL missions, planning. No gRPC, no HTTP, no global state.
# Each component is a library of its own; sgplan::core bundles them.
add_library(sgplan_core INTERFACE)
add_library(sgplan::core ALIAS sgplan_core)

add_subdirectory(common)
target_link_libraries(sgplan_core INTERFACE sgplan::common)
add_subdirectory(scene)
target_link_libraries(sgplan_core INTERFACE sgplan::scene)
add_subdirectory(ltl)
target_link_libraries(sgplan_core INTERFACE sgplan::ltl)
add_subdirectory(guide)
target_link_libraries(sgplan_core INTERFACE sgplan::guide)
add_subdirectory(search)
target_link_libraries(sgplan_core INTERFACE sgplan::search)
add_subdirectory(plan)
target_link_libraries(sgplan_core INTERFACE sgplan::plan)
add_subdirectory(render)
target_link_libraries(sgplan_core INTERFACE sgplan::render)
