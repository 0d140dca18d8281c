sgplan_add_test(server_config_test unit SOURCES server_config_test.cc LIBS sgplan::server)
sgplan_add_test(server_process_test integration SOURCES server_process_test.cc LIBS sgplan::proto gRPC::grpc++)
add_dependencies(server_process_test sgplan-server sgplan)
