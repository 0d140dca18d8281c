// The abstract planning domain and heuristic interfaces the anytime search runs on. The search never sees scene
// or automaton types: states are dense integer ids, successors come per resolution level, and heuristics are
// functions of a state id. Level 0 is the finest (occupancy) level, whose actions are the anchor's actions.
#ifndef SGPLAN_CORE_SEARCH_SEARCH_DOMAIN_H_
#define SGPLAN_CORE_SEARCH_SEARCH_DOMAIN_H_

#include <cstdint>
#include <vector>

namespace sgplan::search {

using StateId = uint32_t;
inline constexpr StateId kNoState = UINT32_MAX;

// One action's outcome. `action` is opaque to the search and handed back for path reconstruction.
struct Successor {
  StateId state;
  double cost;
  uint32_t action;
};

class SearchDomain {
 public:
  virtual ~SearchDomain() = default;
  // Upper bound (exclusive) of the state ids; ids are < 2^32 - 1.
  virtual uint64_t NumStates() const = 0;
  // Levels 0 .. NumLevels()-1.
  virtual int NumLevels() const = 0;
  // Whether the state belongs to the level's state set X_r (level 0 holds every state).
  virtual bool InLevel(int level, StateId state) const = 0;
  // Appends the successors of `state` under the level's actions. Non-const: domains may build data lazily.
  virtual void Successors(int level, StateId state, std::vector<Successor>* out) = 0;
  virtual bool IsGoal(StateId state) const = 0;
  // The cost of an action Successors() produced from `from` to `to` (for exact path costs after parents changed).
  virtual double ActionCost(StateId from, uint32_t action, StateId to) = 0;
};

// A heuristic: estimated cost-to-goal of a state; +inf means no goal is reachable from it.
class Heuristic {
 public:
  virtual ~Heuristic() = default;
  virtual double Value(StateId state) = 0;
};

}  // namespace sgplan::search

#endif  // SGPLAN_CORE_SEARCH_SEARCH_DOMAIN_H_
