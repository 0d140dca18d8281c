# core/common: what every core component shares — the stop condition (cancellation + deadline) of long work.
add_library(sgplan_common INTERFACE)
add_library(sgplan::common ALIAS sgplan_common)
target_include_directories(sgplan_common INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_common INTERFACE absl::status)
