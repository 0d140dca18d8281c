#include "core/plan/ltl_heuristic.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <thread>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"

namespace sgplan::plan {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Distances are summed in a different order than the search sums edge costs; shrinking h by this factor keeps
// h(s) <= c(s, s') + h(s') exact under floating-point rounding (a positively scaled consistent heuristic stays
// consistent) at no measurable loss of strength.
constexpr double kRoundingShrink = 1.0 - 1e-10;

// The stop's error, naming the distance fields finished and, once per-state fields were due, how many of those.
absl::Status StopStatus(const DistanceFields& fields, const common::Interrupt* stop, size_t rows_done,
                        size_t rows_total) {
  std::string done = absl::StrCat(fields.num_computed(), " of ", fields.num_sources(), " distance fields");
  if (rows_total > 0) absl::StrAppend(&done, " and ", rows_done, " of ", rows_total, " h_LTL per-state fields");
  return stop->ToStatus(done);
}

// Successors of each row state over the occurring labels, as the states whose rows they read (moves within the
// cost class and dead targets left out), sorted and distinct.
std::vector<std::vector<uint32_t>> RowSuccessors(const AutomatonTable& automaton, const std::vector<uint32_t>& rows,
                                                 const std::vector<uint32_t>& row_state) {
  const uint32_t nl = automaton.num_labels;
  std::vector<std::vector<uint32_t>> succ(automaton.num_states);
  for (uint32_t q : rows) {
    for (uint32_t l = 0; l < nl; ++l) {
      const uint32_t t = automaton.Next(q, l);
      if (automaton.cost_class[t] != automaton.cost_class[q] && !automaton.dead[t]) succ[q].push_back(row_state[t]);
    }
    std::sort(succ[q].begin(), succ[q].end());
    succ[q].erase(std::unique(succ[q].begin(), succ[q].end()), succ[q].end());
  }
  return succ;
}

// A post-order DFS over the candidate states puts every state after the states it leads to, so one pass is exact
// when there is no cycle; *cyclic tells whether there is one.
std::vector<uint32_t> PostOrder(const std::vector<uint32_t>& rows, const std::vector<std::vector<uint32_t>>& succ,
                                const std::vector<uint8_t>& candidate, bool* cyclic) {
  std::vector<uint8_t> mark(succ.size(), 0);  // 0 new, 1 on the stack, 2 done
  std::vector<uint32_t> order;
  for (uint32_t root : rows) {
    if (mark[root]) continue;
    std::vector<std::pair<uint32_t, size_t>> stack = {{root, 0}};
    mark[root] = 1;
    while (!stack.empty()) {
      auto& [q, i] = stack.back();
      if (i < succ[q].size()) {
        const uint32_t t = succ[q][i++];
        if (mark[t] == 1) *cyclic = true;
        if (mark[t] == 0 && candidate[t]) {
          mark[t] = 1;
          stack.push_back({t, 0});
        }
        continue;
      }
      mark[q] = 2;
      order.push_back(q);
      stack.pop_back();
    }
  }
  return order;
}

// The live states a run from the initial state can reach over the scene's labels. A plan from the mission's
// start only ever meets these, so only they need a per-state field.
std::vector<uint8_t> ReachableLiveStates(const AutomatonTable& automaton) {
  std::vector<uint8_t> seen(automaton.num_states, 0);
  if (automaton.num_states == 0 || automaton.dead[automaton.initial]) return seen;
  std::vector<uint32_t> stack = {automaton.initial};
  seen[automaton.initial] = 1;
  while (!stack.empty()) {
    const uint32_t q = stack.back();
    stack.pop_back();
    for (uint32_t l = 0; l < automaton.num_labels; ++l) {
      const uint32_t t = automaton.Next(q, l);
      if (seen[t] || automaton.dead[t]) continue;
      seen[t] = 1;
      stack.push_back(t);
    }
  }
  return seen;
}

}  // namespace

absl::StatusOr<std::unique_ptr<LtlHeuristic>> LtlHeuristic::Build(
    const ProductGraph& graph, const AutomatonTable& automaton, std::span<const uint64_t> label_masks,
    std::span<const int> proposition_fields, LabelDistance mode, DistanceFields& fields,
    const LtlHeuristicOptions& options, const common::Interrupt* stop) {
  const auto t0 = std::chrono::steady_clock::now();
  if (label_masks.size() != automaton.num_labels || graph.num_labels != automaton.num_labels) {
    return absl::InvalidArgumentError(absl::StrCat("label counts disagree: ", label_masks.size(), " masks, ",
                                                   graph.num_labels, " in the graph, ", automaton.num_labels,
                                                   " in the automaton table"));
  }
  std::unique_ptr<LtlHeuristic> h(new LtlHeuristic());
  h->accepting_ = automaton.accepting;
  h->dead_ = automaton.dead;
  h->num_q_ = automaton.num_states;
  h->mode_ = mode;
  h->label_bound_ = options.label_abstraction;
  h->FindActiveLabels(automaton);
  h->layout_.num_nodes = static_cast<uint32_t>(graph.num_nodes());
  if (h->label_bound_) {
    SGPLAN_RETURN_IF_ERROR(
        h->BuildLabelAbstraction(graph, automaton, label_masks, proposition_fields, fields, options, stop));
  }
  if (stop != nullptr && stop->Stopped()) return StopStatus(fields, stop, 0, 0);
  size_t rows_done = 0, rows_total = 0;
  const auto t1 = std::chrono::steady_clock::now();
  if (options.product_fields &&
      !h->BuildProductFields(graph, automaton, fields, options, stop, &rows_done, &rows_total)) {
    return StopStatus(fields, stop, rows_done, rows_total);
  }
  if (!h->exact_on_reachable_ && h->label_bound_) h->CopyColumnsNodeMajor();
  h->product_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  h->build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return h;
}

absl::Status LtlHeuristic::BuildLabelAbstraction(const ProductGraph& graph, const AutomatonTable& automaton,
                                                 std::span<const uint64_t> label_masks,
                                                 std::span<const int> proposition_fields, DistanceFields& fields,
                                                 const LtlHeuristicOptions& options, const common::Interrupt* stop) {
  if (mode_ == LabelDistance::kEuclidean && !options.position) {
    return absl::InvalidArgumentError("label_distance EUCLIDEAN needs node positions (LtlHeuristicOptions.position)");
  }
  if (mode_ == LabelDistance::kPerProposition || mode_ == LabelDistance::kEuclidean) {
    SGPLAN_RETURN_IF_ERROR(FillPropositionColumns(graph, label_masks, proposition_fields, fields, options, stop));
  } else {
    SGPLAN_RETURN_IF_ERROR(FillLabelColumns(graph, fields, stop));
  }
  SolveLabelAbstraction(automaton, LabelStepCosts(graph));
  return absl::OkStatus();
}

// Active labels: those that move some live automaton state.
void LtlHeuristic::FindActiveLabels(const AutomatonTable& automaton) {
  const uint32_t nq = automaton.num_states;
  const uint32_t nl = automaton.num_labels;
  active_index_.assign(nl, -1);
  for (uint32_t l = 0; l < nl; ++l) {
    bool moves = false;
    for (uint32_t q = 0; q < nq && !moves; ++q) moves = !automaton.dead[q] && automaton.Next(q, l) != q;
    if (moves) {
      active_index_[l] = static_cast<int32_t>(active_.size());
      active_.push_back(l);
    }
  }
}

// One column per proposition the active labels use: its distance field, or for kEuclidean the straight-line
// distance to its nodes, scaled.
absl::Status LtlHeuristic::FillPropositionColumns(const ProductGraph& graph, std::span<const uint64_t> label_masks,
                                                  std::span<const int> proposition_fields, DistanceFields& fields,
                                                  const LtlHeuristicOptions& options, const common::Interrupt* stop) {
  const size_t n = graph.num_nodes();
  uint64_t used = 0;
  for (uint32_t l : active_) used |= label_masks[l];
  std::vector<int> used_props;
  for (int p = 0; p < 64; ++p) {
    if (!(used >> p & 1)) continue;
    if (p >= static_cast<int>(proposition_fields.size())) {
      return absl::InvalidArgumentError(absl::StrCat("label mask uses proposition ", p, " but only ",
                                                     proposition_fields.size(), " proposition fields are given"));
    }
    used_props.push_back(p);
  }
  for (uint32_t l : active_) {
    uint64_t m = 0;
    for (size_t i = 0; i < used_props.size(); ++i) {
      if (label_masks[l] >> used_props[i] & 1) m |= uint64_t{1} << i;
    }
    active_mask_.push_back(m);
  }
  width_ = used_props.size();
  const double scale = mode_ == LabelDistance::kEuclidean ? EuclideanScale(graph, options.position) : 1.0;
  for (size_t i = 0; i < used_props.size(); ++i) {
    if (mode_ == LabelDistance::kEuclidean) {
      if (stop != nullptr && stop->Stopped()) return StopStatus(fields, stop, 0, 0);
      auto euclidean = std::make_shared<std::vector<double>>(n);
      EuclideanDistances(fields.source(proposition_fields[used_props[i]]), n, options.position, euclidean->data());
      for (double& x : *euclidean) x *= scale;
      AddColumn(euclidean->data(), euclidean);
      continue;
    }
    const DistanceField* f = fields.TryGet(proposition_fields[used_props[i]], stop);
    if (f == nullptr) return StopStatus(fields, stop, 0, 0);
    AddColumn(f->dist.data(), f->scene);
  }
  return absl::OkStatus();
}

// One column per active label: the distance field of its nodes.
absl::Status LtlHeuristic::FillLabelColumns(const ProductGraph& graph, DistanceFields& fields,
                                            const common::Interrupt* stop) {
  const size_t n = graph.num_nodes();
  const size_t na = active_.size();
  std::vector<std::vector<uint32_t>> label_nodes(na);
  for (uint32_t v = 0; v < n; ++v) {
    const int32_t a = active_index_[graph.node_label[v]];
    if (a >= 0) label_nodes[a].push_back(v);
  }
  width_ = na;
  for (size_t a = 0; a < na; ++a) {
    const DistanceField* f = fields.TryGet(fields.AddSource(std::move(label_nodes[a])), stop);
    if (f == nullptr) return StopStatus(fields, stop, 0, 0);
    AddColumn(f->dist.data(), f->scene);
  }
  return absl::OkStatus();
}

// c_l(a, b) = min over nodes labelled a of D_b.
std::vector<double> LtlHeuristic::LabelStepCosts(const ProductGraph& graph) const {
  const size_t n = graph.num_nodes();
  const size_t na = active_.size();
  std::vector<double> cl(na * na, kInf);
  for (uint32_t v = 0; v < n; ++v) {
    const int32_t a = active_index_[graph.node_label[v]];
    if (a < 0) continue;
    for (size_t b = 0; b < na; ++b) cl[a * na + b] = std::min(cl[a * na + b], Dist(v, b));
  }
  return cl;
}

// g(a, q): fixpoint of Eq. 4 over the label abstraction (Bellman-Ford; |active| x |Q| is small); then next_cost_.
void LtlHeuristic::SolveLabelAbstraction(const AutomatonTable& automaton, const std::vector<double>& cl) {
  const uint32_t nq = automaton.num_states;
  const size_t na = active_.size();
  g_.assign(na * nq, kInf);
  for (size_t a = 0; a < na; ++a) {
    for (uint32_t q = 0; q < nq; ++q) {
      if (automaton.accepting[q]) g_[a * nq + q] = 0.0;
    }
  }
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t a = 0; a < na; ++a) {
      for (uint32_t q = 0; q < nq; ++q) {
        if (automaton.accepting[q] || automaton.dead[q]) continue;
        double best = g_[a * nq + q];
        for (size_t b = 0; b < na; ++b) {
          const uint32_t to = automaton.Next(q, active_[b]);
          const double c = cl[a * na + b] + g_[b * nq + to];
          if (c < best) best = c;
        }
        if (best < g_[a * nq + q]) {
          g_[a * nq + q] = best;
          changed = true;
        }
      }
    }
  }
  next_cost_.assign(static_cast<size_t>(nq) * na, kInf);
  for (uint32_t q = 0; q < nq; ++q) {
    for (size_t a = 0; a < na; ++a) {
      const uint32_t to = automaton.Next(q, active_[a]);
      if (!automaton.dead[to]) next_cost_[q * na + a] = g_[a * nq + to];
    }
  }
}

namespace {

// The states that get a per-state field and the order to build them in. States of one cost class share one field:
// that of the first of them (their row state).
struct RowPlan {
  // The first of each cost class among the live, non-accepting states the initial state reaches: candidates
  // for a field.
  std::vector<uint32_t> rows;
  std::vector<uint32_t> row_state;  // per q: the state whose field it shares (itself when not in a row's class)
  std::vector<uint8_t> candidate;
  bool fits = false;  // a field for every row fits the budget
  std::vector<std::vector<uint32_t>> succ;
  std::vector<uint32_t> order;
  bool cyclic = false;
};

RowPlan PlanRows(const AutomatonTable& automaton, size_t n, const LtlHeuristicOptions& options) {
  RowPlan plan;
  const uint32_t nq = automaton.num_states;
  plan.candidate.assign(nq, 0);
  plan.row_state.resize(nq);
  const std::vector<uint8_t> reachable = ReachableLiveStates(automaton);
  std::vector<int64_t> first_of_class(nq, -1);  // classes are numbered below num_states
  for (uint32_t q = 0; q < nq; ++q) {
    plan.row_state[q] = q;
    if (!reachable[q] || automaton.accepting[q]) continue;
    int64_t& first = first_of_class[automaton.cost_class[q]];
    if (first >= 0) {
      plan.row_state[q] = static_cast<uint32_t>(first);
      continue;
    }
    first = q;
    plan.candidate[q] = 1;
    plan.rows.push_back(q);
  }
  // Every reachable state gets a field, or none does. Partial sets (a down-closed set nearest acceptance first,
  // as budgets allowed before) bought no search a measurable gain where the label abstraction is already tight
  // near acceptance, for up to the whole budget in memory and time (docs/benchmarks.md, "No partial tables").
  plan.fits = options.product_fields_max_bytes / (std::max<size_t>(n, 1) * 8) >= plan.rows.size();
  if (plan.rows.empty() || !plan.fits) return plan;
  plan.succ = RowSuccessors(automaton, plan.rows, plan.row_state);
  plan.order = PostOrder(plan.rows, plan.succ, plan.candidate, &plan.cyclic);
  return plan;
}

}  // namespace

bool LtlHeuristic::ExactByConstruction(const AutomatonTable& automaton, size_t num_nodes,
                                       const LtlHeuristicOptions& options) {
  if (!options.product_fields) return false;
  const RowPlan plan = PlanRows(automaton, num_nodes, options);
  return !plan.rows.empty() && plan.fits && !plan.cyclic;
}

bool LtlHeuristic::BuildProductFields(const ProductGraph& graph, const AutomatonTable& automaton,
                                      DistanceFields& fields, const LtlHeuristicOptions& options,
                                      const common::Interrupt* stop, size_t* rows_done, size_t* rows_total) {
  const size_t n = graph.num_nodes();
  const RowPlan plan = PlanRows(automaton, n, options);
  product_row_.assign(automaton.num_states, -1);
  if (plan.rows.empty() || !plan.fits) {
    product_row_.clear();
    return true;
  }
  *rows_total = plan.rows.size();
  product_.resize(plan.rows.size() * n);  // zeroed (HugeVector): a lower bound every pass raises
  fields.PrepareReverse();
  row_state_ = plan.row_state;
  bool done = false;
  if (!plan.cyclic && options.threads > 1 && plan.order.size() > 1) {
    done = BuildAcyclicRowsInParallel(graph, automaton, fields, plan.rows, plan.succ, plan.candidate, options.threads,
                                      stop, rows_done);
    exact_on_reachable_ = done;
  } else {
    for (size_t i = 0; i < plan.order.size(); ++i) {
      product_row_[plan.order[i]] = static_cast<int32_t>(i);
    }
    const int passes = plan.cyclic ? std::max(1, options.max_cycle_passes) : 1;
    bool converged = false;
    done = BuildRowsInOrder(graph, automaton, fields, plan.order, passes, stop, rows_done, &converged);
    exact_on_reachable_ = done && (!plan.cyclic || converged);
  }
  for (uint32_t q = 0; q < automaton.num_states; ++q) product_row_[q] = product_row_[row_state_[q]];
  row_state_.clear();
  row_state_.shrink_to_fit();
  return done;
}

// Acyclic: a state's field needs only its successors' fields; workers take states whose successors are done.
bool LtlHeuristic::BuildAcyclicRowsInParallel(const ProductGraph& graph, const AutomatonTable& automaton,
                                              DistanceFields& fields, const std::vector<uint32_t>& rows,
                                              const std::vector<std::vector<uint32_t>>& succ,
                                              const std::vector<uint8_t>& candidate, int threads,
                                              const common::Interrupt* stop, size_t* rows_done) {
  const uint32_t nq = automaton.num_states;
  std::vector<int> pending(nq, 0);
  std::vector<std::vector<uint32_t>> preds(nq);
  for (uint32_t q : rows) {
    for (uint32_t t : succ[q]) {
      if (!candidate[t]) continue;
      ++pending[q];
      preds[t].push_back(q);
    }
  }
  std::vector<uint32_t> ready;
  for (uint32_t q : rows) {
    if (pending[q] == 0) ready.push_back(q);
  }
  std::mutex mu;
  std::condition_variable cv;
  size_t next_row = 0, in_flight = 0;
  bool aborted = false;
  auto work = [&] {
    RowScratch scratch;
    std::unique_lock<std::mutex> lock(mu);
    while (true) {
      cv.wait(lock, [&] { return aborted || !ready.empty() || in_flight == 0; });
      if (aborted || ready.empty()) return;
      const uint32_t q = ready.back();
      ready.pop_back();
      product_row_[q] = static_cast<int32_t>(next_row++);
      ++in_flight;
      lock.unlock();
      bool row_stopped = false;
      ComputeProductRow(q, graph, automaton, fields, /*in_place=*/true, scratch, stop, &row_stopped);
      lock.lock();
      --in_flight;
      if (row_stopped) {
        aborted = true;
        cv.notify_all();
        return;
      }
      ++*rows_done;
      for (uint32_t p : preds[q]) {
        if (--pending[p] == 0) ready.push_back(p);
      }
      cv.notify_all();
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  return !aborted;
}

// The rows in `order`, repeated up to `passes` times while some row still changes.
bool LtlHeuristic::BuildRowsInOrder(const ProductGraph& graph, const AutomatonTable& automaton, DistanceFields& fields,
                                    const std::vector<uint32_t>& order, int passes, const common::Interrupt* stop,
                                    size_t* rows_done, bool* converged) {
  RowScratch scratch;
  *converged = false;
  for (int pass = 0; pass < passes; ++pass) {
    bool changed = false;
    for (uint32_t q : order) {
      bool row_stopped = false;
      changed |= ComputeProductRow(q, graph, automaton, fields, /*in_place=*/passes == 1, scratch, stop, &row_stopped);
      if (row_stopped) return false;
      if (pass == 0) ++*rows_done;
    }
    if (!changed) {
      *converged = true;
      break;
    }
  }
  return true;
}

// What arriving at a node labelled l does to state q, per label: stay (within q's cost class, which has one
// cost-to-go), die, or move on to a live state (given as the state whose row it shares).
void LtlHeuristic::RowScratch::SetTransitions(uint32_t q, const AutomatonTable& automaton,
                                              std::span<const uint32_t> row_state) {
  moves.resize(automaton.num_labels);
  for (uint32_t l = 0; l < automaton.num_labels; ++l) {
    const uint32_t t = automaton.Next(q, l);
    moves[l] = automaton.cost_class[t] == automaton.cost_class[q] ? kStays : automaton.dead[t] ? kDies : row_state[t];
  }
}

bool LtlHeuristic::CollectSeeds(uint32_t q, const ProductGraph& graph, const AutomatonTable& automaton,
                                RowScratch& scratch) const {
  const size_t n = graph.num_nodes();
  scratch.SetTransitions(q, automaton, row_state_);
  scratch.passable.resize(n);
  scratch.seed_nodes.clear();
  scratch.seed_values.clear();
  scratch.exits.clear();
  bool kills = false;
  const uint32_t* moves = scratch.moves.data();
  const uint32_t* label = graph.node_label.data();
  uint8_t* passable = scratch.passable.data();
  for (uint32_t v = 0; v < n; ++v) {
    const uint32_t t = moves[label[v]];
    passable[v] = t == RowScratch::kStays;
    if (t == RowScratch::kStays) continue;
    scratch.exits.push_back(v);
    if (t == RowScratch::kDies) {
      kills = true;
      continue;
    }
    scratch.seed_nodes.push_back(v);
    // Every live successor of a row state is a row state too (reachable, not accepting), numbered before any row
    // is computed or, in the parallel build, computed before this one. On a cycle, a row not computed yet still
    // holds its zeros: a lower bound.
    scratch.seed_values.push_back(automaton.accepting[t] ? 0.0
                                                         : product_[static_cast<size_t>(product_row_[t]) * n + v]);
  }
  return kills;
}

bool LtlHeuristic::ComputeProductRow(uint32_t q, const ProductGraph& graph, const AutomatonTable& automaton,
                                     DistanceFields& fields, bool in_place, RowScratch& scratch,
                                     const common::Interrupt* stop, bool* stopped) {
  const size_t n = graph.num_nodes();
  const bool kills = CollectSeeds(q, graph, automaton, scratch);
  double* row = product_.data() + static_cast<size_t>(product_row_[q]) * n;
  // The cost-to-go on arriving at v from state q, written straight into the row when this is its only pass (no
  // second work array to fill and copy); a pass over a cycle compares it with the row first.
  if (!in_place) scratch.next.resize(n);
  double* arrive = in_place ? row : scratch.next.data();
  // Every successor accepting (all seeds 0), no node that kills the run, over the node set of a field already
  // computed (the last step of a sequence): that field.
  const int same =
      !kills && std::all_of(scratch.seed_values.begin(), scratch.seed_values.end(), [](double x) { return x == 0.0; })
          ? fields.FindComputed(scratch.seed_nodes)
          : -1;
  if (scratch.seed_nodes.empty()) {
    std::fill(arrive, arrive + n, kInf);  // q never moves on: nothing to reach
  } else if (same >= 0) {
    const auto& dist = fields.Get(same).dist;
    std::copy(dist.begin(), dist.end(), arrive);
  } else if (!fields.GatedSeededDistances(scratch.seed_nodes, scratch.seed_values, scratch.passable, arrive, stop,
                                          &scratch.workspace)) {
    *stopped = true;
    return false;
  }
  StepOutOfExits(graph, scratch, arrive);
  if (in_place) return true;
  const bool changed = !std::equal(arrive, arrive + n, row);
  if (changed) std::copy(arrive, arrive + n, row);
  return changed;
}

// (v, q) itself, for a v where q does not stay (reached in q from another state): one move on, then arrive. The
// new values are gathered before any is written, since they read the arrival values of neighbouring exits.
void LtlHeuristic::StepOutOfExits(const ProductGraph& graph, RowScratch& scratch, double* arrive) const {
  const uint64_t* off = graph.edge_offsets.data();
  const uint32_t* to = graph.edge_targets.data();
  const double* cost = graph.edge_costs.data();
  scratch.exit_values.resize(scratch.exits.size());
  for (size_t i = 0; i < scratch.exits.size(); ++i) {
    const uint32_t v = scratch.exits[i];
    double value = kInf;
    for (uint64_t e = off[v]; e < off[v + 1]; ++e) value = std::min(value, cost[e] + arrive[to[e]]);
    scratch.exit_values[i] = value;
  }
  for (size_t i = 0; i < scratch.exits.size(); ++i) arrive[scratch.exits[i]] = scratch.exit_values[i];
}

void LtlHeuristic::AddColumn(const double* column, std::shared_ptr<const void> owner) {
  columns_.push_back(column);
  column_owners_.push_back(std::move(owner));
}

void LtlHeuristic::CopyColumnsNodeMajor() {
  // Written in node order, reading each column in order.
  const size_t w = columns_.size();
  node_dist_.resize(layout_.num_nodes * w);
  double* out = node_dist_.data();
  for (size_t v = 0; v < layout_.num_nodes; ++v) {
    for (size_t i = 0; i < w; ++i) *out++ = columns_[i][v];
  }
  for (size_t i = 0; i < w; ++i) columns_[i] = node_dist_.data() + i;
  column_stride_ = w;
  column_owners_.clear();
}

double LtlHeuristic::Dist(uint32_t node, size_t a) const {
  const size_t at = static_cast<size_t>(node) * column_stride_;
  if (mode_ == LabelDistance::kPerLabel) return columns_[a][at];
  double d = 0.0;
  for (uint64_t m = active_mask_[a]; m != 0; m &= m - 1) d = std::max(d, columns_[std::countr_zero(m)][at]);
  return d;
}

double LtlHeuristic::LabelBound(uint32_t node, uint32_t q) const {
  const size_t na = active_.size();
  const double* cost = next_cost_.data() + static_cast<size_t>(q) * na;
  double best = kInf;
  for (size_t a = 0; a < na; ++a) {
    if (cost[a] == kInf) continue;
    const double v = Dist(node, a) + cost[a];
    if (v < best) best = v;
  }
  return best;
}

double LtlHeuristic::NodeValue(uint32_t node, uint32_t q) const {
  if (accepting_[q]) return 0.0;
  if (dead_[q]) return kInf;
  double best = label_bound_ ? LabelBound(node, q) : 0.0;
  if (!product_row_.empty() && product_row_[q] >= 0) {
    best = std::max(best, product_[static_cast<size_t>(product_row_[q]) * layout_.num_nodes + node]);
  }
  return best * kRoundingShrink;
}

double LtlHeuristic::LabelCost(uint32_t label, uint32_t q) const {
  const int32_t a = active_index_[label];
  if (a < 0 || dead_[q]) return kInf;
  return label_bound_ ? g_[static_cast<size_t>(a) * num_q_ + q] : 0.0;
}

size_t LtlHeuristic::MemoryBytes() const {
  // Columns kept as built count as their copy would: they may outlive the fields they belong to (a later scene
  // version's planners inherit this heuristic).
  const size_t columns = node_dist_.empty() ? columns_.size() * layout_.num_nodes : node_dist_.capacity();
  return (columns + g_.capacity() + next_cost_.capacity() + product_.capacity()) * sizeof(double) +
         (active_.capacity() + active_index_.capacity()) * 4 + active_mask_.capacity() * 8;
}

}  // namespace sgplan::plan
