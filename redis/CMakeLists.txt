# redis/: one synchronised hiredis connection, shared by the LLM response cache and the workflow registry.
add_library(sgplan_redis STATIC redis_connection.cc)
add_library(sgplan::redis ALIAS sgplan_redis)
target_include_directories(sgplan_redis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_redis PUBLIC absl::status absl::statusor absl::strings absl::synchronization
                      PRIVATE PkgConfig::HIREDIS)
