# bench/: benchmark executables (Release figures; see docs/benchmarks.md). Each prints its figures and ratios.

# Deployment: the latency a gRPC load-balancer hop adds (run against scripts/cluster-up.sh).
add_executable(grpc_hop_bench grpc_hop_bench.cc)
target_include_directories(grpc_hop_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(grpc_hop_bench PRIVATE sgplan::proto gRPC::grpc++)
