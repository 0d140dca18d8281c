# core/common: what every core component shares — the stop condition (cancellation + deadline) of long work, the
# status-propagation macros, a polling wait that honours the stop condition, and the huge-page allocator
# (HugeVector) of the large flat arrays of scenes, distance fields and searches.
add_library(sgplan_common INTERFACE)
add_library(sgplan::common ALIAS sgplan_common)
target_include_directories(sgplan_common INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_common INTERFACE absl::status absl::statusor absl::time)

# Bounded reading of untrusted input: YAML whose aliases cannot amplify it, and files confined to data roots.
add_library(sgplan_common_io STATIC bounded_yaml.cc confined_files.cc)
add_library(sgplan::common_io ALIAS sgplan_common_io)
target_include_directories(sgplan_common_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_common_io PUBLIC sgplan::common yaml-cpp absl::status absl::statusor absl::strings
                                              absl::cord absl::flat_hash_map)

# SHA-256 over OpenSSL, for every digest the project takes.
add_library(sgplan_common_hash STATIC sha256.cc)
add_library(sgplan::common_hash ALIAS sgplan_common_hash)
target_include_directories(sgplan_common_hash PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_common_hash PUBLIC absl::strings PRIVATE OpenSSL::Crypto)
