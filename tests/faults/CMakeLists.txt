# tests/faults: fault injection against real sgplan-server processes (integration label): the LLM endpoint down,
# slow, rate limiting, answering garbage or cut off; clients that disconnect or cancel at random points; the
# response cache's SQLite file removed, locked or corrupted, Redis restarted, the server SIGKILLed.
add_library(sgplan_fault_support STATIC fault_server.cc ${PROJECT_SOURCE_DIR}/tests/support/service_client.cc)
target_include_directories(sgplan_fault_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(sgplan_fault_support PUBLIC SGPLAN_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
target_link_libraries(sgplan_fault_support PUBLIC sgplan_test_support sgplan::proto sgplan::scene gRPC::grpc++
  absl::strings)

sgplan_add_test(llm_fault_test integration SOURCES llm_fault_test.cc LIBS sgplan_fault_support sgplan_llm_test_support)
add_dependencies(llm_fault_test sgplan-server)
sgplan_add_test(stream_fault_test integration SOURCES stream_fault_test.cc LIBS sgplan_fault_support)
add_dependencies(stream_fault_test sgplan-server sgplan)
sgplan_add_test(cache_fault_test integration SOURCES cache_fault_test.cc
  LIBS sgplan_fault_support sgplan_llm_test_support sgplan_redis_test_support SQLite::SQLite3)
add_dependencies(cache_fault_test sgplan-server)

# The load generator (bench/load_soak.cc) for 5 s, so that it cannot rot: no unexpected error, RSS not checked
# (too short for a warm-up). The server's log goes to a file so that a crash or a sanitizer report in it is printed.
add_test(NAME sgplan_load_smoke COMMAND $<TARGET_FILE:sgplan-load> --duration 5 --streams 3 --cancel-fraction 0.2
  --control-rate 4 --max-rss-growth-pct 1000 --server-log ${CMAKE_CURRENT_BINARY_DIR}/sgplan_load_smoke.server.log)
set_tests_properties(sgplan_load_smoke PROPERTIES LABELS integration TIMEOUT 120)

sgplan_add_test(llm_limits_test integration SOURCES llm_limits_test.cc LIBS sgplan_fault_support sgplan_llm_test_support)
add_dependencies(llm_limits_test sgplan-server)
sgplan_add_test(request_checks_test integration SOURCES request_checks_test.cc LIBS sgplan_fault_support)
add_dependencies(request_checks_test sgplan-server)
