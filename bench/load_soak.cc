// sgplan-load: load and soak generator for sgplan-server. Starts a server on loopback (or uses --server), loads
// the demo scene, and for --duration seconds runs --streams concurrent Plan streams over a few demo missions,
// a fraction of them cancelled at random points (before the first update, after the first or the second),
// mixed with LoadScene / CompileMission / DeleteScene calls at --control-rate per second. Reports throughput,
// p50/p99 time to the first and to the optimal solution, errors by gRPC code (CANCELLED and RESOURCE_EXHAUSTED,
// which it provokes, apart from the unexpected ones), and the server's RSS sampled every second with its growth
// after warm-up. Exit status 1 on an unexpected error or an RSS growth beyond --max-rss-growth-pct.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "bench/support/flag_values.h"
#include "sgplan/v1/scene_planner.grpc.pb.h"
#include "tests/support/loopback_port.h"
#include "tests/support/service_client.h"

extern char** environ;

namespace {

namespace v1 = ::sgplan::v1;
using Clock = std::chrono::steady_clock;

// Demo-scene missions (room_20 kitchen, object_32 laptop, ...): different automata and path lengths.
const std::vector<std::string> kMissions = {
    "F (enter(room_20) & F reach(object_32))",
    "F reach(object_13) & F reach(object_36)",
    "F (reach(object_9) & F (enter(room_33) & F reach(object_21)))",
    "!enter(room_10) U reach(object_27)",
};
const std::vector<v1::PlannerConfig> kConfigs = {v1::NO_LLM, v1::ASTAR};

struct Options {
  std::string server;  // empty: start one
  std::string server_binary;
  std::string server_log = "/dev/null";  // own server's stdout+stderr (a file: a pipe nobody reads would block it)
  pid_t server_pid = 0;                  // with --server: whose RSS to sample (0: none)
  double duration_s = 60;
  int streams = 4;
  double cancel_fraction = 0.1;
  double control_rate = 2;  // LoadScene/CompileMission/DeleteScene calls per second
  int max_plans = 0;        // own server: --max-plans (0: its default)
  int max_queued_plans = -1;
  double warmup_fraction = 0.2;
  double max_rss_growth_pct = 25;
  uint64_t seed = 1;
};

void Usage() {
  std::fprintf(stderr,
               "usage: sgplan-load [--server HOST:PORT [--server-pid PID]] [--server-binary PATH] [--server-log FILE]\n"
               "         [--duration S]"
               "         [--streams N] [--cancel-fraction F] [--control-rate R] [--max-plans N]\n"
               "         [--max-queued-plans N] [--warmup-fraction F] [--max-rss-growth-pct P] [--seed N]\n");
}

bool ParseOptions(int argc, char** argv, Options* o) {
  const std::optional<sgplan::bench::FlagValues> flags = sgplan::bench::FlagValues::Parse(
      "sgplan-load", argc, argv,
      {"server", "server-binary", "server-log", "server-pid", "duration", "streams", "cancel-fraction", "control-rate",
       "max-plans", "max-queued-plans", "warmup-fraction", "max-rss-growth-pct", "seed"},
      {"help"});
  if (!flags || flags->Has("help")) return false;
  flags->GetString("server", &o->server);
  flags->GetString("server-binary", &o->server_binary);
  flags->GetString("server-log", &o->server_log);
  // Every other flag is a number; the integer ones take its integer part.
  auto number = [&](const char* name, auto* out) {
    double value = 0;
    if (!flags->Has(name)) return true;
    if (!flags->GetDouble(name, &value)) return false;
    *out = static_cast<std::remove_pointer_t<decltype(out)>>(value);
    return true;
  };
  if (!number("server-pid", &o->server_pid) || !number("duration", &o->duration_s) || !number("streams", &o->streams) ||
      !number("cancel-fraction", &o->cancel_fraction) || !number("control-rate", &o->control_rate) ||
      !number("max-plans", &o->max_plans) || !number("max-queued-plans", &o->max_queued_plans) ||
      !number("warmup-fraction", &o->warmup_fraction) || !number("max-rss-growth-pct", &o->max_rss_growth_pct) ||
      !number("seed", &o->seed)) {
    return false;
  }
  if (!(o->duration_s > 0) || o->streams < 1 || o->cancel_fraction < 0 || o->cancel_fraction > 1 ||
      o->control_rate < 0 || o->warmup_fraction <= 0 || o->warmup_fraction >= 1) {
    std::fprintf(stderr, "sgplan-load: --duration > 0, --streams >= 1, fractions in [0, 1] and rates >= 0\n");
    return false;
  }
  return true;
}

// VmRSS of `pid` in KiB; -1 when unreadable.
long RssKib(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
  }
  return -1;
}

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const size_t index = std::min(values.size() - 1, static_cast<size_t>(p * static_cast<double>(values.size())));
  return values[index];
}

// Counters shared by the workers.
struct Results {
  std::mutex mutex;
  std::vector<double> first_ms, optimal_ms;
  std::map<std::string, long> unexpected;  // "PLAN CODE: message" -> count
  long plans_started = 0, plans_optimal = 0, plans_cancelled = 0, plans_rejected = 0;
  long control_calls = 0, control_ok = 0;

  void Unexpected(const std::string& what, const grpc::Status& status) {
    std::lock_guard<std::mutex> lock(mutex);
    unexpected[what + " " + std::to_string(status.error_code()) + ": " + status.error_message().substr(0, 120)]++;
  }
};

// Setup calls: ALREADY_EXISTS is fine (a second run against the same --server).
bool Check(const std::string& what, const grpc::Status& status) {
  if (status.ok() || status.error_code() == grpc::StatusCode::ALREADY_EXISTS) return true;
  std::fprintf(stderr, "sgplan-load: %s failed: %d %s\n", what.c_str(), status.error_code(),
               status.error_message().c_str());
  return false;
}

grpc::Status Compile(v1::ScenePlanner::Stub& stub, const std::string& scene, const std::string& formula,
                     const std::string& id) {
  v1::CompileMissionRequest request;
  request.set_scene_id(scene);
  request.set_formula(formula);
  request.set_mission_id(id);
  v1::Mission mission;
  auto context = sgplan::testing::ContextWithTimeout(std::chrono::seconds(60));
  return stub.CompileMission(context.get(), request, &mission);
}

grpc::Status Load(v1::ScenePlanner::Stub& stub, const v1::SceneGraph& scene, const std::string& id) {
  v1::LoadSceneRequest request;
  request.set_scene_id(id);
  *request.mutable_scene() = scene;
  v1::SceneInfo info;
  auto context = sgplan::testing::ContextWithTimeout(std::chrono::seconds(60));
  return stub.LoadScene(context.get(), request, &info);
}

// One stream worker: plans until `stop`, cancelling a fraction of the plans.
void PlanWorker(const std::string& address, const Options& options, int index, const std::atomic<bool>& stop,
                Results& results) {
  auto stub = sgplan::testing::NewPlannerStub(address);
  std::mt19937_64 random(options.seed * 1000003 + static_cast<uint64_t>(index));
  std::uniform_real_distribution<double> unit(0, 1);
  while (!stop.load()) {
    const size_t mission = random() % kMissions.size();
    v1::PlanRequest request;
    request.set_scene_id("demo");
    request.set_mission_id("m" + std::to_string(mission));
    request.set_start_node(0);
    request.set_config(kConfigs[random() % kConfigs.size()]);
    // -1: not cancelled; 0: at once (before any update); k: after the k-th update.
    const int cancel_after = unit(random) < options.cancel_fraction ? static_cast<int>(random() % 3) : -1;
    const auto start = Clock::now();
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
    auto reader = stub->Plan(&context, request);
    if (cancel_after == 0) context.TryCancel();
    int updates = 0;
    std::optional<double> first_ms, optimal_ms;
    v1::PlanUpdate update;
    while (reader->Read(&update)) {
      const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
      if (!first_ms) first_ms = ms;
      if (update.status() == v1::OPTIMAL) optimal_ms = ms;
      if (++updates == cancel_after) context.TryCancel();
    }
    const grpc::Status status = reader->Finish();
    std::lock_guard<std::mutex> lock(results.mutex);
    results.plans_started++;
    if (status.ok() && optimal_ms) {
      results.plans_optimal++;
      results.first_ms.push_back(*first_ms);
      results.optimal_ms.push_back(*optimal_ms);
    } else if (status.error_code() == grpc::StatusCode::CANCELLED && cancel_after >= 0) {
      results.plans_cancelled++;
    } else if (status.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) {
      results.plans_rejected++;  // admission: more streams than plan slots + queue
    } else if (status.ok()) {
      results.unexpected["Plan ended without OPTIMAL (final status " + v1::PlanStatus_Name(update.status()) + ")"]++;
    } else {
      results
          .unexpected["Plan " + std::to_string(status.error_code()) + ": " + status.error_message().substr(0, 120)]++;
    }
  }
}

// LoadScene / CompileMission / DeleteScene on scratch scene ids at `control_rate` calls per second.
void ControlWorker(const std::string& address, const Options& options, const v1::SceneGraph& scene,
                   const std::atomic<bool>& stop, Results& results) {
  if (options.control_rate <= 0) return;
  auto stub = sgplan::testing::NewPlannerStub(address);
  const auto period = std::chrono::duration<double>(1.0 / options.control_rate);
  auto next = Clock::now();
  for (long n = 0; !stop.load(); ++n) {
    next += std::chrono::duration_cast<Clock::duration>(period);
    std::this_thread::sleep_until(next);
    const std::string id = "scratch-" + std::to_string((n / 3) % 4);
    grpc::Status status;
    std::string what;
    switch (n % 3) {
      case 0:
        what = "LoadScene";
        status = Load(*stub, scene, id);
        break;
      case 1:
        what = "CompileMission";
        status = Compile(*stub, id, kMissions[static_cast<size_t>(n) % kMissions.size()], "c");
        break;
      default: {
        what = "DeleteScene";
        v1::DeleteSceneRequest request;
        request.set_scene_id(id);
        v1::DeleteSceneResponse response;
        auto context = sgplan::testing::ContextWithTimeout(std::chrono::seconds(30));
        status = stub->DeleteScene(context.get(), request, &response);
      }
    }
    {
      std::lock_guard<std::mutex> lock(results.mutex);
      results.control_calls++;
      results.control_ok += status.ok() ? 1 : 0;
    }
    if (!status.ok()) results.Unexpected(what, status);
  }
}

// Starts `binary` with its output written to `log` (truncated) and waits (20 s) until it answers GetStats.
pid_t StartServer(const std::string& binary, std::vector<std::string> args, const std::string& log,
                  const std::string& address) {
  args.insert(args.begin(), binary);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  const int spawned = posix_spawn(&pid, binary.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1;
  auto stub = sgplan::testing::NewPlannerStub(address);
  for (int i = 0; i < 200; ++i) {
    v1::ServerStats stats;
    auto context = sgplan::testing::ContextWithTimeout(std::chrono::milliseconds(500));
    if (stub->GetStats(context.get(), {}, &stats).ok()) return pid;
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return -1;
}

// "exit code 66" or "killed by signal 11": a wait status as an operator reads it.
std::string DescribeExit(int status) {
  if (WIFEXITED(status)) return "exit code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  return "wait status " + std::to_string(status);
}

// Prints the last `max_lines` lines of the server's log, so that a crash or a sanitizer report is seen where the
// failure is (the log is a file only when --server-log names one).
void PrintLogTail(const std::string& log, size_t max_lines) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(log, error)) return;
  std::ifstream in(log);
  std::vector<std::string> tail;
  for (std::string line; std::getline(in, line);) {
    tail.push_back(std::move(line));
    if (tail.size() > max_lines) tail.erase(tail.begin());
  }
  std::printf("last %zu lines of the server's log (%s):\n", tail.size(), log.c_str());
  for (const std::string& line : tail) std::printf("  %s\n", line.c_str());
}

// Starts this run's own server (--server-binary, or sgplan-server next to this program) on a free loopback port,
// with --max-plans / --max-queued-plans when given. False, with the reason on stderr, when it does not come up.
bool StartOwnServer(const Options& options, std::string* address, pid_t* pid) {
  std::string binary = options.server_binary;
  if (binary.empty()) {
    binary = (std::filesystem::canonical("/proc/self/exe").parent_path() / "sgplan-server").string();
  }
  *address = "127.0.0.1:" + std::to_string(sgplan::testing::FreeLoopbackPort());
  std::vector<std::string> args = {"--listen", *address};
  if (options.max_plans > 0) args.insert(args.end(), {"--max-plans", std::to_string(options.max_plans)});
  if (options.max_queued_plans >= 0) {
    args.insert(args.end(), {"--max-queued-plans", std::to_string(options.max_queued_plans)});
  }
  *pid = StartServer(binary, args, options.server_log, *address);
  if (*pid <= 0) {
    std::fprintf(stderr, "sgplan-load: %s did not start on %s (log: %s)\n", binary.c_str(), address->c_str(),
                 options.server_log.c_str());
    return false;
  }
  return true;
}

// The demo scene and the missions the workers plan (ids "m0", "m1", ...).
bool LoadDemo(v1::ScenePlanner::Stub& stub, const v1::SceneGraph& demo) {
  if (!Check("LoadScene demo", Load(stub, demo, "demo"))) return false;
  for (size_t i = 0; i < kMissions.size(); ++i) {
    if (!Check("CompileMission " + kMissions[i], Compile(stub, "demo", kMissions[i], "m" + std::to_string(i)))) {
      return false;
    }
  }
  return true;
}

// The load itself: the workers for --duration seconds, the server's RSS (when `pid` is known) sampled every
// second into `rss` as (seconds, KiB), and once more at the end. Returns the elapsed seconds.
double RunLoad(const std::string& address, const Options& options, const v1::SceneGraph& demo, pid_t pid,
               Results& results, std::vector<std::pair<double, long>>& rss) {
  std::atomic<bool> stop{false};
  const auto start = Clock::now();
  std::vector<std::thread> threads;
  for (int i = 0; i < options.streams; ++i) {
    threads.emplace_back([&, i] { PlanWorker(address, options, i, stop, results); });
  }
  threads.emplace_back([&] { ControlWorker(address, options, demo, stop, results); });
  const auto end =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.duration_s));
  for (auto tick = start; tick < end;) {
    if (pid > 0) {
      rss.push_back({std::chrono::duration<double>(Clock::now() - start).count(), RssKib(pid)});
    }
    tick += std::chrono::seconds(1);
    std::this_thread::sleep_until(std::min(tick, end));
  }
  stop = true;
  for (std::thread& t : threads) t.join();
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  if (pid > 0) rss.push_back({elapsed, RssKib(pid)});
  return elapsed;
}

// A last check that the server is sane after the run: nothing left running. Returns its last stats.
v1::ServerStats WaitUntilIdle(v1::ScenePlanner::Stub& stub, Results& results) {
  v1::ServerStats stats;
  for (int i = 0; i < 100; ++i) {
    auto context = sgplan::testing::ContextWithTimeout(std::chrono::seconds(10));
    const grpc::Status status = stub.GetStats(context.get(), {}, &stats);
    if (!status.ok()) {
      results.Unexpected("GetStats", status);
      break;
    }
    if (stats.plans_running() == 0 && stats.plans_queued() == 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (stats.plans_running() != 0 || stats.plans_queued() != 0) {
    results.unexpected["plans still running/queued 5 s after the run"]++;
  }
  return stats;
}

// Plans, throughput, latencies, control calls, the server's own counters and the unexpected errors. Returns the
// number of unexpected errors.
long PrintResults(const Results& results, const v1::ServerStats& stats, double elapsed) {
  std::printf("plans: %ld started, %ld optimal, %ld cancelled (expected), %ld RESOURCE_EXHAUSTED (expected)\n",
              results.plans_started, results.plans_optimal, results.plans_cancelled, results.plans_rejected);
  std::printf("throughput: %.1f optimal plans/s, %.1f streams started/s over %.1f s\n",
              static_cast<double>(results.plans_optimal) / elapsed,
              static_cast<double>(results.plans_started) / elapsed, elapsed);
  std::printf("time to first solution: p50 %.1f ms, p99 %.1f ms\n", Percentile(results.first_ms, 0.5),
              Percentile(results.first_ms, 0.99));
  std::printf("time to optimal:        p50 %.1f ms, p99 %.1f ms\n", Percentile(results.optimal_ms, 0.5),
              Percentile(results.optimal_ms, 0.99));
  std::printf("control calls (LoadScene/CompileMission/DeleteScene): %ld, %ld ok\n", results.control_calls,
              results.control_ok);
  std::printf("server: plans_started %llu, plans_finished %llu, expansions %llu\n",
              static_cast<unsigned long long>(stats.plans_started()),
              static_cast<unsigned long long>(stats.plans_finished()),
              static_cast<unsigned long long>(stats.expansions()));
  long unexpected = 0;
  for (const auto& [what, count] : results.unexpected) {
    std::printf("UNEXPECTED %ld x %s\n", count, what.c_str());
    unexpected += count;
  }
  if (unexpected == 0) std::printf("unexpected errors: 0\n");
  return unexpected;
}

// The server's RSS at start, after warm-up, at the end and at its peak. False when it grew beyond
// --max-rss-growth-pct after warm-up.
bool ReportRss(const std::vector<std::pair<double, long>>& rss, const Options& options, double elapsed) {
  if (rss.empty() || rss.front().second <= 0) {
    std::printf("server RSS: not sampled (no --server-pid)\n");
    return true;
  }
  long at_warmup = rss.back().second, peak = 0;
  for (const auto& [t, kib] : rss) {
    peak = std::max(peak, kib);
  }
  for (const auto& [t, kib] : rss) {
    if (t >= options.warmup_fraction * elapsed) {
      at_warmup = kib;
      break;
    }
  }
  const double growth = 100.0 * static_cast<double>(rss.back().second - at_warmup) / static_cast<double>(at_warmup);
  std::printf("server RSS (%zu samples, 1/s): start %.1f MiB, at %.0f %% %.1f MiB, end %.1f MiB, peak %.1f MiB\n",
              rss.size(), rss.front().second / 1024.0, options.warmup_fraction * 100, at_warmup / 1024.0,
              rss.back().second / 1024.0, peak / 1024.0);
  std::printf("RSS growth after warm-up: %+.1f %% (limit %.0f %%)\n", growth, options.max_rss_growth_pct);
  return growth <= options.max_rss_growth_pct;
}

// A graceful stop, as an operator's SIGTERM: it must exit 0 after this much load. False (with its log's tail)
// when it does not.
bool StopOwnServer(pid_t pid, const std::string& log) {
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return true;
  std::printf("UNEXPECTED server exit after SIGTERM: %s\n", DescribeExit(status).c_str());
  PrintLogTail(log, 120);
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  if (!ParseOptions(argc, argv, &options)) {
    Usage();
    return 2;
  }
  const bool own = options.server.empty();
  std::string address = options.server;
  pid_t pid = options.server_pid;
  if (own && !StartOwnServer(options, &address, &pid)) return 1;

  const v1::SceneGraph demo = sgplan::testing::DemoSceneMessage();
  auto stub = sgplan::testing::NewPlannerStub(address);
  if (!LoadDemo(*stub, demo)) return 1;

  std::printf("sgplan-load: %.0f s, %d streams, cancel %.0f %%, control %.1f/s, server %s%s\n", options.duration_s,
              options.streams, options.cancel_fraction * 100, options.control_rate, address.c_str(),
              own ? " (started here)" : "");
  std::fflush(stdout);

  Results results;
  std::vector<std::pair<double, long>> rss;  // (seconds, KiB)
  const double elapsed = RunLoad(address, options, demo, pid, results, rss);
  const v1::ServerStats stats = WaitUntilIdle(*stub, results);

  long unexpected = PrintResults(results, stats, elapsed);
  const bool rss_ok = ReportRss(rss, options, elapsed);
  if (own && !StopOwnServer(pid, options.server_log)) unexpected++;
  if (unexpected > 0 || !rss_ok) {
    std::printf("FAIL: %s\n", unexpected > 0 ? "unexpected errors" : "RSS grew beyond the limit");
    return 1;
  }
  std::printf("OK\n");
  return 0;
}
