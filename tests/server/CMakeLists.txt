sgplan_add_test(server_config_test unit SOURCES server_config_test.cc LIBS sgplan::server)
sgplan_add_test(data_roots_test unit SOURCES data_roots_test.cc LIBS sgplan::server)
sgplan_add_test(admission_test unit SOURCES admission_test.cc LIBS sgplan::server)
sgplan_add_test(plan_budget_test unit SOURCES plan_budget_test.cc LIBS sgplan::server)
sgplan_add_test(grpc_status_test unit SOURCES grpc_status_test.cc LIBS sgplan::server)
sgplan_add_test(plan_update_json_test unit SOURCES plan_update_json_test.cc LIBS sgplan::server)
sgplan_add_test(server_process_test integration SOURCES server_process_test.cc LIBS sgplan::proto gRPC::grpc++)
add_dependencies(server_process_test sgplan-server sgplan)

# Integration tests of the ScenePlanner RPCs against real sgplan-server processes.
add_library(sgplan_service_test_support STATIC ${PROJECT_SOURCE_DIR}/tests/support/service_client.cc)
target_include_directories(sgplan_service_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_service_test_support PUBLIC sgplan::proto sgplan::scene gRPC::grpc++)
foreach(topic scene plan progress scene_update limits spark_dsg)
  sgplan_add_test(service_${topic}_test integration SOURCES service_${topic}_test.cc
    LIBS sgplan_service_test_support sgplan_paper_mission_support sgplan::core GTest::gmock)
  add_dependencies(service_${topic}_test sgplan-server)
endforeach()
add_dependencies(service_spark_dsg_test sgplan)
add_dependencies(service_scene_update_test sgplan)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
sgplan_add_test(http_door_test integration SOURCES http_door_test.cc
  LIBS sgplan_service_test_support sgplan::proto GTest::gmock PkgConfig::HTTPLIB OpenSSL::SSL)
add_dependencies(http_door_test sgplan-server)
sgplan_add_test(llm_rpcs_test integration SOURCES llm_rpcs_test.cc
  LIBS sgplan::proto sgplan::core gRPC::grpc++ sgplan_llm_test_support sgplan_paper_llm_support)
add_dependencies(llm_rpcs_test sgplan-server sgplan)
sgplan_add_test(auth_tokens_test unit SOURCES auth_tokens_test.cc LIBS sgplan::server)
sgplan_add_test(forwarded_peer_test unit SOURCES forwarded_peer_test.cc LIBS sgplan::server)
sgplan_add_test(security_test integration SOURCES security_test.cc LIBS sgplan::proto gRPC::grpc++)
add_dependencies(security_test sgplan-server sgplan)
sgplan_add_test(limits_test integration SOURCES limits_test.cc
  LIBS sgplan::proto sgplan::core gRPC::grpc++ sgplan_service_test_support)
add_dependencies(limits_test sgplan-server sgplan)
sgplan_add_test(hostile_requests_test integration SOURCES hostile_requests_test.cc
  LIBS sgplan_service_test_support sgplan_scene_test_util absl::strings)
add_dependencies(hostile_requests_test sgplan-server)
sgplan_add_test(offload_stop_test integration SOURCES offload_stop_test.cc
  LIBS sgplan_service_test_support sgplan::core GTest::gmock)
add_dependencies(offload_stop_test sgplan-server)
sgplan_add_test(planner_eviction_test integration SOURCES planner_eviction_test.cc
  LIBS sgplan_service_test_support sgplan::core GTest::gmock)
add_dependencies(planner_eviction_test sgplan-server)
sgplan_add_test(planner_memory_test unit SOURCES planner_memory_test.cc LIBS sgplan::server)
sgplan_add_test(inherited_bounds_memory_test unit SOURCES inherited_bounds_memory_test.cc LIBS sgplan::server sgplan::core)
sgplan_add_test(shared_tables_test unit SOURCES shared_tables_test.cc LIBS sgplan::server sgplan::core)
sgplan_add_test(scene_registry_test unit SOURCES scene_registry_test.cc LIBS sgplan::server sgplan::scene)
sgplan_add_test(redis_registry_test unit SOURCES redis_registry_test.cc
  LIBS sgplan::server sgplan_redis_test_support PkgConfig::HIREDIS)
sgplan_add_test(shared_registry_test integration SOURCES shared_registry_test.cc
  LIBS sgplan_service_test_support sgplan::core sgplan_redis_test_support GTest::gmock)
add_dependencies(shared_registry_test sgplan-server)
sgplan_add_test(service_scene_map_test integration SOURCES service_scene_map_test.cc
  LIBS sgplan_service_test_support sgplan::core GTest::gmock PkgConfig::HTTPLIB)
add_dependencies(service_scene_map_test sgplan-server)
