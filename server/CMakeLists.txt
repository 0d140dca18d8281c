# server/: process concerns over core/ and llm_client/ — the gRPC service and its executable.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# The plan viewer's static files, compiled in (cmake/embed_files.cmake): the binary serves them with nothing beside it.
set(SGPLAN_VIEWER_FILES ${CMAKE_CURRENT_SOURCE_DIR}/viewer/index.html ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.js
  ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.css)
string(REPLACE ";" "," SGPLAN_VIEWER_FILE_LIST "${SGPLAN_VIEWER_FILES}")
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/viewer_files_data.cc
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/viewer_files_data.cc -DFILES=${SGPLAN_VIEWER_FILE_LIST}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${SGPLAN_VIEWER_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "embedding the viewer's files"
  VERBATIM)
add_library(sgplan_server_lib STATIC
  admission.cc
  call_cancellation.cc
  client_quota.cc
  data_roots.cc
  enum_fields.cc
  grpc_status.cc
  guide_import.cc
  http_connection_pool.cc
  http_door.cc
  https_credentials.cc
  forwarded_peer.cc
  http_json_api.cc
  http_plan_events.cc
  plan_update_json.cc
  waypoint_json_cache.cc
  llm_rpcs.cc
  llm_service_state.cc
  log.cc
  malloc_settings.cc
  metrics.cc
  path_rpcs.cc
  plan_budget.cc
  plan_call.cc
  plan_wire.cc
  plan_rpcs.cc
  planner_memory.cc
  prometheus_text.cc
  redis_registry.cc
  registry_rpcs.cc
  replica_generations.cc
  plan_stream.cc
  mission_rpcs.cc
  mission_walks.cc
  mission_store.cc
  scene_registry.cc
  scene_changes.cc
  random_ids.cc
  scene_rpcs.cc
  scene_map_rpcs.cc
  scene_update_rpcs.cc
  scene_versions.cc
  scene_sources.cc
  server_config.cc
  server_runner.cc
  auth_credentials.cc
  auth_tokens.cc
  request_limits.cc
  rpc_log.cc
  tls_credentials.cc
  viewer_files.cc
  ${CMAKE_CURRENT_BINARY_DIR}/viewer_files_data.cc
  worker_pool.cc)
add_library(sgplan::server ALIAS sgplan_server_lib)
target_include_directories(sgplan_server_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_server_lib PUBLIC
  sgplan::core sgplan::common_hash sgplan::llm sgplan::redis sgplan::proto gRPC::grpc++ gRPC::grpc++_reflection OpenSSL::Crypto
  OpenSSL::SSL PkgConfig::HTTPLIB
  absl::status absl::statusor absl::strings absl::str_format absl::synchronization absl::time)

add_executable(sgplan-server server_main.cc)
target_link_libraries(sgplan-server PRIVATE sgplan::server)
