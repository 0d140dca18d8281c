// Backward Dijkstra over (state, previous letter) pairs, so that costs may depend on the letter just read.
#include "core/ltl/remaining_mission.h"

#include <queue>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/common/interrupt.h"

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

absl::StatusOr<std::vector<RemainingMission>> ComputeRemainingMissions(const Dfa& dfa,
                                                                       absl::Span<const uint64_t> letters,
                                                                       const LetterStepCost& cost,
                                                                       const common::Interrupt* stop) {
  uint32_t poll = 0;
  auto stopped = [&] { return stop != nullptr && stop->Poll(poll); };
  auto stop_status = [&] {
    return stop->ToStatus(absl::StrCat(dfa.num_states(), " automaton states"), "the remaining missions' search");
  };
  if (letters.empty()) return absl::InvalidArgumentError("remaining mission: the letter list is empty");
  const size_t n = dfa.num_states();
  const size_t L = letters.size();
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
  // Reverse transitions per (target, letter): CSR.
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
  // Node (q, p) = in state q with previous letter p. dist = cost to acceptance; choice = the letter to read.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(n * P, inf);
  std::vector<uint32_t> choice(n * P, kNoLetter);
  using Item = std::pair<double, size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (size_t q = 0; q < n; ++q) {
    if (!dfa.is_accepting(static_cast<uint32_t>(q))) continue;
    for (size_t p = 0; p < P; ++p) dist[q * P + p] = 0, queue.push({0.0, q * P + p});
  }
  while (!queue.empty()) {
    if (stopped()) return stop_status();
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
  std::vector<RemainingMission> out(n);
  for (size_t q = 0; q < n; ++q) {
    if (stopped()) return stop_status();
    RemainingMission& r = out[q];
    size_t node = q * P + L;
    r.cost = dist[node];
    r.reachable = r.cost < inf;
    if (!r.reachable) {
      r.text = "impossible";
      continue;
    }
    while (!dfa.is_accepting(static_cast<uint32_t>(node / P))) {
      const uint32_t l = choice[node];
      r.letters.push_back(l);
      r.masks.push_back(letters[l]);
      node = target[(node / P) * L + l] * P + l;
    }
    r.text = r.letters.empty() ? "done" : DescribeWord(dfa.propositions(), r.masks);
  }
  return out;
}

}  // namespace sgplan::ltl
