# bench/: benchmark executables (Release figures; see docs/benchmarks.md). Each prints its figures and ratios.
# The service benches start servers and drive them with tests/support's libraries, so bench/ is configured only
# with the test tree (the top-level CMakeLists.txt adds it after tests/).

# The benches' flags: sgplan::cli::ParseArgs with typed, range-checked values (sgplan-load, below the benchmarks,
# reads its flags with it too).
add_library(sgplan_bench_flags STATIC support/flag_values.cc)
target_include_directories(sgplan_bench_flags PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_bench_flags PUBLIC sgplan::cli_args absl::strings)

if(SGPLAN_BENCHMARKS)
  # What the service benches share: the paper-scene requests and the p50 / p99 figures they print.
  add_library(sgplan_bench_support STATIC support/paper_requests.cc support/percentiles.cc)
  target_include_directories(sgplan_bench_support PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(sgplan_bench_support PUBLIC sgplan::proto sgplan::plan sgplan_paper_mission_support
    absl::status absl::statusor absl::strings)

  # Scene graph: reference-grid import (+ labels) and generator scaling.
  add_executable(scene_import_bench scene_import_bench.cc)
  target_include_directories(scene_import_bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(scene_import_bench PRIVATE SGPLAN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  target_link_libraries(scene_import_bench PRIVATE sgplan::scene yaml-cpp absl::strings)
  # Scene graph: Spark-DSG import of the shared Hydra file and of a generated 10^5-place Hydra-like graph.
  add_executable(spark_dsg_import_bench spark_dsg_import_bench.cc support/hydra_like_graph.cc)
  target_include_directories(spark_dsg_import_bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(spark_dsg_import_bench PRIVATE SGPLAN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  target_link_libraries(spark_dsg_import_bench PRIVATE sgplan::scene absl::strings absl::str_format)
  add_executable(scene_generate_bench scene_generate_bench.cc)
  target_include_directories(scene_generate_bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(scene_generate_bench PRIVATE sgplan::scene)
  add_executable(ltl_dfa_bench ltl_dfa_bench.cc)
  target_include_directories(ltl_dfa_bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(ltl_dfa_bench PRIVATE sgplan::ltl)
  target_compile_definitions(ltl_dfa_bench PRIVATE SGPLAN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  # Deployment: the latency a gRPC load-balancer hop adds (run against scripts/cluster-up.sh).
  add_executable(grpc_hop_bench grpc_hop_bench.cc)
  target_include_directories(grpc_hop_bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(grpc_hop_bench PRIVATE sgplan_bench_flags sgplan::proto gRPC::grpc++)
  # Deployment: the whole workflow through nginx with the shared registry — cold vs warm replicas, a killed
  # replica, a restarted Redis (starts the loopback cluster itself).
  add_executable(sgplan-cluster-bench cluster_workflow_bench.cc)
  target_include_directories(sgplan-cluster-bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(sgplan-cluster-bench PRIVATE sgplan_deploy_test_support sgplan_bench_support sgplan_bench_flags
    sgplan::scene sgplan::proto gRPC::grpc++ absl::strings)
  set_target_properties(sgplan-cluster-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  add_dependencies(sgplan-cluster-bench sgplan-server sgplan)
  # Planner: paper scenes and generated buildings against the plain-Dijkstra oracle (docs/benchmarks.md, planner).
  add_executable(sgplan-bench sgplan_bench.cc)
  target_include_directories(sgplan-bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(sgplan-bench PRIVATE SGPLAN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  target_link_libraries(sgplan-bench PRIVATE sgplan_bench_flags sgplan_paper_mission_support sgplan::plan sgplan::scene
    sgplan::ltl absl::strings)
  set_target_properties(sgplan-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

  # Planner pool: a fleet's cold burst of one mission, one pool (shared tables) vs one pool per call, vs the oracle.
  add_executable(sgplan-fleet-burst-bench fleet_burst_bench.cc)
  target_include_directories(sgplan-fleet-burst-bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(sgplan-fleet-burst-bench PRIVATE sgplan::server sgplan::plan sgplan::scene sgplan::ltl
    sgplan_bench_flags absl::strings)
  set_target_properties(sgplan-fleet-burst-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  # A small burst, so that the bench cannot rot: it exits 1 on any cost that differs from the oracle.
  add_test(NAME sgplan_fleet_burst_bench_smoke COMMAND $<TARGET_FILE:sgplan-fleet-burst-bench> --nodes 20000
    --goals 3 --calls 3 --repeats 1)
  set_tests_properties(sgplan_fleet_burst_bench_smoke PROPERTIES LABELS unit TIMEOUT 120)

  # Service streaming overhead vs in-process planning, and concurrent streams (starts sgplan-server itself).
  add_executable(sgplan-stream-bench stream_bench.cc)
  target_include_directories(sgplan-stream-bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(sgplan-stream-bench PRIVATE SGPLAN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  target_link_libraries(sgplan-stream-bench PRIVATE sgplan::server sgplan_bench_support sgplan_bench_flags
    sgplan_process_support)
  add_dependencies(sgplan-stream-bench sgplan-server)

  # Replanning for a moving robot: a scene update on the way, the rest of the mission from where the robot is,
  # against a warm plan and a fresh load, checked against the oracle (docs/benchmarks.md, "Replanning").
  add_executable(sgplan-replan-bench replan_bench.cc)
  target_include_directories(sgplan-replan-bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(sgplan-replan-bench PRIVATE SGPLAN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  target_link_libraries(sgplan-replan-bench PRIVATE sgplan::server sgplan_bench_support sgplan_bench_flags)
  set_target_properties(sgplan-replan-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

  # Service: how fast a cancelled / expired plan gives back its slot and memory (starts sgplan-server itself).
  add_executable(sgplan-cancel-bench cancel_bench.cc)
  target_include_directories(sgplan-cancel-bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(sgplan-cancel-bench PRIVATE SGPLAN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  target_link_libraries(sgplan-cancel-bench PRIVATE sgplan_bench_support sgplan_bench_flags sgplan_process_support
    sgplan::proto sgplan::plan sgplan::scene gRPC::grpc++ absl::strings)
  set_target_properties(sgplan-cancel-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  add_dependencies(sgplan-cancel-bench sgplan-server)
endif()

# Load and soak generator: concurrent Plan streams + control calls + cancellations against sgplan-server, with
# latency percentiles, errors by code and the server's RSS growth (docs/benchmarks.md, "Load and soak").
add_executable(sgplan-load load_soak.cc)
target_include_directories(sgplan-load PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan-load PRIVATE sgplan_service_client_support sgplan_process_support sgplan_bench_flags)
add_dependencies(sgplan-load sgplan-server)
