#include "core/plan/llm_heuristic.h"

#include <cmath>

namespace sgplan::plan {

double LlmHeuristic::Value(search::StateId state) {
  const uint32_t node = layout_.NodeOf(state);
  const uint32_t q = layout_.QOf(state);
  if (automaton_.accepting[q]) return 0.0;
  const int32_t room = node_room_[node];
  if (room >= 0) {
    const double c = cost_[static_cast<size_t>(room) * nq_ + q];
    if (!std::isnan(c)) return c;
  }
  return fallback_ != nullptr ? fallback_->Value(state) : 0.0;
}

double LlmHeuristic::Coverage() const {
  if (cost_.empty()) return 0.0;
  size_t have = 0;
  for (double c : cost_) have += std::isnan(c) ? 0 : 1;
  return static_cast<double>(have) / static_cast<double>(cost_.size());
}

}  // namespace sgplan::plan
