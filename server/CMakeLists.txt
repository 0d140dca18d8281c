# server/: process concerns over core/ and llm_client/ — the gRPC service, its executable and the CLI.
add_library(sgplan_server_lib STATIC
  log.cc
  server_config.cc
  server_runner.cc)
add_library(sgplan::server ALIAS sgplan_server_lib)
target_include_directories(sgplan_server_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_server_lib PUBLIC
  sgplan::proto gRPC::grpc++ gRPC::grpc++_reflection
  absl::status absl::statusor absl::strings absl::str_format absl::time)

add_executable(sgplan-server server_main.cc)
target_link_libraries(sgplan-server PRIVATE sgplan::server)

add_executable(sgplan
  cli/cli_main.cc
  cli/health_commands.cc
  cli/ltl_commands.cc)
target_include_directories(sgplan PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan PRIVATE sgplan::proto gRPC::grpc++ absl::strings)
target_link_libraries(sgplan PRIVATE sgplan::ltl)
