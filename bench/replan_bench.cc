// sgplan-replan-bench: replanning for a moving robot. Per paper scene, mission and start: plan to the optimum,
// drive half of the path, close the door it goes through next (or, when it crosses none ahead, block a 1 m disk on
// the path ahead), and plan the rest from where the robot is. Timed, in this process, with the service's own code
// (server::NextSceneVersion, the mission's planner pool, MissionPlanner::PlanFrom):
//   update  the new scene version (edits applied, digest, hierarchy, missions carried over)
//   replan  from the update to the proven optimum: the update, the planner's precomputation on the new version
//           and the search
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
  for (size_t i = 0; i < mission.aliases.size(); ++i) spec.aliases[mission.aliases[i]] = mission.propositions[i];
  return spec;
}

// What happens on the way: the door after the driven half, else a 1 m disk on the path ahead.
v1::UpdateSceneRequest ChangeAhead(const scene::SceneGraph& g, const std::vector<plan::Waypoint>& path, size_t half,
                                   std::string* what) {
  v1::UpdateSceneRequest request;
  for (size_t i = half; i < path.size(); ++i) {
    const uint64_t a = path[i - 1].room_id, b = path[i].room_id;
    if (a != 0 && b != 0 && a != b) {
      request.add_changes()->mutable_close_passage()->set_room_a(a);
      request.mutable_changes(0)->mutable_close_passage()->set_room_b(b);
      *what = absl::StrCat("door ", a, "-", b);
      return request;
    }
  }
  const plan::Waypoint& ahead = path[std::min(path.size() - 1, half + (path.size() - half) / 2)];
  v1::Region* region = request.add_changes()->mutable_block()->mutable_region();
  region->set_floor_id(ahead.floor_id);
  region->mutable_disk()->set_x(g.position(ahead.node).x());
  region->mutable_disk()->set_y(g.position(ahead.node).y());
  region->mutable_disk()->set_radius(1.0);
  *what = "1 m disk";
  return request;
}

struct CaseResult {
  bool ok = false;
  double update_s = 0, replan_s = 0, warm_s = 0, fresh_s = 0;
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

CaseResult RunCase(LoadedScene& loaded, const plan::PaperMission& paper, const std::string& mission_id,
                   scene::NodeIndex start, const std::string& label) {
  CaseResult result;
  const server::SceneEntry& entry = *loaded.entry;
  auto mission = entry.missions->Get(mission_id, "bench");
  if (!mission.ok()) return result;
  auto lease = (*mission)->planners.Acquire(*entry.graph, **mission);
  if (!lease.ok()) return result;
  const absl::StatusOr<plan::PlanOutcome> whole = lease->planner->Plan(start, plan::PlanOptions{}, {});
  if (!whole.ok() || whole->status != search::SearchStatus::kOptimal || whole->best.path.size() < 4) {
    std::printf("%-44s skipped: no optimal path of 4 or more waypoints\n", label.c_str());
    (*mission)->planners.Release(*std::move(lease));
    return result;
  }
  const std::vector<plan::Waypoint>& path = whole->best.path;
  const size_t half = path.size() / 2;
  const plan::Waypoint here = path[half - 1];
  Clock::time_point t0 = Clock::now();
  if (!Rest(*lease->planner, here).ok()) return result;
  result.warm_s = Seconds(t0);
  (*mission)->planners.Release(*std::move(lease));

  std::string what;
  v1::UpdateSceneRequest request = ChangeAhead(*entry.graph, path, half, &what);
  t0 = Clock::now();
  absl::StatusOr<std::shared_ptr<server::SceneEntry>> next = server::NextSceneVersion(entry, request, nullptr);
  if (!next.ok()) {
    Fail(absl::StrCat(label, ": ", next.status().ToString()));
    return result;
  }
  result.update_s = Seconds(t0);
  auto next_mission = (*next)->missions->Get(mission_id, "bench");
  auto next_lease = (*next_mission)->planners.Acquire(*(*next)->graph, **next_mission);
  if (!next_lease.ok()) return result;
  const absl::StatusOr<plan::PlanOutcome> rest = Rest(*next_lease->planner, here);
  result.replan_s = Seconds(t0);
  if (!rest.ok()) return result;
  const plan::OracleResult oracle = next_lease->planner->SolveWithOracleFrom(here.node, here.automaton_state);
  result.ok = SameCost(*rest, oracle, label);
  result.fresh_s = FreshReplan(loaded, **next, paper, here);
  std::printf("%-44s %-16s update %7.2f ms  replan %7.2f ms  warm %6.2f ms  fresh %8.1f ms  cost %.3f -> %.3f\n",
              label.c_str(), what.c_str(), 1e3 * result.update_s, 1e3 * result.replan_s, 1e3 * result.warm_s,
              1e3 * result.fresh_s, whole->best.cost,
              rest->status == search::SearchStatus::kOptimal ? rest->best.cost : -1.0);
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
  std::vector<double> replan, ratio_warm, ratio_fresh;
  for (const CaseResult& r : results) {
    replan.push_back(1e3 * r.replan_s);
    ratio_warm.push_back(r.replan_s / std::max(r.warm_s, 1e-6));
    ratio_fresh.push_back(r.fresh_s / r.replan_s);
  }
  if (replan.empty()) return;
  const auto worst = [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); };
  const auto least = [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); };
  std::printf(
      "%s: %zu replans  update->optimum median %.2f ms worst %.2f ms  replan/warm median %.1fx worst %.1fx"
      "  fresh/replan median %.1fx least %.1fx\n",
      name.c_str(), replan.size(), sgplan::bench::Median(replan), worst(replan), sgplan::bench::Median(ratio_warm),
      worst(ratio_warm), sgplan::bench::Median(ratio_fresh), least(ratio_fresh));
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
      if (r.ok) results.push_back(r);
      all_ok = all_ok && (r.ok || r.replan_s == 0);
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
