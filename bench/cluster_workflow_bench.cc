// Scale-out with the shared workflow registry, on the loopback cluster (scripts/cluster-up.sh: N replicas behind
// nginx, one Redis): a generated building is loaded once and a mission compiled once through nginx, then
//   - the first plan on each replica that never saw them (registry read + import + compile + precomputation)
//     against a second, warm plan on the same replica, and the replica that loaded them;
//   - P plans from C client threads through nginx: errors and latency;
//   - the same plans after the replica that served LoadScene is killed, and again after Redis is restarted.
// Usage: sgplan-cluster-bench [--replicas N] [--nodes N] [--plans P] [--clients C]
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "absl/strings/str_cat.h"
#include "bench/support/flag_values.h"
#include "bench/support/percentiles.h"
#include "core/scene/generator.h"
#include "core/scene/native_format.h"
#include "sgplan/v1/scene_planner.grpc.pb.h"
#include "tests/deploy/loopback_cluster.h"

namespace sgplan {
namespace {

namespace v1 = ::sgplan::v1;
using Clock = std::chrono::steady_clock;
constexpr int kWarmPlans = 5;

double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::shared_ptr<grpc::Channel> ChannelTo(const std::string& address) {
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_KEEPALIVE_TIME_MS, 1000);
  args.SetInt(GRPC_ARG_HTTP2_MAX_PINGS_WITHOUT_DATA, 0);
  args.SetMaxReceiveMessageSize(256 << 20);
  args.SetMaxSendMessageSize(256 << 20);
  return grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args);
}

// The replica nginx says answered a call (its x-sgplan-upstream header), "" when none.
std::string AnsweredBy(const grpc::ClientContext& context) {
  const auto& metadata = context.GetServerInitialMetadata();
  const auto it = metadata.find("x-sgplan-upstream");
  return it == metadata.end() ? "" : std::string(it->second.data(), it->second.size());
}

struct PlanResult {
  grpc::Status status;
  double ms = 0;
  double cost = 0;
  std::string replica;
};

PlanResult PlanOnce(v1::ScenePlanner::Stub& stub, const v1::PlanRequest& request) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
  const Clock::time_point start = Clock::now();
  auto reader = stub.Plan(&context, request);
  v1::PlanUpdate update, last;
  while (reader->Read(&update)) last = update;
  PlanResult result;
  result.status = reader->Finish();
  result.ms = MsSince(start);
  result.cost = last.status() == v1::OPTIMAL ? last.cost() : -1;
  result.replica = AnsweredBy(context);
  return result;
}

// `plans` plans from `clients` threads through the load balancer: the errors by code and the latencies.
void PlanThroughBalancer(const std::string& label, const std::string& lb, const v1::PlanRequest& request, int plans,
                         int clients, double optimum) {
  std::mutex mutex;
  std::vector<double> ms;
  std::map<std::string, int> errors;
  std::map<std::string, int> by_replica;
  int wrong = 0;
  std::atomic<int> next{0};
  std::vector<std::thread> threads;
  for (int c = 0; c < clients; ++c) {
    threads.emplace_back([&] {
      auto stub = v1::ScenePlanner::NewStub(ChannelTo(lb));
      while (next.fetch_add(1) < plans) {
        const PlanResult result = PlanOnce(*stub, request);
        std::lock_guard<std::mutex> lock(mutex);
        if (!result.status.ok()) {
          errors[absl::StrCat(result.status.error_code(), " ", result.status.error_message().substr(0, 60))]++;
          continue;
        }
        if (result.cost != optimum) wrong++;
        ms.push_back(result.ms);
        by_replica[result.replica]++;
      }
    });
  }
  for (std::thread& t : threads) t.join();
  int failed = 0;
  for (const auto& [what, n] : errors) failed += n;
  std::printf("%-34s %4d plans, %d clients: %d errors, %d not the optimum; %s\n", label.c_str(), plans, clients, failed,
              wrong, bench::FormatP50P99(ms, 6, /*with_max=*/true).c_str());
  for (const auto& [what, n] : errors) std::printf("    error x%d: %s\n", n, what.c_str());
  std::printf("    answered by:");
  for (const auto& [replica, n] : by_replica) std::printf(" %s x%d", replica.c_str(), n);
  std::printf("\n");
}

// Which replicas answered the one LoadScene and the one CompileMission through nginx.
struct Setup {
  std::string loader, compiler;
};

// The building loaded and a mission over two of its rooms compiled through nginx, each call timed.
bool LoadAndCompile(v1::ScenePlanner::Stub& stub, const scene::SceneGraph& building, Setup* setup) {
  v1::LoadSceneRequest load;
  load.set_scene_id("bench");
  scene::ToProto(building, load.mutable_scene());
  Clock::time_point start = Clock::now();
  grpc::ClientContext load_context;
  v1::SceneInfo info;
  grpc::Status status = stub.LoadScene(&load_context, load, &info);
  if (!status.ok()) return std::fprintf(stderr, "LoadScene: %s\n", status.error_message().c_str()), false;
  setup->loader = AnsweredBy(load_context);
  std::printf("LoadScene through nginx                 %8.1f ms (answered by %s)\n", MsSince(start),
              setup->loader.c_str());
  v1::CompileMissionRequest compile;
  compile.set_scene_id("bench");
  compile.set_mission_id("m");
  compile.set_formula(absl::StrCat("F(enter(room_", building.entity(building.rooms()[1]).id, ") & F enter(room_",
                                   building.entity(building.rooms().back()).id, "))"));
  start = Clock::now();
  grpc::ClientContext compile_context;
  v1::Mission mission;
  status = stub.CompileMission(&compile_context, compile, &mission);
  if (!status.ok()) return std::fprintf(stderr, "CompileMission: %s\n", status.error_message().c_str()), false;
  setup->compiler = AnsweredBy(compile_context);
  std::printf("CompileMission through nginx            %8.1f ms (answered by %s)\n", MsSince(start),
              setup->compiler.c_str());
  return true;
}

// The first plan on each replica, called directly, against the median of kWarmPlans more. Sets *optimum to the
// first plan's cost; false when a replica fails or finds another optimum.
bool ColdAndWarmPlans(const testing::LoopbackCluster& cluster, int replicas, const Setup& setup,
                      const v1::PlanRequest& request, double* optimum) {
  std::printf(
      "first plan on each replica (it rebuilds what it lacks from the registry, then precomputes) and the\n"
      "median of %d more (warm), called directly:\n",
      kWarmPlans);
  for (int i = 1; i <= replicas; ++i) {
    auto direct = v1::ScenePlanner::NewStub(ChannelTo(cluster.replica_address(i)));
    const PlanResult cold = PlanOnce(*direct, request);
    std::vector<double> warm_ms;
    bool same = cold.status.ok() && (*optimum < 0 || cold.cost == *optimum);
    if (*optimum < 0) *optimum = cold.cost;
    for (int k = 0; k < kWarmPlans; ++k) {
      const PlanResult warm = PlanOnce(*direct, request);
      same = same && warm.status.ok() && warm.cost == *optimum;
      warm_ms.push_back(warm.ms);
    }
    if (!same) {
      std::fprintf(stderr, "replica %d: %s\n", i, cold.status.error_message().c_str());
      return false;
    }
    const std::string address = cluster.replica_address(i);
    const std::string role = address == setup.loader && address == setup.compiler ? "loaded+compiled"
                             : address == setup.loader                            ? "loaded"
                             : address == setup.compiler                          ? "compiled"
                                                                                  : "neither";
    const double warm = bench::Median(warm_ms);
    std::printf("  replica %d (%-15s)  first %8.1f ms  warm %7.1f ms  ratio %5.1f  optimum same\n", i, role.c_str(),
                cold.ms, warm, cold.ms / warm);
  }
  return true;
}

int Run(int replicas, int nodes, int plans, int clients) {
  testing::LoopbackCluster cluster;
  if (!cluster.Start(replicas)) {
    std::fprintf(stderr, "cluster-up failed:\n%s\n", cluster.error().c_str());
    return 1;
  }
  absl::StatusOr<scene::SceneGraph> building =
      scene::GenerateBuilding(scene::GeneratorParams::ForNodeCount(nodes, 2, /*seed=*/21));
  if (!building.ok()) return 1;
  const std::string lb = cluster.load_balancer();
  auto stub = v1::ScenePlanner::NewStub(ChannelTo(lb));
  std::printf("cluster: %d replicas behind nginx, shared registry on %s; scene %zu nodes (inline)\n", replicas,
              cluster.Get("SGPLAN_CLUSTER_REDIS_URL").c_str(), building->num_nodes());
  Setup setup;
  if (!LoadAndCompile(*stub, *building, &setup)) return 1;

  v1::PlanRequest request;
  request.set_scene_id("bench");
  request.set_mission_id("m");
  request.set_start_node(0);
  double optimum = -1;
  if (!ColdAndWarmPlans(cluster, replicas, setup, request, &optimum)) return 1;
  PlanThroughBalancer("through nginx", lb, request, plans, clients, optimum);

  // The replica that served LoadScene killed, then Redis restarted: the same plans through nginx after each.
  int loader_number = 0;
  for (int i = 1; i <= replicas; ++i) {
    if (cluster.replica_address(i) == setup.loader) loader_number = i;
  }
  if (loader_number > 0) {
    kill(cluster.replica_pid(loader_number), SIGKILL);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    PlanThroughBalancer(absl::StrCat("after killing replica ", loader_number), lb, request, plans, clients, optimum);
  }
  if (!cluster.RestartRedis()) return std::fprintf(stderr, "%s\n", cluster.error().c_str()), 1;
  PlanThroughBalancer("after restarting Redis", lb, request, plans, clients, optimum);
  cluster.Stop();
  return 0;
}

}  // namespace
}  // namespace sgplan

int main(int argc, char** argv) {
  int replicas = 3, nodes = 20000, plans = 100, clients = 10;
  const std::optional<sgplan::bench::FlagValues> flags = sgplan::bench::FlagValues::Parse(
      "sgplan-cluster-bench", argc, argv, {"replicas", "nodes", "plans", "clients"}, {"help"});
  auto positive = [](int n) { return n > 0; };
  if (!flags || flags->Has("help") || !flags->GetInt("replicas", &replicas, "an integer > 0", positive) ||
      !flags->GetInt("nodes", &nodes, "an integer > 0", positive) ||
      !flags->GetInt("plans", &plans, "an integer > 0", positive) ||
      !flags->GetInt("clients", &clients, "an integer > 0", positive)) {
    std::fprintf(stderr, "usage: %s [--replicas N] [--nodes N] [--plans P] [--clients C]\n", argv[0]);
    return 2;
  }
  return sgplan::Run(replicas, nodes, plans, clients);
}
