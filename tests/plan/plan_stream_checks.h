// What the planner suites check on a plan: every configuration run from one start (streams recorded), and the
// checks every streamed solution must pass — a valid path of the claimed cost, costs never increasing, every proven
// bound holding against a known optimum, the last one optimal.
#ifndef SGPLAN_TESTS_PLAN_PLAN_STREAM_CHECKS_H_
#define SGPLAN_TESTS_PLAN_PLAN_STREAM_CHECKS_H_

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/plan/mission_planner.h"
#include "core/plan/path_validator.h"

namespace sgplan::plan::testing {

inline std::vector<uint32_t> Nodes(const PlanUpdate& u) {
  std::vector<uint32_t> nodes;
  for (const Waypoint& w : u.path) nodes.push_back(w.node);
  return nodes;
}
inline std::vector<uint32_t> States(const PlanUpdate& u) {
  std::vector<uint32_t> states;
  for (const Waypoint& w : u.path) states.push_back(w.automaton_state);
  return states;
}

// One configuration's run: its outcome and every streamed update.
struct ConfigRun {
  PlannerConfig config = PlannerConfig::kAll;
  absl::StatusOr<PlanOutcome> outcome = absl::UnknownError("not run");
  std::vector<PlanUpdate> stream;
};

// Plans every configuration from one start on two threads: with its fields precomputed, a MissionPlanner is
// read-only during Plan(), so concurrent requests are safe (and the suites that use this show it).
inline std::vector<ConfigRun> RunAllConfigs(MissionPlanner& planner, scene::NodeIndex start,
                                            const PlanOptions& base = {}) {
  std::vector<ConfigRun> runs;
  for (PlannerConfig config : kAllPlannerConfigs) {
    runs.emplace_back();
    runs.back().config = config;
  }
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t i; (i = next.fetch_add(1)) < runs.size();) {
      PlanOptions opt = base;
      opt.config = runs[i].config;
      runs[i].outcome = planner.Plan(start, opt, [&runs, i](const PlanUpdate& u) { runs[i].stream.push_back(u); });
    }
  };
  std::thread helper(work);
  work();
  helper.join();
  return runs;
}

// A feasible run: OPTIMAL at `optimum` (relative 1e-9), and every update valid, bounded and no dearer than the last.
inline void ExpectOptimalStream(const MissionPlanner& planner, const ConfigRun& run, double optimum) {
  SCOPED_TRACE(std::string(PlannerConfigName(run.config)));
  ASSERT_TRUE(run.outcome.ok()) << run.outcome.status();
  ASSERT_EQ(run.outcome->status, search::SearchStatus::kOptimal);
  const std::vector<PlanUpdate>& stream = run.stream;
  ASSERT_FALSE(stream.empty());
  EXPECT_NEAR(stream.back().cost, optimum, 1e-9 * optimum);
  EXPECT_EQ(stream.back().bound, 1.0);
  for (size_t i = 0; i < stream.size(); ++i) {
    const absl::Status valid = ValidatePath(planner.Validator(), Nodes(stream[i]), stream[i].cost, States(stream[i]));
    EXPECT_TRUE(valid.ok()) << "update " << i << ": " << valid;
    EXPECT_LE(stream[i].cost, stream[i].bound * optimum * (1 + 1e-9));
    if (i > 0) {
      EXPECT_LE(stream[i].cost, stream[i - 1].cost);
    }
  }
}

// An infeasible run: INFEASIBLE with a reason, nothing streamed.
inline void ExpectInfeasible(const ConfigRun& run) {
  SCOPED_TRACE(std::string(PlannerConfigName(run.config)));
  ASSERT_TRUE(run.outcome.ok()) << run.outcome.status();
  EXPECT_EQ(run.outcome->status, search::SearchStatus::kInfeasible);
  EXPECT_FALSE(run.outcome->reason.empty());
  EXPECT_TRUE(run.stream.empty());
}

// One NO_LLM plan from `start` ends as `oracle` did: INFEASIBLE, or OPTIMAL at its cost (relative 1e-9).
inline void ExpectPlanEndsAtTheOracle(MissionPlanner& planner, scene::NodeIndex start, const OracleResult& oracle) {
  PlanOptions options;
  options.config = PlannerConfig::kNoLlm;
  auto outcome = planner.Plan(start, options, nullptr);
  ASSERT_TRUE(outcome.ok()) << outcome.status();
  if (!oracle.feasible) {
    EXPECT_EQ(outcome->status, search::SearchStatus::kInfeasible);
    return;
  }
  ASSERT_EQ(outcome->status, search::SearchStatus::kOptimal);
  EXPECT_NEAR(outcome->best.cost, oracle.cost, 1e-9 * oracle.cost);
}

// h_LTL's consistency, h(v, q) <= c(v, t) + h(t, T(q, l(t))), on every anchor edge out of every `node_stride`-th
// node, for the automaton states `states` (empty: every live one).
struct EdgeCheck {
  uint64_t checked = 0, violations = 0;
};
inline EdgeCheck CheckHeuristicConsistency(const MissionPlanner& planner, uint32_t node_stride,
                                           std::vector<uint32_t> states = {}) {
  const ProductGraph& g = planner.graph();
  const AutomatonTable& a = planner.automaton();
  const LtlHeuristic& h = planner.ltl_heuristic();
  if (states.empty()) {
    for (uint32_t q = 0; q < a.num_states; ++q) {
      if (!a.dead[q]) states.push_back(q);
    }
  }
  EdgeCheck out;
  for (uint32_t v = 0; v < g.num_nodes(); v += node_stride) {
    for (uint32_t q : states) {
      const double hv = h.NodeValue(v, q);
      for (uint64_t e = g.edge_offsets[v]; e < g.edge_offsets[v + 1]; ++e) {
        const uint32_t t = g.edge_targets[e];
        const uint32_t tq = a.Next(q, g.node_label[t]);
        if (a.dead[tq]) continue;
        ++out.checked;
        if (hv > g.edge_costs[e] + h.NodeValue(t, tq)) ++out.violations;
      }
    }
  }
  return out;
}

}  // namespace sgplan::plan::testing

#endif  // SGPLAN_TESTS_PLAN_PLAN_STREAM_CHECKS_H_
