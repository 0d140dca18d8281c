// Benchmark: Spark-DSG import (JSON parse + mapping to a ready SceneGraph). Two figures:
//   1. the shared Hydra file (../shared/data/spark-dsg/apartment_igx_dsg.json): median of RUNS imports;
//   2. a generated Hydra-like graph of PLACES places: each run imports the file in a fresh process, which
//      reports its import time and its peak RSS (file bytes included).
//   spark_dsg_import_bench [PLACES] [RUNS]          (default: 100000 5)
//   spark_dsg_import_bench --import-file FILE       (one import; prints "ms peak_rss_mb nodes")
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/support/hydra_like_graph.h"
#include "core/scene/spark_dsg_import.h"

namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;
}

// CPU time of this process (user + system), ms: less sensitive than wall time to a busy machine.
double CpuMs() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return (usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) * 1e3 +
         (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) / 1e3;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// What one import of a file costs, by phase: read the bytes, parse them to records, map them to a SceneGraph.
int ImportOnce(const std::string& path) {
  const double cpu0 = CpuMs();
  const auto t0 = Clock::now();
  std::ifstream in(path, std::ios::binary);
  std::string bytes(std::filesystem::file_size(path), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  const auto t1 = Clock::now();
  absl::StatusOr<sgplan::scene::DsgFile> file = sgplan::scene::ParseSparkDsgJson(bytes, path);
  const auto t2 = Clock::now();
  if (!file.ok()) {
    std::fprintf(stderr, "parse failed: %s\n", std::string(file.status().message()).c_str());
    return 1;
  }
  absl::StatusOr<sgplan::scene::SceneGraph> graph = sgplan::scene::BuildSceneFromDsg(*file, path, {});
  const auto t3 = Clock::now();
  if (!graph.ok()) {
    std::fprintf(stderr, "import failed: %s\n", std::string(graph.status().message()).c_str());
    return 1;
  }
  std::printf("%.3f %.1f %zu %.1f %.1f %.1f %.1f\n", Ms(t0, t3), PeakRssMb(), graph->num_nodes(), Ms(t0, t1),
              Ms(t1, t2), Ms(t2, t3), CpuMs() - cpu0);
  return 0;
}

// Runs `self --import-file path` and reads its figures.
struct ChildFigures {
  double ms = 0, rss_mb = 0, read_ms = 0, parse_ms = 0, map_ms = 0, cpu_ms = 0;
  size_t nodes = 0;
};
bool ImportInChild(const std::string& self, const std::string& path, ChildFigures* f) {
  const std::string command = "'" + self + "' --import-file '" + path + "'";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return false;
  const int read = std::fscanf(pipe, "%lf %lf %zu %lf %lf %lf %lf", &f->ms, &f->rss_mb, &f->nodes, &f->read_ms,
                               &f->parse_ms, &f->map_ms, &f->cpu_ms);
  return pclose(pipe) == 0 && read == 7;
}

void SharedFile(int runs) {
  const std::string path = std::string(SGPLAN_SHARED_DIR) + "/data/spark-dsg/apartment_igx_dsg.json";
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::printf("shared file: not found at %s (needs ../shared), skipped\n", path.c_str());
    return;
  }
  std::stringstream bytes;
  bytes << in.rdbuf();
  std::vector<double> times;
  size_t nodes = 0, dropped = 0;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = Clock::now();
    absl::StatusOr<sgplan::scene::SceneGraph> graph = sgplan::scene::ImportSparkDsg(bytes.str(), path, {});
    times.push_back(Ms(t0, Clock::now()));
    if (!graph.ok()) {
      std::printf("shared file: import failed: %s\n", std::string(graph.status().message()).c_str());
      return;
    }
    nodes = graph->num_nodes();
    dropped = graph->import_report().dropped_edges;
  }
  std::printf(
      "shared file: %zu bytes, %zu places, %zu dropped edges; import median %.2f ms (min %.2f) over %d runs"
      "  [target <= 50 ms]\n",
      bytes.str().size(), nodes, dropped, Median(times), *std::min_element(times.begin(), times.end()), runs);
}

void Generated(const std::string& self, uint64_t places, int runs) {
  sgplan::bench::HydraLikeCounts counts;
  const auto g0 = Clock::now();
  std::string json = sgplan::bench::HydraLikeGraphJson(places, 1, &counts);
  const double generate_ms = Ms(g0, Clock::now());
  const std::string path =
      (std::filesystem::temp_directory_path() / ("hydra_like_" + std::to_string(getpid()) + ".json")).string();
  {
    std::ofstream out(path, std::ios::binary);
    out << json;
  }
  std::printf(
      "generated: %llu places, %llu rooms, %llu objects, %llu agent poses, %llu edges, %.1f MB JSON"
      " (%.0f ms to generate)\n",
      static_cast<unsigned long long>(counts.places), static_cast<unsigned long long>(counts.rooms),
      static_cast<unsigned long long>(counts.objects), static_cast<unsigned long long>(counts.agents),
      static_cast<unsigned long long>(counts.edges), json.size() / 1e6, generate_ms);
  json.clear();
  json.shrink_to_fit();
  std::vector<double> times, rss, read, parse, map, cpu;
  ChildFigures f;
  for (int r = 0; r < runs; ++r) {
    if (!ImportInChild(self, path, &f)) {
      std::printf("generated: the import process failed\n");
      break;
    }
    times.push_back(f.ms);
    rss.push_back(f.rss_mb);
    read.push_back(f.read_ms);
    parse.push_back(f.parse_ms);
    map.push_back(f.map_ms);
    cpu.push_back(f.cpu_ms);
  }
  std::filesystem::remove(path);
  if (times.empty()) return;
  std::printf(
      "generated: import median %.1f ms (min %.1f) = read %.1f + parse %.1f + map %.1f ms; CPU median %.1f ms;"
      " peak RSS median %.1f MB (max %.1f) over %zu fresh processes, %zu nodes  [target <= 1000 ms, <= 200 MB]\n",
      Median(times), *std::min_element(times.begin(), times.end()), Median(read), Median(parse), Median(map),
      Median(cpu), Median(rss), *std::max_element(rss.begin(), rss.end()), times.size(), f.nodes);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--import-file") return ImportOnce(argv[2]);
  const uint64_t places = argc > 1 ? std::stoull(argv[1]) : 100000;
  const int runs = argc > 2 ? std::stoi(argv[2]) : 5;
  SharedFile(std::max(runs, 5) * 4);
  Generated(std::filesystem::canonical("/proc/self/exe").string(), places, runs);
  return 0;
}
