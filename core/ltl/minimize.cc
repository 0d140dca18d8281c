// Moore partition refinement. States are first restricted to those reachable from the initial state; blocks are
// refined by (block, successor blocks) signatures until stable; the result is renumbered in breadth-first order
// from the initial state, so equal languages give identical automata.
#include <deque>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_cat.h"
#include "core/common/interrupt.h"
#include "core/ltl/dfa.h"

namespace sgplan::ltl {

namespace {

// Polls `stop` once per common::Interrupt::kPollEvery table entries visited, whatever the alphabet's width.
class WorkMeter {
 public:
  explicit WorkMeter(const common::Interrupt* stop) : stop_(stop) {}
  bool Charge(uint32_t entries) {
    if (stop_ == nullptr) return false;
    work_ += entries;
    if (work_ < common::Interrupt::kPollEvery) return false;
    work_ = 0;
    return stop_->Stopped();
  }

 private:
  const common::Interrupt* stop_;
  uint64_t work_ = 0;
};

}  // namespace

Dfa Minimize(const Dfa& dfa) { return *Minimize(dfa, nullptr); }  // without a stop it cannot fail

absl::StatusOr<Dfa> Minimize(const Dfa& dfa, const common::Interrupt* stop) {
  WorkMeter meter(stop);
  auto stopped = [&](size_t rounds) {
    return stop->ToStatus(absl::StrCat(rounds, " refinement rounds over ", dfa.num_states(), " states"),
                          "automaton minimisation");
  };
  const uint32_t letters = dfa.num_letters();
  // Reachable states, in BFS order.
  std::vector<uint32_t> order;
  std::vector<int64_t> index(dfa.num_states(), -1);
  order.push_back(dfa.initial_state());
  index[dfa.initial_state()] = 0;
  for (size_t i = 0; i < order.size(); ++i) {
    if (meter.Charge(letters)) return stopped(0);
    for (uint32_t a = 0; a < letters; ++a) {
      const uint32_t t = dfa.NextByLetter(order[i], a);
      if (index[t] < 0) index[t] = static_cast<int64_t>(order.size()), order.push_back(t);
    }
  }
  const size_t n = order.size();
  std::vector<uint32_t> next(n * letters);
  for (size_t i = 0; i < n; ++i) {
    if (meter.Charge(letters)) return stopped(0);
    for (uint32_t a = 0; a < letters; ++a)
      next[i * letters + a] = static_cast<uint32_t>(index[dfa.NextByLetter(order[i], a)]);
  }

  std::vector<uint32_t> block(n);
  size_t num_blocks = 0;
  {
    bool any[2] = {false, false};
    for (size_t i = 0; i < n; ++i) any[dfa.is_accepting(order[i])] = true;
    for (size_t i = 0; i < n; ++i) block[i] = (any[0] && any[1]) ? (dfa.is_accepting(order[i]) ? 1 : 0) : 0;
    num_blocks = (any[0] && any[1]) ? 2 : 1;
  }
  std::vector<uint32_t> signature(letters + 1);
  for (size_t round = 1;; ++round) {
    absl::flat_hash_map<std::vector<uint32_t>, uint32_t> ids;
    std::vector<uint32_t> refined(n);
    for (size_t i = 0; i < n; ++i) {
      if (meter.Charge(letters)) return stopped(round);
      signature[0] = block[i];
      for (uint32_t a = 0; a < letters; ++a) signature[a + 1] = block[next[i * letters + a]];
      auto [it, inserted] = ids.try_emplace(signature, static_cast<uint32_t>(ids.size()));
      refined[i] = it->second;
    }
    block.swap(refined);
    if (ids.size() == num_blocks) break;
    num_blocks = ids.size();
  }

  // Renumber blocks in BFS order from the initial state's block.
  std::vector<int64_t> number(num_blocks, -1);
  std::vector<size_t> representative;
  number[block[0]] = 0;
  representative.push_back(0);
  for (size_t k = 0; k < representative.size(); ++k) {
    const size_t i = representative[k];
    for (uint32_t a = 0; a < letters; ++a) {
      const uint32_t b = block[next[i * letters + a]];
      if (number[b] < 0)
        number[b] = static_cast<int64_t>(representative.size()), representative.push_back(next[i * letters + a]);
    }
  }
  std::vector<uint32_t> table(representative.size() * letters);
  std::vector<bool> accepting(representative.size());
  for (size_t k = 0; k < representative.size(); ++k) {
    const size_t i = representative[k];
    accepting[k] = dfa.is_accepting(order[i]);
    for (uint32_t a = 0; a < letters; ++a)
      table[k * letters + a] = static_cast<uint32_t>(number[block[next[i * letters + a]]]);
  }
  return Dfa::Create(dfa.propositions(), dfa.alphabet(), 0, std::move(table), std::move(accepting));
}

}  // namespace sgplan::ltl
