// Dot and JSON renderings of a Dfa, and compact transition labels (cube covers by Shannon splitting on the
// propositions in order).
#include "core/ltl/dfa_export.h"

#include <nlohmann/json.hpp>

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"

namespace sgplan::ltl {
namespace {

struct Literal {
  size_t bit;
  bool positive;
};

// Covers {mask : Next(from, mask) == to} with cubes. `candidates` are the listed masks consistent with the fixed
// bits (for full alphabets: all masks); masks outside the list go to `other` (or nowhere when has_other is false).
class CubeCover {
 public:
  CubeCover(const Dfa& dfa, uint32_t from, uint32_t to) : dfa_(dfa), from_(from), to_(to) {}

  std::vector<std::vector<Literal>> Run() {
    std::vector<uint64_t> candidates;
    const size_t k = dfa_.propositions().size();
    bool has_other = false;
    if (dfa_.alphabet().full) {
      for (uint64_t m = 0; m < (uint64_t{1} << k); ++m) candidates.push_back(m);
    } else {
      candidates = dfa_.alphabet().listed;
      has_other = true;
    }
    other_goes_to_target_ = has_other && dfa_.NextByLetter(from_, dfa_.num_letters() - 1) == to_;
    std::vector<Literal> prefix;
    Split(0, candidates, has_other, prefix);
    return cubes_;
  }

 private:
  // Masks in the subspace fixed by `prefix` (bits < bit), with `candidates` the listed ones in it.
  void Split(size_t bit, const std::vector<uint64_t>& candidates, bool has_other, std::vector<Literal>& prefix) {
    const size_t k = dfa_.propositions().size();
    const size_t free_bits = k - bit;
    const bool full_subspace = !has_other || (free_bits < 63 && candidates.size() == (uint64_t{1} << free_bits));
    size_t hits = 0;
    for (uint64_t m : candidates) hits += dfa_.Next(from_, m) == to_;
    const bool others_present = !full_subspace;
    if (hits == 0 && (!others_present || !other_goes_to_target_)) return;  // nothing here leads to `to`
    if (hits == candidates.size() && (!others_present || other_goes_to_target_)) {
      cubes_.push_back(prefix);
      return;
    }
    std::vector<uint64_t> low, high;
    for (uint64_t m : candidates) ((m >> bit) & 1 ? high : low).push_back(m);
    prefix.push_back({bit, false});
    Split(bit + 1, low, has_other, prefix);
    prefix.back().positive = true;
    Split(bit + 1, high, has_other, prefix);
    prefix.pop_back();
  }

  const Dfa& dfa_;
  uint32_t from_, to_;
  bool other_goes_to_target_ = false;
  std::vector<std::vector<Literal>> cubes_;
};

// A DOT quoted string (DOT escapes only the quote; backslashes and newlines are kept as escapes).
std::string DotString(absl::string_view s) {
  return absl::StrCat("\"", absl::StrReplaceAll(s, {{"\\", "\\\\"}, {"\"", "\\\""}, {"\n", "\\n"}}), "\"");
}

}  // namespace

namespace {

// Merges cubes that differ in the sign of exactly one literal (a&b | !a&b -> b) until none do.
std::vector<std::vector<Literal>> MergeCubes(const std::vector<std::vector<Literal>>& input) {
  std::vector<std::pair<uint64_t, uint64_t>> cubes;  // (care bits, values)
  for (const auto& cube : input) {
    uint64_t care = 0, value = 0;
    for (const Literal& l : cube) care |= uint64_t{1} << l.bit, value |= uint64_t{l.positive} << l.bit;
    cubes.push_back({care, value});
  }
  bool merged = true;
  while (merged) {
    merged = false;
    for (size_t i = 0; i < cubes.size() && !merged; ++i) {
      for (size_t j = i + 1; j < cubes.size() && !merged; ++j) {
        const uint64_t diff = cubes[i].second ^ cubes[j].second;
        if (cubes[i].first == cubes[j].first && diff != 0 && (diff & (diff - 1)) == 0) {
          cubes[i] = {cubes[i].first & ~diff, cubes[i].second & ~diff};
          cubes.erase(cubes.begin() + j);
          merged = true;
        }
      }
    }
  }
  std::vector<std::vector<Literal>> out;
  for (const auto& [care, value] : cubes) {
    std::vector<Literal> cube;
    for (size_t bit = 0; bit < 64; ++bit) {
      if ((care >> bit) & 1) cube.push_back({bit, ((value >> bit) & 1) != 0});
    }
    out.push_back(std::move(cube));
  }
  return out;
}

}  // namespace

std::string TransitionLabel(const Dfa& dfa, uint32_t from, uint32_t to, bool use_indices) {
  const auto cubes = MergeCubes(CubeCover(dfa, from, to).Run());
  if (cubes.empty()) return use_indices ? "f" : "false";
  std::vector<std::string> terms;
  for (const auto& cube : cubes) {
    if (cube.empty()) return use_indices ? "t" : "true";
    std::vector<std::string> literals;
    for (const Literal& l : cube) {
      literals.push_back(
          absl::StrCat(l.positive ? "" : "!", use_indices ? absl::StrCat(l.bit) : dfa.propositions()[l.bit]));
    }
    terms.push_back(absl::StrJoin(literals, "&"));
  }
  return absl::StrJoin(terms, " | ");
}

std::vector<uint32_t> Successors(const Dfa& dfa, uint32_t state) {
  std::vector<uint32_t> out;
  for (uint32_t a = 0; a < dfa.num_letters(); ++a) out.push_back(dfa.NextByLetter(state, a));
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::string ToDot(const Dfa& dfa) {
  std::string out = "digraph dfa {\n  rankdir=LR;\n  start [shape=point];\n";
  for (uint32_t q = 0; q < dfa.num_states(); ++q) {
    absl::StrAppend(&out, "  ", q, " [shape=", dfa.is_accepting(q) ? "doublecircle" : "circle",
                    dfa.is_sink(q) ? ", style=dashed" : "", "];\n");
  }
  absl::StrAppend(&out, "  start -> ", dfa.initial_state(), ";\n");
  for (uint32_t q = 0; q < dfa.num_states(); ++q) {
    for (uint32_t t : Successors(dfa, q)) {
      absl::StrAppend(&out, "  ", q, " -> ", t, " [label=", DotString(TransitionLabel(dfa, q, t, false)), "];\n");
    }
  }
  return out + "}\n";
}

std::string ToJson(const Dfa& dfa) {
  // nlohmann-json escapes every character JSON needs escaped (tabs and control characters included).
  nlohmann::ordered_json states = nlohmann::ordered_json::array();
  for (uint32_t q = 0; q < dfa.num_states(); ++q) {
    nlohmann::ordered_json transitions = nlohmann::ordered_json::array();
    for (uint32_t t : Successors(dfa, q)) {
      transitions.push_back({{"to", t}, {"label", TransitionLabel(dfa, q, t, false)}});
    }
    states.push_back(
        {{"id", q}, {"accepting", dfa.is_accepting(q)}, {"sink", dfa.is_sink(q)}, {"transitions", transitions}});
  }
  nlohmann::ordered_json out = {
      {"propositions", dfa.propositions()}, {"initial", dfa.initial_state()}, {"states", states}};
  return out.dump(2) + "\n";
}

}  // namespace sgplan::ltl
