// sgplan-stream-bench: what the service costs on top of the planner. (1) Streaming overhead: one paper mission
// from one start planned to the optimum in this process (MissionPlanner::Plan on a warm planner) and through a
// real sgplan-server's Plan stream (warm planner pool), median time to the optimum both ways and their ratio.
// (2) Concurrency: N simultaneous Plan streams of the demo missions on the demo scene: throughput and p50/p99
// time to the first and to the optimal solution, as a client sees them.
//   sgplan-stream-bench [--shared DIR] [--scene Allensville] [--mission 1] [--start 0] [--repeats 5]
//                       [--streams 64] [--max-plans 0] [--server-bin PATH] [--local-thread]
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "absl/strings/str_cat.h"
#include "bench/support/flag_values.h"
#include "bench/support/paper_requests.h"
#include "bench/support/percentiles.h"
#include "core/plan/mission_planner.h"
#include "core/plan/start_cell.h"
#include "core/scene/generator.h"
#include "core/scene/grid_import.h"
#include "core/scene/native_format.h"
#include "server/mission_store.h"
#include "server/scene_registry.h"
#include "sgplan/v1/scene_planner.grpc.pb.h"
#include "tests/support/paper_mission.h"
#include "tests/support/server_process.h"

namespace {

namespace v1 = ::sgplan::v1;
using ::sgplan::bench::FormatP50P99;
using ::sgplan::bench::Median;
using ::sgplan::bench::Percentile;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string shared = SGPLAN_SHARED_DIR;
  std::string scene = "Allensville";
  int mission = 1;
  int start = 0;
  int repeats = 5;
  int streams = 64;
  int max_plans = 0;
  std::string server_bin;
  bool local_thread = false;  // plan in process on a fresh thread per run (as the server does) instead of main
};

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

std::unique_ptr<v1::ScenePlanner::Stub> NewStub(const std::string& address) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(256 << 20);
  args.SetInt("grpc.use_local_subchannel_pool", 1);  // one connection per stub, like independent clients
  return v1::ScenePlanner::NewStub(grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args));
}

bool Check(const grpc::Status& status, const char* what) {
  if (status.ok()) return true;
  std::fprintf(stderr, "sgplan-stream-bench: %s: %s: %s\n", what, std::to_string(status.error_code()).c_str(),
               status.error_message().c_str());
  return false;
}

struct StreamTimes {
  bool ok = false;
  double first_s = 0;    // first update received
  double optimal_s = 0;  // OPTIMAL update received
  double cost = 0;
  double server_search_s = 0;
  int updates = 0;
};

StreamTimes TimedPlan(v1::ScenePlanner::Stub& stub, const v1::PlanRequest& request) {
  StreamTimes times;
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::minutes(10));
  const auto start = Clock::now();
  auto reader = stub.Plan(&context, request);
  v1::PlanUpdate update;
  while (reader->Read(&update)) {
    const double at = Seconds(Clock::now() - start);
    if (times.updates++ == 0) times.first_s = at;
    if (update.status() == v1::OPTIMAL) {
      times.optimal_s = at;
      times.cost = update.cost();
      times.server_search_s = update.search_s();
    }
  }
  times.ok = Check(reader->Finish(), "Plan") && times.optimal_s > 0;
  return times;
}

// The in-process side of part 1: the paper scene imported, the mission compiled as the server does, and a planner
// on it (warmed by the first run).
struct LocalPlanner {
  std::shared_ptr<const sgplan::scene::SceneGraph> graph;
  std::shared_ptr<const sgplan::server::MissionEntry> mission;
  sgplan::scene::NodeIndex start_node = 0;
  std::unique_ptr<sgplan::plan::MissionPlanner> planner;
};

// False, with the reason on stderr, when the scene, the mission, the start or the planner fails.
bool MakeLocalPlanner(const Options& o, const sgplan::bench::PaperRequests& paper, LocalPlanner* out) {
  namespace plan = ::sgplan::plan;
  namespace scene = ::sgplan::scene;
  namespace server = ::sgplan::server;
  const plan::PaperRadii radii = plan::PaperRadiiFor(o.scene);
  scene::GridImportOptions grid;
  grid.robot_radius = radii.robot_radius;
  grid.default_reach_distance = radii.reach_distance;
  absl::StatusOr<scene::SceneGraph> graph = scene::ImportReferenceGrid(paper.scene_dir, grid);
  if (!graph.ok()) {
    std::fprintf(stderr, "sgplan-stream-bench: %s\n", std::string(graph.status().message()).c_str());
    return false;
  }
  const auto cell = paper.start_cell;
  server::SceneEntry entry;
  entry.scene_id = o.scene;
  entry.graph = std::make_shared<const scene::SceneGraph>(*std::move(graph));
  server::MissionSpec spec;
  spec.field = "formula";
  spec.formula = paper.mission.spot_formula;
  spec.syntax = sgplan::ltl::Syntax::kSpotPrefix;
  for (size_t i = 0; i < paper.mission.aliases.size(); ++i) {
    spec.aliases[paper.mission.aliases[i]] = paper.mission.propositions[i];
  }
  absl::StatusOr<std::shared_ptr<server::MissionEntry>> mission = server::CompileMissionForScene(entry, spec);
  if (!mission.ok()) {
    std::fprintf(stderr, "sgplan-stream-bench: %s\n", std::string(mission.status().message()).c_str());
    return false;
  }
  absl::StatusOr<scene::NodeIndex> start_node = plan::ResolveStartCell(*entry.graph, cell[0], cell[1], cell[2]);
  auto planner = plan::MissionPlanner::Create(*entry.graph, (*mission)->labeling, (*mission)->propositions,
                                              (*mission)->dfa, nullptr);
  if (!start_node.ok() || !planner.ok()) {
    std::fprintf(stderr, "sgplan-stream-bench: start or planner: %s %s\n", start_node.status().ToString().c_str(),
                 planner.status().ToString().c_str());
    return false;
  }
  out->graph = entry.graph;
  out->mission = *std::move(mission);
  out->start_node = *start_node;
  out->planner = *std::move(planner);
  return true;
}

// The paper scene loaded and its mission compiled on the server.
bool LoadPaperScene(v1::ScenePlanner::Stub& stub, const sgplan::bench::PaperRequests& paper) {
  {
    grpc::ClientContext context;
    v1::SceneInfo info;
    if (!Check(stub.LoadScene(&context, paper.load, &info), "LoadScene")) return false;
  }
  grpc::ClientContext context;
  v1::Mission reply;
  return Check(stub.CompileMission(&context, paper.compile, &reply), "CompileMission");
}

// Part 1's warm runs both ways: times in seconds, the optima, the service's last update count.
struct OverheadRuns {
  std::vector<double> local_s, service_s, server_search_s, stream_cost_s;
  double local_cost = 0, service_cost = 0;
  int updates = 0;
};

// Interleaved (in process, then through the service) so that load from other processes hits both alike.
bool TimeOverheadRuns(const Options& o, LocalPlanner& local, v1::ScenePlanner::Stub& stub,
                      const v1::PlanRequest& request, OverheadRuns* runs) {
  namespace plan = ::sgplan::plan;
  namespace search = ::sgplan::search;
  for (int i = 0; i <= o.repeats; ++i) {  // run 0 warms the lazy distance fields and the server's pool
    plan::PlanOptions options;
    absl::StatusOr<plan::PlanOutcome> outcome = absl::UnknownError("not run");
    double s = 0;
    auto run_local = [&] {
      const auto t0 = Clock::now();
      outcome = local.planner->Plan(local.start_node, options, {});
      s = Seconds(Clock::now() - t0);
    };
    if (o.local_thread) {
      std::thread(run_local).join();
    } else {
      run_local();
    }
    if (!outcome.ok() || outcome->status != search::SearchStatus::kOptimal) {
      std::fprintf(stderr, "sgplan-stream-bench: in-process plan did not reach the optimum\n");
      return false;
    }
    runs->local_cost = outcome->best.cost;
    const StreamTimes t = TimedPlan(stub, request);
    if (!t.ok) return false;
    runs->service_cost = t.cost;
    runs->updates = t.updates;
    if (i > 0) {
      runs->local_s.push_back(s);
      runs->service_s.push_back(t.optimal_s);
      runs->server_search_s.push_back(t.server_search_s);
      runs->stream_cost_s.push_back(t.optimal_s - t.server_search_s);
    }
  }
  return true;
}

// Part 1's figures. False when the two optima differ.
bool PrintOverhead(const Options& o, const std::array<int32_t, 3>& cell, const OverheadRuns& runs) {
  const double local = Median(runs.local_s), remote = Median(runs.service_s);
  std::printf("streaming overhead: %s mission %d start %d (cell %d,%d,%d), config ALL, median of %d warm runs\n",
              o.scene.c_str(), o.mission, o.start, cell[0], cell[1], cell[2], o.repeats);
  std::printf("  in-process  MissionPlanner::Plan  %8.1f ms to optimum  cost %.6f\n", 1e3 * local, runs.local_cost);
  std::printf(
      "  service     Plan stream (client)  %8.1f ms to optimum  cost %.6f  (%d updates; server search %.1f ms)\n",
      1e3 * remote, runs.service_cost, runs.updates, 1e3 * Median(runs.server_search_s));
  std::printf("  fastest run: in-process %.1f ms, service %.1f ms\n", 1e3 * Percentile(runs.local_s, 0),
              1e3 * Percentile(runs.service_s, 0));
  // The planner's own time varies with the machine's load; what the service adds on top of its search in the
  // same run (request, admission, planner lease, wire conversion, streaming) is the stable figure.
  std::printf("  service cost on top of the server's search: median %.1f ms = %.2f%% of the in-process time\n",
              1e3 * Median(runs.stream_cost_s), 100.0 * Median(runs.stream_cost_s) / local);
  std::printf("  ratio service / in-process (medians): %.3f  (overhead %+.1f%%, %+.1f ms)\n", remote / local,
              100.0 * (remote / local - 1.0), 1e3 * (remote - local));
  if (std::abs(runs.service_cost - runs.local_cost) > 1e-6 * runs.local_cost) {
    std::fprintf(stderr, "sgplan-stream-bench: the two optima differ\n");
    return false;
  }
  return true;
}

// Part 1. Returns false on any failure.
bool StreamingOverhead(const Options& o, const std::string& server_bin) {
  absl::StatusOr<sgplan::bench::PaperRequests> paper =
      sgplan::bench::MakePaperRequests(o.shared, o.scene, o.mission, o.start, "paper", "m");
  if (absl::IsNotFound(paper.status())) {
    std::printf("streaming overhead: skipped, %s\n", std::string(paper.status().message()).c_str());
    return true;
  }
  if (!paper.ok()) {
    std::fprintf(stderr, "sgplan-stream-bench: %s\n", std::string(paper.status().message()).c_str());
    return false;
  }
  // In process: the same compilation the server does, then a warm planner.
  LocalPlanner local;
  if (!MakeLocalPlanner(o, *paper, &local)) return false;
  // Through the service.
  sgplan::testing::ServerProcess process(server_bin, {"--data-root", paper->data_root});
  if (!process.Start()) {
    std::fprintf(stderr, "sgplan-stream-bench: the server did not start:\n%s\n", process.output().c_str());
    return false;
  }
  auto stub = NewStub(process.address());
  if (!LoadPaperScene(*stub, *paper)) return false;
  OverheadRuns runs;
  if (!TimeOverheadRuns(o, local, *stub, paper->plan, &runs)) return false;
  process.Stop(SIGTERM, std::chrono::seconds(5));
  return PrintOverhead(o, paper->start_cell, runs);
}

// Part 2.
bool ConcurrentStreams(const Options& o, const std::string& server_bin) {
  // All streams come from this process (one client address): the per-client limit would refuse most of them.
  std::vector<std::string> args = {"--max-queued-plans", std::to_string(o.streams), "--max-plans-per-client", "0"};
  if (o.max_plans > 0) {
    args.push_back("--max-plans");
    args.push_back(std::to_string(o.max_plans));
  }
  sgplan::testing::ServerProcess process(server_bin, args);
  if (!process.Start()) {
    std::fprintf(stderr, "sgplan-stream-bench: the server did not start:\n%s\n", process.output().c_str());
    return false;
  }
  auto stub = NewStub(process.address());
  absl::StatusOr<sgplan::scene::SceneGraph> demo = sgplan::scene::DemoScene();
  if (!demo.ok()) return false;
  {
    grpc::ClientContext context;
    v1::LoadSceneRequest load;
    load.set_scene_id("demo");
    sgplan::scene::ToProto(*demo, load.mutable_scene());
    v1::SceneInfo info;
    if (!Check(stub->LoadScene(&context, load, &info), "LoadScene")) return false;
  }
  struct Mission {
    const char* formula;
    uint64_t start;
  };
  const Mission missions[] = {{"F(enter(room_20) & F reach(object_32))", 0},
                              {"F reach(object_14) & G !enter(room_6)", 9000},
                              {"F reach(object_36) & F reach(object_26) & G !enter(room_33)", 100}};
  for (int m = 0; m < 3; ++m) {
    grpc::ClientContext context;
    v1::CompileMissionRequest compile;
    compile.set_scene_id("demo");
    compile.set_mission_id(absl::StrCat("demo-", m));
    compile.set_formula(missions[m].formula);
    v1::Mission reply;
    if (!Check(stub->CompileMission(&context, compile, &reply), "CompileMission")) return false;
  }
  auto request_of = [&](int i) {
    v1::PlanRequest request;
    request.set_scene_id("demo");
    request.set_mission_id(absl::StrCat("demo-", i % 3));
    request.set_start_node(missions[i % 3].start);
    return request;
  };
  // Warm-up: one plan per mission fills the planner pools (their precomputation is not streaming cost).
  for (int m = 0; m < 3; ++m) {
    if (!TimedPlan(*stub, request_of(m)).ok) return false;
  }
  std::vector<StreamTimes> times(static_cast<size_t>(o.streams));
  std::vector<std::thread> clients;
  const auto start = Clock::now();
  for (int i = 0; i < o.streams; ++i) {
    clients.emplace_back([&, i] {
      auto own = NewStub(process.address());
      times[static_cast<size_t>(i)] = TimedPlan(*own, request_of(i));
    });
  }
  for (std::thread& t : clients) t.join();
  const double wall = Seconds(Clock::now() - start);
  process.Stop(SIGTERM, std::chrono::seconds(5));
  std::vector<double> first, optimal;
  for (const StreamTimes& t : times) {
    if (!t.ok) return false;
    first.push_back(1e3 * t.first_s);
    optimal.push_back(1e3 * t.optimal_s);
  }
  std::printf(
      "concurrent streams: %d Plan streams of the 3 demo missions at once on the demo scene (%zu nodes), "
      "--max-plans %s, warm planner pools\n",
      o.streams, demo->num_nodes(), o.max_plans > 0 ? std::to_string(o.max_plans).c_str() : "cores");
  std::printf("  all optimal in %.3f s: %.1f plans/s\n", wall, o.streams / wall);
  std::printf("  time to first solution   %s\n", FormatP50P99(first, 7).c_str());
  std::printf("  time to optimal solution %s\n", FormatP50P99(optimal, 7).c_str());
  return true;
}

// The flags into `o`. False on an unknown flag, a missing value or a value out of range (main prints the usage).
bool ParseOptions(int argc, char** argv, Options* o) {
  const std::optional<sgplan::bench::FlagValues> flags = sgplan::bench::FlagValues::Parse(
      "sgplan-stream-bench", argc, argv,
      {"shared", "scene", "server-bin", "mission", "start", "repeats", "streams", "max-plans"},
      {"local-thread", "help"});
  if (!flags || flags->Has("help")) return false;
  flags->GetString("shared", &o->shared);
  flags->GetString("scene", &o->scene);
  flags->GetString("server-bin", &o->server_bin);
  if (flags->Has("local-thread")) o->local_thread = true;
  auto at_least_0 = [](int n) { return n >= 0; };
  auto at_least_1 = [](int n) { return n > 0; };
  return flags->GetInt("mission", &o->mission, "an integer >= 0", at_least_0) &&
         flags->GetInt("start", &o->start, "an integer >= 0", at_least_0) &&
         flags->GetInt("repeats", &o->repeats, "an integer > 0", at_least_1) &&
         flags->GetInt("streams", &o->streams, "an integer > 0", at_least_1) &&
         flags->GetInt("max-plans", &o->max_plans, "an integer >= 0", at_least_0);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!ParseOptions(argc, argv, &o)) {
    std::fprintf(stderr,
                 "usage: sgplan-stream-bench [--shared DIR] [--scene NAME] [--mission N] [--start N] "
                 "[--repeats N] [--streams N] [--max-plans N] [--server-bin PATH] [--local-thread]\n");
    return 2;
  }
  std::string server_bin = o.server_bin;
  if (server_bin.empty()) {
    server_bin = (std::filesystem::canonical("/proc/self/exe").parent_path() / "sgplan-server").string();
  }
  std::printf("sgplan-stream-bench (%u hardware threads)\n", std::thread::hardware_concurrency());
  if (!StreamingOverhead(o, server_bin)) return 1;
  if (!ConcurrentStreams(o, server_bin)) return 1;
  return 0;
}
