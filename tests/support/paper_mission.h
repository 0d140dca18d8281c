// Loaders for the paper's published scenes (../shared/data/paper-scenes, see its README.md): per-mission files
// (Spot formula, ap_desc.yaml, automaton.aut, llm_heuristic.yaml), the start cells, the radii the paper used,
// and the exact-results.json cross-check. For tests and benchmarks; not used by the planner itself.
#ifndef SGPLAN_TESTS_SUPPORT_PAPER_MISSION_H_
#define SGPLAN_TESTS_SUPPORT_PAPER_MISSION_H_

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/guide/guide_table.h"
#include "core/ltl/dfa.h"
#include "core/scene/labeling.h"

namespace sgplan::plan {

struct PaperMission {
  int number = 0;
  std::string dir;
  std::string spot_formula;                             // prefix, over p<k>
  std::vector<std::string> aliases;                     // "p1", "p2", ... in the automaton's AP order
  std::vector<std::string> propositions;                // "reach(object_21)", ... in the same order
  std::vector<scene::Proposition> scene_propositions;   // with per-proposition reach distances
  std::map<std::string, scene::Proposition> described;  // every ap_desc.yaml entry, by alias
  ltl::Dfa hoa_dfa;                                     // automaton.aut, read as a finite-word automaton
  guide::GuideTable guide;                              // llm_heuristic.yaml (state numbers of automaton.aut)
};

// `mission_dir` is <scene>/missions/<n>. Errors name the file.
absl::StatusOr<PaperMission> LoadPaperMission(const std::string& mission_dir, int number);

// initial_positions.yaml: [row, col, floor] per start.
absl::StatusOr<std::vector<std::array<int32_t, 3>>> LoadPaperStarts(const std::string& path);

struct PaperRadii {
  double robot_radius = 0.2;
  double reach_distance = 0.7;
};
// The radii of the paper's runs (README): Allensville 0.15 / 0.7, Benevolence 0.2 / 0.7; others 0.2 / 0.7.
PaperRadii PaperRadiiFor(const std::string& scene_name);

struct ExactResult {
  std::string scene;
  int mission = 0;
  int start = 0;
  std::string status;  // "ok", "infeasible", "start not free"
  std::optional<double> optimal_cost;
  double dijkstra_ms = 0.0;
  uint64_t settled_states = 0;
};
absl::StatusOr<std::vector<ExactResult>> LoadExactResults(const std::string& path);

// hard-missions.json: missions given as INFIX formulas with their radii and, per start, the exact optimum of an
// independent plain Dijkstra (same finite-trace semantics as exact-results.json).
struct HardMissionRun {
  int start = 0;
  std::string status;  // "ok", "infeasible", "start not free"
  std::optional<double> optimal_cost;
  uint64_t settled_states = 0;
};
struct HardMission {
  std::string scene;
  int mission = 0;
  std::string shape;          // e.g. "any-order 6 objects"
  std::string formula_infix;  // over enter(room_<uuid>) / reach(object_<uuid>)
  PaperRadii radii;
  std::vector<HardMissionRun> runs;
};
absl::StatusOr<std::vector<HardMission>> LoadHardMissions(const std::string& path);

}  // namespace sgplan::plan

#endif  // SGPLAN_TESTS_SUPPORT_PAPER_MISSION_H_
