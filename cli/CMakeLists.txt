# cli/: the sgplan command-line client — a gRPC client of the service (nothing of server/) and local scene and
# LTL tools over core/.
# The CLI's checked option parser (cli/cli_args.h), also what the benchmarks read their flags with.
add_library(sgplan_cli_args STATIC cli_args.cc)
add_library(sgplan::cli_args ALIAS sgplan_cli_args)
target_include_directories(sgplan_cli_args PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_cli_args PUBLIC absl::status absl::statusor absl::strings)

add_executable(sgplan
  cli_main.cc
  health_commands.cc
  local_scene.cc
  ltl_commands.cc
  plan_commands.cc
  rpc_client.cc
  scene_commands.cc
  scene_update_command.cc
  service_commands.cc)
target_include_directories(sgplan PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan PRIVATE sgplan::cli_args sgplan::proto gRPC::grpc++ absl::strings sgplan::scene)
target_link_libraries(sgplan PRIVATE sgplan::ltl)
