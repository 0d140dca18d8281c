// sgplan-replan-bench: replanning for a moving robot. Per paper scene, mission and start: plan to the optimum,
// drive half of the path, close the door it goes through next (or, when it crosses none ahead, block a 1 m disk on
// the path ahead), and plan the rest from where the robot is. Timed, in this process, with the service's own code
// (server::NextSceneVersion, the mission's planner pool, MissionPlanner::PlanFrom):
//   update  the new scene version (edits applied, digest, hierarchy, missions carried over)
//   replan  from the update to the proven optimum: the update, the new version's planner (which, after a change
//           that only raises costs, starts from the old planner's h_LTL instead of precomputing) and the search
//   rebuilt the same replan on a planner precomputed from scratch on the new version (update not included)
//   warm    the same replan on the old version's warm planner (what a plan costs when nothing changed)
//   fresh   recomputing everything from a fresh load of the building (import, the edits, compile, precompute,
//           search), side by side in the same run
// and our plain-Dijkstra oracle on the updated scene from the same node and automaton state: any cost that differs
// (relative 1e-9) exits 1. Per scene: median and worst of replan, replan/warm and fresh/replan.
//   sgplan-replan-bench [--shared DIR] [--scenes Allensville,Benevolence] [--missions 1,2,3,4,5] [--starts 0,1,2]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "bench/support/flag_values.h"
#include "bench/support/paper_requests.h"
#include "bench/support/percentiles.h"
#include "core/plan/mission_planner.h"
#include "core/plan/start_cell.h"
#include "core/scene/grid_import.h"
#include "core/scene/labeling.h"
#include "server/mission_store.h"
#include "server/scene_registry.h"
#include "server/scene_versions.h"
#include "sgplan/v1/scene_planner.pb.h"
#include "tests/support/paper_mission.h"

namespace {

namespace v1 = ::sgplan::v1;
namespace plan = ::sgplan::plan;
namespace scene = ::sgplan::scene;
namespace search = ::sgplan::search;
namespace server = ::sgplan::server;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string shared = SGPLAN_SHARED_DIR;
  std::vector<std::string> scenes = {"Allensville", "Benevolence"};
  std::vector<int> missions = {1, 2, 3, 4, 5};
  std::vector<int> starts = {0, 1, 2};
};

double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

// Prints the failure; false, for `return Fail(...)`.
bool Fail(const std::string& what) {
  std::fprintf(stderr, "sgplan-replan-bench: %s\n", what.c_str());
  return false;
}

// One loaded paper scene as the service holds it (a registry entry), with the paper's import options.
struct LoadedScene {
  scene::GridImportOptions grid;
  std::string scene_dir;
  server::SceneRegistry registry{size_t{64} << 30};
  std::shared_ptr<const server::SceneEntry> entry;
};

absl::StatusOr<scene::SceneGraph> Import(const LoadedScene& loaded) {
  return scene::ImportReferenceGrid(loaded.scene_dir, loaded.grid);
}

server::MissionSpec SpecOf(const plan::PaperMission& mission, const std::string& id) {
  server::MissionSpec spec;
  spec.field = "formula";
  spec.formula = mission.spot_formula;
  spec.syntax = sgplan::ltl::Syntax::kSpotPrefix;
  spec.mission_id = id;
  // Every ap_desc.yaml entry: the automaton's AP list can lack an atom Spot simplified away.
  for (const auto& [alias, proposition] : mission.described)
    spec.aliases[alias] = scene::FormatProposition(proposition);
  return spec;
}

// A change on the way ahead, and its name for the table.
struct Change {
  v1::UpdateSceneRequest request;
  std::string what;
};

// What may happen on the way, in the order tried: each door the path goes through after the driven half, then a
// 1 m disk blocked at a quarter, half and three quarters of the way left.
std::vector<Change> ChangesAhead(const scene::SceneGraph& g, const std::vector<plan::Waypoint>& path, size_t half) {
  std::vector<Change> changes;
  for (size_t i = half; i < path.size(); ++i) {
    const uint64_t a = path[i - 1].room_id, b = path[i].room_id;
    if (a == 0 || b == 0 || a == b) continue;
    Change door{{}, absl::StrCat("door ", a, "-", b)};
    v1::Passage* passage = door.request.add_changes()->mutable_close_passage();
    passage->set_room_a(a);
    passage->set_room_b(b);
    changes.push_back(std::move(door));
  }
  for (size_t quarter = 1; quarter <= 3; ++quarter) {
    const plan::Waypoint& ahead = path[half + (path.size() - half) * quarter / 4];
    Change disk{{}, absl::StrCat("1 m disk at ", quarter, "/4")};
    v1::Region* region = disk.request.add_changes()->mutable_block()->mutable_region();
    region->set_floor_id(ahead.floor_id);
    region->mutable_disk()->set_x(g.position(ahead.node).x());
    region->mutable_disk()->set_y(g.position(ahead.node).y());
    region->mutable_disk()->set_radius(1.0);
    changes.push_back(std::move(disk));
  }
  return changes;
}

struct CaseResult {
  bool ok = false;
  double update_s = 0, replan_s = 0, warm_s = 0, fresh_s = 0, rebuilt_s = 0;
};

// The rest from (node, state) on `planner`: its outcome and the time it took.
absl::StatusOr<plan::PlanOutcome> Rest(plan::MissionPlanner& planner, const plan::Waypoint& here) {
  return planner.PlanFrom(here.node, here.automaton_state, plan::PlanOptions{}, {});
}

bool SameCost(const plan::PlanOutcome& outcome, const plan::OracleResult& oracle, const std::string& what) {
  const bool same = oracle.feasible ? outcome.status == search::SearchStatus::kOptimal &&
                                          std::abs(outcome.best.cost - oracle.cost) <= 1e-9 * oracle.cost
                                    : outcome.status == search::SearchStatus::kInfeasible;
  if (!same) {
    Fail(absl::StrCat(what, ": planner ", search::SearchStatusName(outcome.status), " cost ", outcome.best.cost,
                      ", oracle ", oracle.feasible ? absl::StrCat(oracle.cost) : "infeasible"));
  }
  return same;
}

// Fresh: import the building again, apply the same edits, compile, precompute and search.
double FreshReplan(const LoadedScene& loaded, const server::SceneEntry& updated, const plan::PaperMission& paper,
                   const plan::Waypoint& here) {
  const Clock::time_point t0 = Clock::now();
  absl::StatusOr<scene::SceneGraph> graph = Import(loaded);
  if (!graph.ok()) return -1;
  auto entry = std::make_shared<server::SceneEntry>();
  entry->graph = std::make_shared<const scene::SceneGraph>(scene::ApplySceneEdits(*graph, *updated.edits));
  entry->digest = server::SceneDigest(*entry->graph);
  auto mission = server::CompileMissionForScene(*entry, SpecOf(paper, "fresh"));
  if (!mission.ok()) return -1;
  auto planner = plan::MissionPlanner::Create(*entry->graph, (*mission)->labeling, (*mission)->propositions,
                                              (*mission)->dfa, nullptr);
  if (!planner.ok() || !Rest(**planner, here).ok()) return -1;
  return Seconds(t0);
}

// Rebuilt: a planner precomputed from scratch on the updated version, and the search.
double RebuiltReplan(const server::SceneEntry& updated, const server::MissionEntry& mission,
                     const plan::Waypoint& here) {
  const Clock::time_point t0 = Clock::now();
  auto planner =
      plan::MissionPlanner::Create(*updated.graph, mission.labeling, mission.propositions, mission.dfa, nullptr);
  if (!planner.ok() || !Rest(**planner, here).ok()) return -1;
  return Seconds(t0);
}

// One change applied and the rest replanned on the new version, timed from the update.
struct Replanned {
  bool ran = false;
  double update_s = 0, replan_s = 0, rebuilt_s = 0;
  bool inherited = false;  // the new version's planner started from the old one's h_LTL
  std::shared_ptr<server::SceneEntry> version;
  plan::PlanOutcome rest;
  plan::OracleResult oracle;
};

Replanned ReplanAfter(const server::SceneEntry& entry, const std::string& mission_id, const plan::Waypoint& here,
                      const Change& change, const std::string& label) {
  Replanned r;
  const Clock::time_point t0 = Clock::now();
  absl::StatusOr<std::shared_ptr<server::SceneEntry>> next = server::NextSceneVersion(entry, change.request, nullptr);
  if (!next.ok()) {
    Fail(absl::StrCat(label, ": ", next.status().ToString()));
    return r;
  }
  r.update_s = Seconds(t0);
  r.version = *std::move(next);
  auto mission = r.version->missions->Get(mission_id, "bench");
  if (!mission.ok()) return r;
  auto lease = (*mission)->planners.Acquire(*r.version->graph, **mission);
  if (!lease.ok()) return r;
  absl::StatusOr<plan::PlanOutcome> rest = Rest(*lease->planner, here);
  r.replan_s = Seconds(t0);
  if (!rest.ok()) return r;
  r.rest = *std::move(rest);
  r.oracle = lease->planner->SolveWithOracleFrom(here.node, here.automaton_state);
  r.inherited = lease->planner->preprocess_stats().inherited_lower_bounds;
  r.rebuilt_s = RebuiltReplan(*r.version, **mission, here);
  r.ran = true;
  return r;
}

// The optimal path from `start` and a warm replan from its half-way point (in *warm_s), on the loaded version.
std::optional<plan::PlanOutcome> WholeAndWarm(const server::SceneEntry& entry, const std::string& mission_id,
                                              scene::NodeIndex start, double* warm_s) {
  auto mission = entry.missions->Get(mission_id, "bench");
  if (!mission.ok()) return std::nullopt;
  auto lease = (*mission)->planners.Acquire(*entry.graph, **mission);
  if (!lease.ok()) return std::nullopt;
  absl::StatusOr<plan::PlanOutcome> whole = lease->planner->Plan(start, plan::PlanOptions{}, {});
  std::optional<plan::PlanOutcome> out;
  if (whole.ok() && whole->status == search::SearchStatus::kOptimal && whole->best.path.size() >= 4) {
    const Clock::time_point t0 = Clock::now();
    if (Rest(*lease->planner, whole->best.path[whole->best.path.size() / 2 - 1]).ok()) out = *std::move(whole);
    *warm_s = Seconds(t0);
  }
  (*mission)->planners.Release(*std::move(lease));
  return out;
}

// Drives half, tries the changes ahead until one leaves the mission feasible (the infeasible ones are checked
// against the oracle too), and times that replan beside a fresh load.
CaseResult RunCase(LoadedScene& loaded, const plan::PaperMission& paper, const std::string& mission_id,
                   scene::NodeIndex start, const std::string& label) {
  CaseResult result;
  const server::SceneEntry& entry = *loaded.entry;
  const std::optional<plan::PlanOutcome> whole = WholeAndWarm(entry, mission_id, start, &result.warm_s);
  if (!whole) {
    std::printf("%-40s skipped: no optimal path of 4 or more waypoints\n", label.c_str());
    result.ok = true;  // nothing to replan (e.g. an infeasible mission from this start)
    return result;
  }
  const std::vector<plan::Waypoint>& path = whole->best.path;
  const plan::Waypoint here = path[path.size() / 2 - 1];
  int infeasible = 0;
  for (const Change& change : ChangesAhead(*entry.graph, path, path.size() / 2)) {
    const Replanned r = ReplanAfter(entry, mission_id, here, change, label);
    if (!r.ran) return result;
    if (!SameCost(r.rest, r.oracle, absl::StrCat(label, " ", change.what))) return result;
    if (!r.oracle.feasible) {
      ++infeasible;
      continue;
    }
    result = {true, r.update_s, r.replan_s, result.warm_s, FreshReplan(loaded, *r.version, paper, here), r.rebuilt_s};
    std::printf(
        "%-40s %-18s (%d infeasible before) update %6.2f ms  replan %7.2f ms (%s, %llu expansions)  warm %5.2f ms"
        "  rebuilt %7.2f ms  fresh %7.1f ms  rest %.3f\n",
        label.c_str(), change.what.c_str(), infeasible, 1e3 * result.update_s, 1e3 * result.replan_s,
        r.inherited ? "inherited bounds" : "precomputed", static_cast<unsigned long long>(r.rest.stats.expansions),
        1e3 * result.warm_s, 1e3 * result.rebuilt_s, 1e3 * result.fresh_s, r.rest.best.cost);
    return result;
  }
  std::printf("%-40s every change ahead makes the mission infeasible (%d, each checked against the oracle)\n",
              label.c_str(), infeasible);
  result.ok = true;  // checked, but no feasible replan to time
  result.replan_s = 0;
  return result;
}

bool LoadScene(const Options& o, const std::string& name, LoadedScene* loaded) {
  const plan::PaperRadii radii = plan::PaperRadiiFor(name);
  loaded->grid.robot_radius = radii.robot_radius;
  loaded->grid.default_reach_distance = radii.reach_distance;
  loaded->scene_dir = absl::StrCat(o.shared, "/data/paper-scenes/", name);
  auto entry = loaded->registry.Load(name, loaded->scene_dir, [loaded] { return Import(*loaded); });
  if (!entry.ok()) return Fail(entry.status().ToString());
  loaded->entry = *std::move(entry);
  return true;
}

void PrintSummary(const std::string& name, const std::vector<CaseResult>& results) {
  std::vector<double> replan, ratio_warm, ratio_fresh, rebuilt;
  for (const CaseResult& r : results) {
    replan.push_back(1e3 * r.replan_s);
    rebuilt.push_back(1e3 * (r.update_s + r.rebuilt_s));
    ratio_warm.push_back(r.replan_s / std::max(r.warm_s, 1e-6));
    ratio_fresh.push_back(r.fresh_s / r.replan_s);
  }
  if (replan.empty()) return;
  const auto worst = [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); };
  const auto least = [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); };
  std::printf(
      "%s: %zu replans  update->optimum median %.2f ms worst %.2f ms  (update + rebuilt median %.2f ms worst %.2f ms)"
      "  replan/warm median %.1fx worst %.1fx  fresh/replan median %.1fx least %.1fx\n",
      name.c_str(), replan.size(), sgplan::bench::Median(replan), worst(replan), sgplan::bench::Median(rebuilt),
      worst(rebuilt), sgplan::bench::Median(ratio_warm), worst(ratio_warm), sgplan::bench::Median(ratio_fresh),
      least(ratio_fresh));
}

// Every mission and start of one scene; false on a cost that differs from the oracle or a failed step.
bool RunScene(const Options& o, const std::string& name) {
  LoadedScene loaded;
  if (!LoadScene(o, name, &loaded)) return false;
  std::vector<CaseResult> results;
  bool all_ok = true;
  for (int m : o.missions) {
    for (int s : o.starts) {
      auto paper = sgplan::bench::MakePaperRequests(o.shared, name, m, s, name, absl::StrCat("m", m));
      if (!paper.ok()) return Fail(paper.status().ToString());
      const std::string id = absl::StrCat("m", m);
      if (!loaded.entry->missions->Get(id, name).ok()) {
        auto compiled = server::CompileMissionForScene(*loaded.entry, SpecOf(paper->mission, id));
        if (!compiled.ok()) return Fail(compiled.status().ToString());
        loaded.entry->missions->Put(*std::move(compiled));
      }
      const auto& cell = paper->start_cell;
      auto start = plan::ResolveStartCell(*loaded.entry->graph, cell[0], cell[1], cell[2]);
      if (!start.ok()) continue;  // a start that is not free (the paper's data has some)
      const CaseResult r =
          RunCase(loaded, paper->mission, id, *start, absl::StrCat(name, " mission ", m, " start ", s));
      if (r.ok && r.replan_s > 0) results.push_back(r);
      all_ok = all_ok && r.ok;
    }
  }
  PrintSummary(name, results);
  return all_ok;
}

}  // namespace

int main(int argc, char** argv) {
  const auto flags =
      sgplan::bench::FlagValues::Parse("sgplan-replan-bench", argc, argv, {"shared", "scenes", "missions", "starts"});
  if (!flags) return 2;
  Options o;
  flags->GetString("shared", &o.shared);
  if (auto scenes = flags->GetList("scenes")) o.scenes = *scenes;
  if (!flags->GetIntList("missions", &o.missions) || !flags->GetIntList("starts", &o.starts)) return 2;
  bool ok = true;
  for (const std::string& name : o.scenes) ok = RunScene(o, name) && ok;
  return ok ? 0 : 1;
}
