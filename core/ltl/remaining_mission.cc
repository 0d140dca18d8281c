// Backward Dijkstra over (state, previous letter) pairs, so that costs may depend on the letter just read.
#include "core/ltl/remaining_mission.h"

#include <queue>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/common/interrupt.h"
#include "core/common/status_macros.h"

namespace sgplan::ltl {

std::string DescribeLetter(const std::vector<std::string>& propositions, uint64_t mask) {
  std::vector<std::string> parts;
  for (size_t i = 0; i < propositions.size(); ++i) {
    if (!((mask >> i) & 1)) continue;
    const std::string& p = propositions[i];
    // `enter(room_13)` reads as "enter room_13".
    const size_t open = p.find('(');
    if (open != std::string::npos && open > 0 && p.back() == ')') {
      parts.push_back(absl::StrCat(p.substr(0, open), " ", p.substr(open + 1, p.size() - open - 2)));
    } else {
      parts.push_back(p);
    }
  }
  return parts.empty() ? "move on" : absl::StrJoin(parts, " and ");
}

std::string DescribeWord(const std::vector<std::string>& propositions, absl::Span<const uint64_t> masks) {
  std::vector<std::string> parts;
  for (uint64_t m : masks) parts.push_back(DescribeLetter(propositions, m));
  return absl::StrJoin(parts, ", then ");
}

namespace {

// `stop`'s polling through the search and its error, which names the automaton's size.
struct SearchStop {
  const Dfa& dfa;
  const common::Interrupt* stop;
  uint32_t poll = 0;

  bool Stopped() { return stop != nullptr && stop->Poll(poll); }
  absl::Status Status() const {
    return stop->ToStatus(absl::StrCat(dfa.num_states(), " automaton states"), "the remaining missions' search");
  }
};

// step[p * L + l]: the cost of reading letter l after letter p (p = L: none read yet); 1 each without `cost`.
absl::StatusOr<std::vector<double>> StepCosts(size_t L, const LetterStepCost& cost) {
  const size_t P = L + 1;  // previous-letter slots; slot L = none read yet
  std::vector<double> step(P * L, 1.0);
  if (cost) {
    for (size_t p = 0; p < P; ++p) {
      for (size_t l = 0; l < L; ++l) {
        const double c = cost(p == L ? kNoLetter : static_cast<uint32_t>(p), static_cast<uint32_t>(l));
        if (!(c >= 0)) {
          return absl::InvalidArgumentError(absl::StrCat("remaining mission: cost from letter ",
                                                         p == L ? std::string("(start)") : absl::StrCat(p),
                                                         " to letter ", l, " is ", c, "; costs must be >= 0"));
        }
        step[p * L + l] = c;
      }
    }
  }
  return step;
}

// The automaton's transitions over the letters, forward and reversed per (target, letter) as CSR.
struct LetterTransitions {
  std::vector<uint32_t> target;   // [q * L + l]: the state after reading letter l in q
  std::vector<uint32_t> offsets;  // [q * L + l]: start of the states that reach q by letter l, in `sources`
  std::vector<uint32_t> sources;
};

// Tabulates them for the given letters.
LetterTransitions TransitionsOver(const Dfa& dfa, absl::Span<const uint64_t> letters) {
  const size_t n = dfa.num_states();
  const size_t L = letters.size();
  std::vector<uint32_t> target(n * L);
  std::vector<uint32_t> offsets(n * L + 1, 0);
  for (size_t q = 0; q < n; ++q) {
    for (size_t l = 0; l < L; ++l) {
      target[q * L + l] = dfa.Next(static_cast<uint32_t>(q), letters[l]);
      ++offsets[target[q * L + l] * L + l + 1];
    }
  }
  for (size_t i = 1; i < offsets.size(); ++i) offsets[i] += offsets[i - 1];
  std::vector<uint32_t> sources(n * L);
  {
    std::vector<uint32_t> fill(offsets.begin(), offsets.end() - 1);
    for (size_t q = 0; q < n; ++q) {
      for (size_t l = 0; l < L; ++l) sources[fill[target[q * L + l] * L + l]++] = static_cast<uint32_t>(q);
    }
  }
  return LetterTransitions{std::move(target), std::move(offsets), std::move(sources)};
}

// Node (q, p) = in state q with previous letter p. dist = cost to acceptance; choice = the letter to read.
struct CostsToAcceptance {
  std::vector<double> dist;
  std::vector<uint32_t> choice;
};

// Backward Dijkstra from the accepting states over (state, previous letter) nodes.
absl::StatusOr<CostsToAcceptance> SearchToAcceptance(const Dfa& dfa, size_t L, const double* step,
                                                     const LetterTransitions& transitions, SearchStop& stop) {
  const size_t n = dfa.num_states();
  const size_t P = L + 1;
  const uint32_t* offsets = transitions.offsets.data();
  const uint32_t* sources = transitions.sources.data();
  std::vector<double> dist(n * P, std::numeric_limits<double>::infinity());
  std::vector<uint32_t> choice(n * P, kNoLetter);
  using Item = std::pair<double, size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (size_t q = 0; q < n; ++q) {
    if (!dfa.is_accepting(static_cast<uint32_t>(q))) continue;
    for (size_t p = 0; p < P; ++p) dist[q * P + p] = 0, queue.push({0.0, q * P + p});
  }
  while (!queue.empty()) {
    if (stop.Stopped()) return stop.Status();
    const auto [d, node] = queue.top();
    queue.pop();
    if (d > dist[node]) continue;
    const size_t q2 = node / P, l = node % P;
    if (l == L) continue;  // "no letter read yet" is never the result of reading one
    for (uint32_t i = offsets[q2 * L + l]; i < offsets[q2 * L + l + 1]; ++i) {
      const size_t q = sources[i];
      for (size_t p = 0; p < P; ++p) {
        const double candidate = d + step[p * L + l];
        if (candidate < dist[q * P + p]) {
          dist[q * P + p] = candidate;
          choice[q * P + p] = static_cast<uint32_t>(l);
          queue.push({candidate, q * P + p});
        }
      }
    }
  }
  return CostsToAcceptance{std::move(dist), std::move(choice)};
}

// Each state's mission: its cost, and the letters of its cheapest word followed from the state with none read.
absl::StatusOr<std::vector<RemainingMission>> ReadMissions(const Dfa& dfa, absl::Span<const uint64_t> letters,
                                                           const LetterTransitions& transitions,
                                                           const CostsToAcceptance& to_go, SearchStop& stop) {
  const size_t n = dfa.num_states();
  const size_t L = letters.size();
  const size_t P = L + 1;
  std::vector<RemainingMission> out(n);
  for (size_t q = 0; q < n; ++q) {
    if (stop.Stopped()) return stop.Status();
    RemainingMission& r = out[q];
    size_t node = q * P + L;
    r.cost = to_go.dist[node];
    r.reachable = r.cost < std::numeric_limits<double>::infinity();
    if (!r.reachable) {
      r.text = "impossible";
      continue;
    }
    while (!dfa.is_accepting(static_cast<uint32_t>(node / P))) {
      const uint32_t l = to_go.choice[node];
      r.letters.push_back(l);
      r.masks.push_back(letters[l]);
      node = transitions.target[(node / P) * L + l] * P + l;
    }
    r.text = r.letters.empty() ? "done" : DescribeWord(dfa.propositions(), r.masks);
  }
  return out;
}

}  // namespace

absl::StatusOr<std::vector<RemainingMission>> ComputeRemainingMissions(const Dfa& dfa,
                                                                       absl::Span<const uint64_t> letters,
                                                                       const LetterStepCost& cost,
                                                                       const common::Interrupt* stop) {
  SearchStop search_stop{dfa, stop};
  if (letters.empty()) return absl::InvalidArgumentError("remaining mission: the letter list is empty");
  SGPLAN_ASSIGN_OR_RETURN(const std::vector<double> step, StepCosts(letters.size(), cost));
  const LetterTransitions transitions = TransitionsOver(dfa, letters);
  SGPLAN_ASSIGN_OR_RETURN(const CostsToAcceptance to_go,
                          SearchToAcceptance(dfa, letters.size(), step.data(), transitions, search_stop));
  return ReadMissions(dfa, letters, transitions, to_go, search_stop);
}

}  // namespace sgplan::ltl
