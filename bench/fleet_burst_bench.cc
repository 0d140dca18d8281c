// Benchmark: a fleet asks one new mission from K starts at once (a cold burst), through the server's PlannerPool.
// Side by side in one run: one pool for the mission (the service's way: the calls share one build of its exact
// h_LTL tables), K pools (each call builds its own tables, as a pool without sharing would), and our plain-Dijkstra
// oracle from each start. Prints per repeat the wall time to all K proven optima, the builds run, the planner bytes
// counted, and per call the time to its optimum and its ratio to the oracle (median and worst); exits 1 on any
// cost that differs from the oracle (relative 1e-9).
//   sgplan-fleet-burst-bench [--nodes 300000] [--floors 2] [--goals 4] [--calls 4] [--repeats 3] [--seed 71]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "bench/support/flag_values.h"
#include "core/ltl/mission.h"
#include "core/plan/mission_planner.h"
#include "core/scene/generator.h"
#include "core/scene/labeling.h"
#include "server/mission_store.h"
#include "server/planner_memory.h"

namespace {

using sgplan::server::MissionEntry;
using sgplan::server::PlannerMemory;
using Clock = std::chrono::steady_clock;

struct Options {
  int nodes = 300000, floors = 2, goals = 4, calls = 4, repeats = 3, seed = 71;
};

double SecondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// An any-order visit of `goals` objects spread over the building (the shape whose tables cost most to build).
std::string AnyOrderMission(const sgplan::scene::SceneGraph& scene, int goals) {
  const auto objects = scene.objects();
  std::vector<std::string> visits;
  for (int i = 0; i < goals; ++i) {
    const auto object = objects[(static_cast<size_t>(i) * 7 + 3) % objects.size()];
    visits.push_back(absl::StrCat("F reach(object_", scene.entity(object).id, ")"));
  }
  return absl::StrJoin(visits, " & ");
}

// A fresh store entry for the mission (its own, empty planner pool), counted in `memory`.
std::shared_ptr<MissionEntry> NewEntry(const sgplan::scene::SceneGraph& scene, const std::string& formula,
                                       PlannerMemory* memory) {
  sgplan::ltl::FormulaStore store;
  auto compiled = sgplan::ltl::CompileMission(store, sgplan::ltl::Syntax::kInfix, formula);
  if (!compiled.ok()) return nullptr;
  auto entry = std::make_shared<MissionEntry>();
  entry->mission_id = "fleet";
  entry->propositions = compiled->propositions;
  entry->dfa = compiled->dfa;
  auto labeling = sgplan::scene::ComputeLabeling(scene, entry->propositions);
  if (!labeling.ok()) return nullptr;
  entry->labeling = *std::move(labeling);
  entry->planners.Attach(memory, "scene/fleet", entry->TablesBytes(), {}, "fleet");
  return entry;
}

struct CallResult {
  double seconds = 0, cost = NAN;
  bool built_tables = false;  // this call ran a full precomputation (not over another planner's tables)
  uint64_t counted_bytes = 0;
};

// One call as the service makes it: take a planner, plan to the proven optimum, give the planner back.
CallResult PlanOnce(const sgplan::scene::SceneGraph& scene, const MissionEntry& entry, uint32_t start) {
  CallResult r;
  const auto t0 = Clock::now();
  auto lease = entry.planners.Acquire(scene, entry);
  if (!lease.ok()) return r;
  auto outcome = lease->planner->Plan(start, {}, {});
  r.seconds = SecondsSince(t0);
  if (outcome.ok() && outcome->status == sgplan::search::SearchStatus::kOptimal) r.cost = outcome->best.cost;
  r.built_tables = lease->built && !lease->planner->preprocess_stats().inherited_lower_bounds;
  r.counted_bytes = lease->memory.bytes();
  entry.planners.Release(*std::move(lease));
  return r;
}

struct BurstResult {
  double wall_s = 0;
  std::vector<CallResult> calls;
};

// K calls at once, call i from starts[i] on entries[i] (all the same entry, or one each).
BurstResult Burst(const sgplan::scene::SceneGraph& scene, const std::vector<std::shared_ptr<MissionEntry>>& entries,
                  const std::vector<uint32_t>& starts) {
  BurstResult burst;
  burst.calls.resize(starts.size());
  const auto t0 = Clock::now();
  std::vector<std::thread> threads;
  for (size_t i = 0; i < starts.size(); ++i) {
    threads.emplace_back([&, i] { burst.calls[i] = PlanOnce(scene, *entries[i], starts[i]); });
  }
  for (std::thread& t : threads) t.join();
  burst.wall_s = SecondsSince(t0);
  return burst;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[v.size() / 2];
}

// Prints one burst's line; false when a cost differs from the oracle's.
bool Report(const char* arm, const BurstResult& burst, const std::vector<double>& oracle_cost,
            const std::vector<double>& oracle_s) {
  int builds = 0;
  uint64_t bytes = 0;
  std::vector<double> ratios;
  bool costs_match = true;
  for (size_t i = 0; i < burst.calls.size(); ++i) {
    const CallResult& c = burst.calls[i];
    builds += c.built_tables;
    bytes += c.counted_bytes;
    ratios.push_back(c.seconds / oracle_s[i]);
    if (!(std::abs(c.cost - oracle_cost[i]) <= 1e-9 * std::max(1.0, oracle_cost[i]))) {
      std::printf("  MISMATCH %s call %zu: cost %.9g, oracle %.9g\n", arm, i, c.cost, oracle_cost[i]);
      costs_match = false;
    }
  }
  std::printf("  %-9s wall %7.3f s   builds %d   counted %7.1f MiB   per call / oracle: median %5.2fx worst %5.2fx\n",
              arm, burst.wall_s, builds, bytes / 1048576.0, Median(ratios),
              *std::max_element(ratios.begin(), ratios.end()));
  return costs_match;
}

bool ParseOptions(int argc, char** argv, Options* o) {
  const auto flags = sgplan::bench::FlagValues::Parse("sgplan-fleet-burst-bench", argc, argv,
                                                      {"nodes", "floors", "goals", "calls", "repeats", "seed"});
  if (!flags) return false;
  const auto positive = [](int v) { return v > 0; };
  return flags->GetInt("nodes", &o->nodes, "an integer > 0", positive) &&
         flags->GetInt("floors", &o->floors, "an integer > 0", positive) &&
         flags->GetInt("goals", &o->goals, "an integer in 1..10", [](int v) { return v >= 1 && v <= 10; }) &&
         flags->GetInt("calls", &o->calls, "an integer in 1..64", [](int v) { return v >= 1 && v <= 64; }) &&
         flags->GetInt("repeats", &o->repeats, "an integer > 0", positive) &&
         flags->GetInt("seed", &o->seed, "an integer > 0", positive);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!ParseOptions(argc, argv, &o)) return 2;
  auto scene = sgplan::scene::GenerateBuilding(
      sgplan::scene::GeneratorParams::ForNodeCount(static_cast<uint64_t>(o.nodes), o.floors, o.seed));
  if (!scene.ok()) return std::fprintf(stderr, "%s\n", scene.status().ToString().c_str()), 1;
  const std::string formula = AnyOrderMission(*scene, o.goals);
  std::vector<uint32_t> starts;
  for (int i = 0; i < o.calls; ++i) starts.push_back(static_cast<uint32_t>((uint64_t{7919} * i) % scene->num_nodes()));
  PlannerMemory memory(uint64_t{1} << 40);
  // The oracle from each start, on a planner of its own (its tables unused).
  const auto oracle_entry = NewEntry(*scene, formula, &memory);
  if (oracle_entry == nullptr) return std::fprintf(stderr, "the mission did not compile or label\n"), 1;
  std::vector<double> oracle_cost, oracle_s;
  {
    auto lease = oracle_entry->planners.Acquire(*scene, *oracle_entry);
    if (!lease.ok()) return std::fprintf(stderr, "%s\n", lease.status().ToString().c_str()), 1;
    for (uint32_t start : starts) {
      const sgplan::plan::OracleResult oracle = lease->planner->SolveWithOracle(start);
      oracle_cost.push_back(oracle.feasible ? oracle.cost : NAN);
      oracle_s.push_back(oracle.seconds);
    }
    oracle_entry->planners.Release(*std::move(lease));
  }
  std::printf("fleet burst: %zu nodes, %d floors, mission %s, %d calls at once; oracle median %.3f s\n",
              scene->num_nodes(), o.floors, formula.c_str(), o.calls, Median(oracle_s));
  bool ok = true;
  for (int r = 0; r < o.repeats; ++r) {
    std::printf("repeat %d\n", r + 1);
    const auto shared = NewEntry(*scene, formula, &memory);
    ok &= Report("one pool", Burst(*scene, std::vector(starts.size(), shared), starts), oracle_cost, oracle_s);
    std::vector<std::shared_ptr<MissionEntry>> own;
    for (size_t i = 0; i < starts.size(); ++i) own.push_back(NewEntry(*scene, formula, &memory));
    ok &= Report("K pools", Burst(*scene, own, starts), oracle_cost, oracle_s);
  }
  return ok ? 0 : 1;
}
