// sgplan-cancel-bench: how fast a real sgplan-server lets go of a plan that nobody wants any more. Starts the
// server (loopback, one plan slot), loads a large generated building with a mission over many objects (the
// search runs for seconds, the cold precomputation for a second or more), then repeatedly
//   (a) cancels a running search (TryCancel) at a random point after its first path,
//   (b) lets a short random client deadline pass mid-search,
//   (c) cancels a cold precomputation at a random point (a new mission id each round: no planner cached),
// and measures from the cancel / deadline moment to (1) the server giving the plan slot back (its own
// GetStats.last_plan_stopped_unix_s, confirmed by plans_running == 0) and (2) its resident memory
// (/proc/<pid>/status VmRSS) back within max(8 MiB, 2 %) of the value before that plan started. The server's
// own share — from its planner being told (cancel flag raised; for (b) the planner's own deadline, which the
// server puts 11 ms before the call's for these deadlines) to the slot given back — is read from the stop_ms field of
// its Plan log line. Prints p50 / p99 / max per kind.
//   sgplan-cancel-bench [--rounds 15] [--nodes 300000] [--objects 10] [--seed 7] [--server-bin PATH]
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "bench/support/flag_values.h"
#include "bench/support/paper_requests.h"
#include "bench/support/percentiles.h"
#include "core/scene/generator.h"
#include "core/scene/native_format.h"
#include "sgplan/v1/scene_planner.grpc.pb.h"
#include "tests/support/server_process.h"

namespace {

namespace v1 = ::sgplan::v1;
using ::sgplan::bench::FormatP50P99;
using Clock = std::chrono::steady_clock;

struct Options {
  int rounds = 15;
  int nodes = 300000;
  int objects = 10;
  int seed = 7;
  std::string server_bin;
  std::string paper;  // a paper scene's name instead of the generated building
  int mission = 1;
  int start = 0;
  std::string shared = SGPLAN_SHARED_DIR;
};

// What the bench loads, compiles (under a new id per cold round) and plans from.
struct Workload {
  std::string data_root;
  std::string description;
  v1::LoadSceneRequest load;
  v1::CompileMissionRequest compile;  // mission_id set per call
  v1::PlanRequest plan;               // mission_id set per call
};

double WallNow() { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); }

// VmRSS of `pid` in bytes; -1 when unreadable.
long long RssBytes(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::atoll(line.c_str() + 6) * 1024;
  }
  return -1;
}

bool Check(const grpc::Status& status, const char* what) {
  if (status.ok()) return true;
  std::fprintf(stderr, "sgplan-cancel-bench: %s: %d: %s\n", what, static_cast<int>(status.error_code()),
               status.error_message().c_str());
  return false;
}

class Bench {
 public:
  Bench(const Options& o, sgplan::testing::ServerProcess* server)
      : o_(o), server_(server), rng_(static_cast<uint32_t>(o.seed)) {
    grpc::ChannelArguments args;
    args.SetMaxReceiveMessageSize(256 << 20);
    stub_ = v1::ScenePlanner::NewStub(
        grpc::CreateCustomChannel(server->address(), grpc::InsecureChannelCredentials(), args));
  }

  bool Setup(const Workload& workload) {
    workload_ = &workload;
    grpc::ClientContext context;
    v1::SceneInfo info;
    if (!Check(stub_->LoadScene(&context, workload.load, &info), "LoadScene")) return false;
    std::printf("scene: %s, %llu nodes, %llu directed edges\n", workload.description.c_str(),
                static_cast<unsigned long long>(info.num_nodes()), static_cast<unsigned long long>(info.num_edges()));
    return Compile("warm");
  }

  bool Compile(const std::string& mission_id) {
    grpc::ClientContext context;
    v1::CompileMissionRequest compile = workload_->compile;
    compile.set_mission_id(mission_id);
    v1::Mission mission;
    return Check(stub_->CompileMission(&context, compile, &mission), "CompileMission");
  }

  v1::ServerStats Stats() {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    v1::ServerStats stats;
    Check(stub_->GetStats(&context, v1::GetStatsRequest(), &stats), "GetStats");
    return stats;
  }

  // Waits for 0 running plans; the server's stop time, or -1 after 30 s.
  double WaitSlotFree() {
    const auto until = Clock::now() + std::chrono::seconds(30);
    while (Clock::now() < until) {
      const v1::ServerStats stats = Stats();
      if (stats.plans_running() == 0) return stats.last_plan_stopped_unix_s();
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    return -1;
  }

  // Wall time at which RSS came within tolerance of `baseline` (polled every ms), or -1 after 5 s.
  double WaitRss(long long baseline) {
    const long long tolerance = std::max<long long>(8ll << 20, baseline / 50);
    const auto until = Clock::now() + std::chrono::seconds(5);
    while (Clock::now() < until) {
      const long long rss = RssBytes(server_->pid());
      if (rss >= 0 && rss <= baseline + tolerance) return WallNow();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    last_rss_ = RssBytes(server_->pid());
    return -1;
  }

  // Waits until the server is idle and its RSS steady (two equal readings 50 ms apart); returns it.
  long long SteadyRss() {
    WaitSlotFree();
    long long previous = -1;
    for (int i = 0; i < 100; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const long long rss = RssBytes(server_->pid());
      if (std::llabs(rss - previous) < (1 << 20)) return rss;
      previous = rss;
    }
    return previous;
  }

  v1::PlanRequest Request(const std::string& mission_id) const {
    v1::PlanRequest request = workload_->plan;
    request.set_mission_id(mission_id);
    return request;
  }

  // One round. kind 'a': cancel `delay_s` after the first path; 'b': client deadline `delay_s` after the
  // call's start; 'c': cancel `delay_s` after the plan took its slot, on a cold planner.
  bool Round(char kind, const std::string& mission_id, double delay_s) {
    const long long baseline = SteadyRss();
    peak_rss_ = std::max(peak_rss_, baseline);
    grpc::ClientContext context;
    const auto start = std::chrono::system_clock::now();
    double stop_moment = 0;  // wall time of the cancel / deadline
    if (kind == 'b') {
      const auto deadline = start + std::chrono::microseconds(static_cast<long long>(delay_s * 1e6));
      context.set_deadline(deadline);
      stop_moment = std::chrono::duration<double>(deadline.time_since_epoch()).count();
    } else {
      context.set_deadline(start + std::chrono::seconds(300));
    }
    std::thread canceller;
    if (kind == 'c') {
      canceller = std::thread([&] {
        const auto until = Clock::now() + std::chrono::seconds(30);
        while (Stats().plans_running() == 0 && Clock::now() < until) {
          std::this_thread::sleep_for(std::chrono::microseconds(200));
        }
        std::this_thread::sleep_for(std::chrono::microseconds(static_cast<long long>(delay_s * 1e6)));
        stop_moment = WallNow();
        context.TryCancel();
      });
    }
    auto reader = stub_->Plan(&context, Request(mission_id));
    v1::PlanUpdate update;
    int updates = 0;
    while (reader->Read(&update)) {
      if (++updates == 1 && kind == 'a') {
        std::this_thread::sleep_for(std::chrono::microseconds(static_cast<long long>(delay_s * 1e6)));
        stop_moment = WallNow();
        context.TryCancel();
      }
      peak_rss_ = std::max(peak_rss_, RssBytes(server_->pid()));
    }
    const grpc::Status status = reader->Finish();
    if (canceller.joinable()) canceller.join();
    const grpc::StatusCode expected = kind == 'b' ? grpc::StatusCode::DEADLINE_EXCEEDED : grpc::StatusCode::CANCELLED;
    if (status.error_code() != expected) {
      std::fprintf(stderr, "sgplan-cancel-bench: round %c ended %d (%s), not %d: the plan ended before the stop?\n",
                   kind, static_cast<int>(status.error_code()), status.error_message().c_str(),
                   static_cast<int>(expected));
      ++skipped_;
      WaitSlotFree();
      NextStopMs();  // this plan's log line
      return true;
    }
    if (kind == 'c' && updates > 0) {
      ++skipped_;  // the precomputation had already finished: not a precomputation cancel
      WaitSlotFree();
      NextStopMs();
      return true;
    }
    const double stopped = WaitSlotFree();
    const double rss_back = WaitRss(baseline);
    if (stopped < 0) {
      std::fprintf(stderr, "sgplan-cancel-bench: the slot was not freed within 30 s\n");
      return false;
    }
    // Valid only if the server was still planning when told: its log line has stop_ms and the slot came back
    // after the stop moment (a plan that had just ended reads as CANCELLED on the client all the same).
    // (b): the server's planner stops itself a hair before the deadline, so its slot may be back before the
    // client's deadline: that counts as 0.
    const double server_ms = NextStopMs();
    if (server_ms < 0 || (kind != 'b' && stopped < stop_moment)) {
      ++skipped_;
      return true;
    }
    Kind& k = kinds_[kind - 'a'];
    k.slot_ms.push_back(1e3 * std::max(0.0, stopped - stop_moment));
    k.server_ms.push_back(server_ms);
    if (rss_back < 0) {
      ++k.rss_missed;
      k.rss_excess_mib = std::max(k.rss_excess_mib, static_cast<double>(last_rss_ - baseline) / (1 << 20));
    } else {
      k.rss_ms.push_back(1e3 * std::max(0.0, rss_back - stop_moment));
    }
    return true;
  }

  // stop_ms of the next Plan log line not read yet (waits up to 2 s for it); -1 when absent.
  double NextStopMs() {
    const auto until = Clock::now() + std::chrono::seconds(2);
    while (true) {
      const std::string& out = server_->output();
      const size_t line = out.find("method=Plan ", log_offset_);
      const size_t end = line == std::string::npos ? std::string::npos : out.find('\n', line);
      if (end != std::string::npos) {
        log_offset_ = end;
        const size_t field = out.find(" stop_ms=", line);
        if (field == std::string::npos || field > end) return -1;
        double ms = -1;
        const size_t from = field + 9;
        const size_t to = out.find(' ', from);
        if (!absl::SimpleAtod(out.substr(from, std::min(to, end) - from), &ms)) return -1;
        return ms;
      }
      if (Clock::now() > until) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  bool Run() {
    std::uniform_real_distribution<double> after_first(0.0, 1.0);
    std::uniform_real_distribution<double> deadline(0.3, 1.5);
    // The first plan builds the warm mission's planner (kept in the pool for (a) and (b)); its precomputation
    // time bounds the random points of (c).
    double precompute_s = 0;
    {
      grpc::ClientContext context;
      auto reader = stub_->Plan(&context, Request("warm"));
      v1::PlanUpdate update;
      if (reader->Read(&update)) precompute_s = update.preprocessing_s();
      context.TryCancel();
      while (reader->Read(&update)) {
      }
      reader->Finish();
      WaitSlotFree();
      NextStopMs();
    }
    std::printf("cold precomputation of the mission: %.3f s\n", precompute_s);
    if (precompute_s <= 0) return false;
    std::uniform_real_distribution<double> in_precompute(0.05 * precompute_s, 0.8 * precompute_s);
    for (int r = 0; r < o_.rounds; ++r) {
      if (!Round('a', "warm", after_first(rng_))) return false;
      if (!Round('b', "warm", deadline(rng_))) return false;
      const std::string cold = absl::StrCat("cold-", r);
      if (!Compile(cold) || !Round('c', cold, in_precompute(rng_))) return false;
    }
    const char* names[] = {"(a) client cancel mid-search      ", "(b) client deadline mid-search    ",
                           "(c) cancel during precomputation  "};
    for (int i = 0; i < 3; ++i) {
      const Kind& k = kinds_[i];
      const char* indent = "                                  ";
      std::printf("%s n=%-3zu slot free  %s\n", names[i], k.slot_ms.size(), FormatP50P99(k.slot_ms, 6, true).c_str());
      std::printf("%s       in server  %s  (told -> slot free, n=%zu)\n", indent,
                  FormatP50P99(k.server_ms, 6, true).c_str(), k.server_ms.size());
      std::printf("%s       RSS back   %s", indent, FormatP50P99(k.rss_ms, 6, true).c_str());
      if (k.rss_missed > 0) std::printf("  (%d not within 5 s, up to %+.0f MiB)", k.rss_missed, k.rss_excess_mib);
      std::printf("\n");
    }
    std::printf("server RSS: idle with the warm planner %.0f MiB, peak seen %.0f MiB; %d rounds skipped\n",
                static_cast<double>(SteadyRss()) / (1 << 20), static_cast<double>(peak_rss_) / (1 << 20), skipped_);
    return true;
  }

 private:
  struct Kind {
    std::vector<double> slot_ms, rss_ms, server_ms;
    int rss_missed = 0;
    double rss_excess_mib = 0;
  };
  const Options& o_;
  sgplan::testing::ServerProcess* server_;
  std::unique_ptr<v1::ScenePlanner::Stub> stub_;
  std::mt19937 rng_;
  const Workload* workload_ = nullptr;
  Kind kinds_[3];
  long long peak_rss_ = 0;
  long long last_rss_ = 0;
  int skipped_ = 0;
  size_t log_offset_ = 0;
};

// A large generated building (written to a temp dir, the server's data root) and a mission over
// `o.objects` objects spread through it: 2^objects automaton states, a search of seconds.
bool GeneratedWorkload(const Options& o, Workload* out) {
  std::string dir_template = (std::filesystem::temp_directory_path() / "sgplan-cancel-bench-XXXXXX").string();
  if (mkdtemp(dir_template.data()) == nullptr) return false;
  out->data_root = dir_template;
  absl::StatusOr<sgplan::scene::SceneGraph> graph = sgplan::scene::GenerateBuilding(
      sgplan::scene::GeneratorParams::ForNodeCount(static_cast<size_t>(o.nodes), 2, static_cast<uint64_t>(o.seed)));
  const std::string path = out->data_root + "/big.pb";
  if (!graph.ok() || !sgplan::scene::WriteSceneFile(*graph, path).ok()) {
    std::fprintf(stderr, "sgplan-cancel-bench: cannot generate the scene\n");
    return false;
  }
  std::string formula;
  const auto& objects = graph->objects();
  const size_t n = std::min(static_cast<size_t>(o.objects), objects.size());
  for (size_t i = 0; i < n; ++i) {
    absl::StrAppend(&formula, i > 0 ? " & " : "", "F reach(object_",
                    graph->entity(objects[(2 * i + 1) * objects.size() / (2 * n)]).id, ")");
  }
  out->description = absl::StrCat("generated building (seed ", o.seed, "), mission over ", n, " objects");
  out->load.set_scene_id("big");
  out->load.set_path(path);
  out->compile.set_scene_id("big");
  out->compile.set_formula(formula);
  out->plan.set_scene_id("big");
  out->plan.set_start_node(0);
  return true;
}

// A paper scene (reference grid under the shared data), one of its missions in Spot prefix form, a start cell.
bool PaperWorkload(const Options& o, Workload* out) {
  absl::StatusOr<sgplan::bench::PaperRequests> paper =
      sgplan::bench::MakePaperRequests(o.shared, o.paper, o.mission, o.start, "paper", "");
  if (!paper.ok()) {
    std::fprintf(stderr, "sgplan-cancel-bench: %s\n", std::string(paper.status().message()).c_str());
    return false;
  }
  out->data_root = paper->data_root;
  out->description = paper->description;
  out->load = paper->load;
  out->compile = paper->compile;
  out->plan = paper->plan;
  return true;
}

// The flags into `o`. False on an unknown flag, a missing value or a value out of range (main prints the usage).
bool ParseOptions(int argc, char** argv, Options* o) {
  const std::optional<sgplan::bench::FlagValues> flags = sgplan::bench::FlagValues::Parse(
      "sgplan-cancel-bench", argc, argv,
      {"server-bin", "rounds", "nodes", "objects", "seed", "paper", "mission", "start", "shared"}, {"help"});
  if (!flags || flags->Has("help")) return false;
  flags->GetString("server-bin", &o->server_bin);
  flags->GetString("paper", &o->paper);
  flags->GetString("shared", &o->shared);
  auto positive = [](int n) { return n > 0; };
  return flags->GetInt("rounds", &o->rounds, "an integer > 0", positive) &&
         flags->GetInt("nodes", &o->nodes, "an integer > 0", positive) &&
         flags->GetInt("objects", &o->objects, "an integer in [1, 16]", [](int n) { return n > 0 && n <= 16; }) &&
         flags->GetInt("seed", &o->seed, "an integer > 0", positive) &&
         flags->GetInt("mission", &o->mission, "an integer > 0", positive) &&
         flags->GetInt("start", &o->start, "an integer >= 0", [](int n) { return n >= 0; });
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!ParseOptions(argc, argv, &o)) {
    std::fprintf(stderr,
                 "usage: sgplan-cancel-bench [--rounds N] [--nodes N] [--objects N<=16] [--seed N] "
                 "[--server-bin PATH] [--paper SCENE [--mission N] [--start N] [--shared DIR]]\n");
    return 2;
  }
  if (o.server_bin.empty()) {
    o.server_bin = (std::filesystem::canonical("/proc/self/exe").parent_path() / "sgplan-server").string();
  }
  Workload workload;
  std::filesystem::path temp_dir;  // the generated scene's, removed at the end
  if (!o.paper.empty()) {
    if (!PaperWorkload(o, &workload)) return 1;
  } else {
    if (!GeneratedWorkload(o, &workload)) return 1;
    temp_dir = workload.data_root;
  }
  std::printf("sgplan-cancel-bench (%u hardware threads)\n", std::thread::hardware_concurrency());
  sgplan::testing::ServerProcess server(
      o.server_bin, {"--data-root", workload.data_root, "--max-plans", "1", "--max-plans-per-client", "0"});
  bool ok = server.Start();
  if (!ok) std::fprintf(stderr, "sgplan-cancel-bench: the server did not start:\n%s\n", server.output().c_str());
  if (ok) {
    Bench bench(o, &server);
    ok = bench.Setup(workload) && bench.Run();
  }
  server.Stop(SIGTERM, std::chrono::seconds(5));
  if (!temp_dir.empty()) std::filesystem::remove_all(temp_dir);
  return ok ? 0 : 1;
}
