// Benchmark: procedural building generation from 10^3 to 10^7 nodes (or MAX_NODES): time, graph memory and
// memory per node and per directed edge.
//   scene_generate_bench [MAX_NODES] [FLOORS]   (default 1e7, 2)
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "core/scene/generator.h"

int main(int argc, char** argv) {
  const double max_nodes = argc > 1 ? std::stod(argv[1]) : 1e7;
  const int floors = argc > 2 ? std::stoi(argv[2]) : 2;
  std::printf("%10s %12s %12s %8s %7s %10s %10s %10s %10s\n", "target", "nodes", "edges", "entities", "floors",
              "time_ms", "graph_MB", "B/node", "B/edge");
  for (double target = 1e3; target <= max_nodes * 1.0001; target *= 10) {
    const auto params = sgplan::scene::GeneratorParams::ForNodeCount(static_cast<uint64_t>(target), floors, 7);
    const auto t0 = std::chrono::steady_clock::now();
    auto graph = sgplan::scene::GenerateBuilding(params);
    const auto t1 = std::chrono::steady_clock::now();
    if (!graph.ok()) return std::fprintf(stderr, "%s\n", graph.status().ToString().c_str()), 1;
    const double ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    const size_t n = graph->num_nodes(), m = graph->num_edges();
    // Per node: position, floor, room, CSR offset, grid cell; per edge: target + cost.
    const double per_edge = sizeof(uint32_t) + sizeof(double);
    const double total = static_cast<double>(graph->MemoryBytes());
    std::printf("%10.0f %12zu %12zu %8zu %7d %10.1f %10.1f %10.1f %10.1f\n", target, n, m, graph->num_entities(),
                floors, ms, total / 1e6, (total - per_edge * m) / n, per_edge);
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("peak RSS %.1f MB\n", usage.ru_maxrss / 1024.0);
  return 0;
}
