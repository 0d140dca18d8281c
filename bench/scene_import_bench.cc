// Benchmark: reference-grid import of a paper scene to a ready graph with labels (PNG decode, YAML, inflation,
// CSR graph, labeling for each mission's propositions). Prints the median of several runs and peak RSS.
//   scene_import_bench [SCENE_DIR] [ROBOT_RADIUS] [REACH] [RUNS]   (default: Benevolence 0.2 0.7 5)
#include <sys/resource.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/scene/grid_import.h"
#include "core/scene/labeling.h"
#include "core/scene/reference_building.h"

namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;
}

// Propositions of missions/<n>/ap_desc.yaml, in p1, p2, ... order.
std::vector<sgplan::scene::Proposition> MissionPropositions(const std::filesystem::path& file) {
  std::vector<sgplan::scene::Proposition> out;
  const YAML::Node root = YAML::LoadFile(file.string());
  for (int k = 1; root[absl::StrCat("p", k)]; ++k) {
    const YAML::Node p = root[absl::StrCat("p", k)];
    sgplan::scene::Proposition prop;
    prop.kind = p["type"].as<std::string>() == "kReachObject" ? sgplan::scene::PropositionKind::kReachObject
                                                              : sgplan::scene::PropositionKind::kEnterRoom;
    prop.entity_id = p["uuid"].as<uint64_t>();
    if (p["reach_distance"]) prop.reach_distance = p["reach_distance"].as<double>();
    out.push_back(prop);
  }
  return out;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : std::string(SGPLAN_SHARED_DIR) + "/data/paper-scenes/Benevolence";
  sgplan::scene::GridImportOptions options;
  options.robot_radius = argc > 2 ? std::stod(argv[2]) : 0.2;
  options.default_reach_distance = argc > 3 ? std::stod(argv[3]) : 0.7;
  const int runs = argc > 4 ? std::stoi(argv[4]) : 5;
  if (!std::filesystem::exists(dir + "/building.yaml")) {
    std::fprintf(stderr, "scene_import_bench: %s/building.yaml not found\n", dir.c_str());
    return 1;
  }
  std::vector<std::vector<sgplan::scene::Proposition>> missions;
  for (int m = 1; std::filesystem::exists(absl::StrCat(dir, "/missions/", m, "/ap_desc.yaml")); ++m) {
    missions.push_back(MissionPropositions(absl::StrCat(dir, "/missions/", m, "/ap_desc.yaml")));
  }
  std::ifstream in(dir + "/building.yaml");
  std::stringstream text;
  text << in.rdbuf();

  std::vector<double> yaml_ms, import_ms, label_ms, total_ms;
  size_t nodes = 0, edges = 0, labels = 0;
  for (int run = 0; run < runs; ++run) {
    const auto t0 = Clock::now();
    auto building = sgplan::scene::ParseReferenceBuilding(text.str(), "building.yaml");
    const auto t1 = Clock::now();
    if (!building.ok()) return std::fprintf(stderr, "%s\n", building.status().ToString().c_str()), 1;
    const auto t2 = Clock::now();
    auto graph = sgplan::scene::ImportReferenceGrid(dir, options);
    const auto t3 = Clock::now();
    if (!graph.ok()) return std::fprintf(stderr, "%s\n", graph.status().ToString().c_str()), 1;
    labels = 0;
    for (const auto& props : missions) {
      auto labeling = sgplan::scene::ComputeLabeling(*graph, props);
      if (!labeling.ok()) return std::fprintf(stderr, "%s\n", labeling.status().ToString().c_str()), 1;
      labels += labeling->num_labels();
    }
    const auto t4 = Clock::now();
    nodes = graph->num_nodes();
    edges = graph->num_edges();
    yaml_ms.push_back(Ms(t0, t1));
    import_ms.push_back(Ms(t2, t3));
    label_ms.push_back(Ms(t3, t4) / std::max<size_t>(missions.size(), 1));
    total_ms.push_back(Ms(t2, t3) + Ms(t3, t4) / std::max<size_t>(missions.size(), 1));
  }
  std::printf("scene %s (robot radius %.3f m, reach %.3f m), %d runs, medians:\n", dir.c_str(), options.robot_radius,
              options.default_reach_distance, runs);
  std::printf("  nodes %zu, directed edges %zu, missions %zu, labels over all missions %zu\n", nodes, edges,
              missions.size(), labels);
  std::printf("  yaml-cpp parse of building.yaml  %8.1f ms (included in import)\n", Median(yaml_ms));
  std::printf("  import to graph                  %8.1f ms\n", Median(import_ms));
  std::printf("  labeling, per mission            %8.1f ms\n", Median(label_ms));
  std::printf("  import + labels of one mission   %8.1f ms   (target <= 500 ms)\n", Median(total_ms));
  std::printf("  peak RSS                         %8.1f MB   (target <= 300 MB)\n", PeakRssMb());
  return 0;
}
