# tests/support: what tests and benchmarks share to drive real processes. No GoogleTest here, so that the
# benchmarks (bench/) can link these too.
# Starting sgplan-server (and other servers) as child processes on free loopback ports.
add_library(sgplan_process_support STATIC server_process.cc loopback_port.cc)
target_include_directories(sgplan_process_support PUBLIC ${PROJECT_SOURCE_DIR})
# A ScenePlanner client for tests and load generators: stubs, the demo scene inline, waiting on GetStats.
add_library(sgplan_service_client_support STATIC service_client.cc)
target_include_directories(sgplan_service_client_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_service_client_support PUBLIC sgplan::proto sgplan::scene gRPC::grpc++)
# The paper's published scenes and missions (../shared/data/paper-scenes) as planner inputs, with the exact results:
# for the plan and server tests and the planner benchmarks.
add_library(sgplan_paper_mission_support STATIC paper_mission.cc)
target_include_directories(sgplan_paper_mission_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_paper_mission_support PUBLIC sgplan::plan yaml-cpp protobuf::libprotobuf absl::strings)
# The same scenes and missions as LLM client inputs (SceneContext, the recorded GPT-4 files): for the LLM tests.
add_library(sgplan_paper_llm_support STATIC paper_llm_inputs.cc)
target_include_directories(sgplan_paper_llm_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(sgplan_paper_llm_support PRIVATE SGPLAN_SHARED_DIR="${SGPLAN_SHARED_DIR}")
target_link_libraries(sgplan_paper_llm_support PUBLIC sgplan::llm yaml-cpp absl::strings absl::flat_hash_map)
