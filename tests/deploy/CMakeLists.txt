# tests/deploy: the scale-out topology on loopback (scripts/cluster-*.sh) and, under the separate `container`
# label, the container image built and run with podman (scripts/container-test.sh; slow, not in the default run).
add_library(sgplan_deploy_test_support STATIC loopback_cluster.cc)
target_include_directories(sgplan_deploy_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_deploy_test_support PUBLIC sgplan_test_support)
target_compile_definitions(sgplan_deploy_test_support PRIVATE
  SGPLAN_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  SGPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

sgplan_add_test(cluster_test integration SOURCES cluster_test.cc
  LIBS sgplan_deploy_test_support sgplan::proto sgplan::scene gRPC::grpc++)
add_dependencies(cluster_test sgplan-server sgplan)

add_test(NAME container_image_test COMMAND /bin/bash ${PROJECT_SOURCE_DIR}/scripts/container-test.sh)
set_tests_properties(container_image_test PROPERTIES LABELS container TIMEOUT 5400)

sgplan_add_test(deployment_manifests_test integration SOURCES deployment_manifests_test.cc
  LIBS sgplan_deploy_test_support yaml-cpp)
add_dependencies(deployment_manifests_test sgplan-server)
