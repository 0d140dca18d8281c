// LTLf -> DFA by progression. A state is a canonical monotone DNF over "obligations" on the next position:
// S(g) = a next position exists and satisfies g (from X, F, U, M), W(g) = no next position, or it satisfies g
// (from N, G, R, W). Reading a letter replaces every obligation by the progression of its formula through that
// letter; a state accepts (the word may end here) when some clause has only W obligations. Canonical DNFs
// (sorted clauses, subsumed clauses removed, S(g) absorbing W(g)) make equal states identical, so exploration
// terminates; Moore minimisation then yields the minimal DFA.
#include "core/ltl/ltlf_to_dfa.h"

#include <algorithm>
#include <deque>

#include "absl/container/flat_hash_map.h"
#include "absl/container/node_hash_map.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/common/status_macros.h"
#include "core/ltl/classify.h"
#include "core/ltl/syntax.h"

namespace sgplan::ltl {
namespace {

using Clause = std::vector<uint32_t>;  // sorted obligation ids
using Dnf = std::vector<Clause>;       // sorted, no clause contains another; {} = false, {{}} = true

Dnf TrueDnf() { return Dnf{Clause{}}; }

class Progressor {
 public:
  Progressor(FormulaStore& store, const std::vector<std::string>& propositions, const common::Interrupt* stop)
      : store_(store), stop_(stop) {
    for (size_t i = 0; i < propositions.size(); ++i) bit_of_atom_name_[propositions[i]] = i;
  }

  // Why the construction must stop: the interrupt fired, or a DNF outgrew kMaxStateClauses. Once halted,
  // And/Canonical return partial results at once and the caller abandons the construction.
  bool halted() const { return halted_; }
  bool too_many_clauses() const { return too_many_clauses_; }
  // One unit of work (a clause merged or compared): polls the interrupt every kPollEvery units.
  bool Tick() {
    if (stop_ != nullptr && stop_->Poll(poll_counter_)) halted_ = true;
    return halted_;
  }

  // Obligation ids: 2 * k + strong for the k-th distinct formula.
  uint32_t Obligation(FormulaId g, bool strong) {
    auto [it, inserted] = formula_slot_.try_emplace(g, static_cast<uint32_t>(formulas_.size()));
    if (inserted) formulas_.push_back(g);
    return 2 * it->second + (strong ? 1 : 0);
  }
  FormulaId FormulaOf(uint32_t obligation) const { return formulas_[obligation / 2]; }
  static bool IsStrong(uint32_t obligation) { return obligation & 1; }

  // prog(g, letter): what the rest of the word must satisfy after `mask` is read at g's position.
  const Dnf& Progress(FormulaId g, uint64_t mask) {
    const uint64_t relevant = mask & RelevantBits(g);
    const auto key = std::make_pair(g, relevant);
    if (auto it = memo_.find(key); it != memo_.end()) return it->second;
    Dnf result = Compute(g, relevant);
    return memo_.emplace(key, std::move(result)).first->second;
  }

  Dnf Or(const Dnf& a, const Dnf& b) {
    Dnf out = a;
    out.insert(out.end(), b.begin(), b.end());
    return Canonical(std::move(out));
  }

  Dnf And(const Dnf& a, const Dnf& b) {
    if (a.size() == 1 && a[0].empty()) return b;  // true & b
    if (b.size() == 1 && b[0].empty()) return a;
    if (a.size() * b.size() > kMaxStateClauses) {  // checked before the product is allocated
      too_many_clauses_ = halted_ = true;
    }
    if (halted_) return Dnf{};
    Dnf out;
    out.reserve(a.size() * b.size());
    for (const Clause& x : a) {
      for (const Clause& y : b) {
        if (Tick()) return out;
        Clause merged;
        merged.reserve(x.size() + y.size());
        std::set_union(x.begin(), x.end(), y.begin(), y.end(), std::back_inserter(merged));
        out.push_back(std::move(merged));
      }
    }
    return Canonical(std::move(out));
  }

  Dnf Canonical(Dnf dnf) {
    if (dnf.size() > kMaxStateClauses) too_many_clauses_ = halted_ = true;
    if (halted_) return Dnf{};
    for (Clause& c : dnf) {
      // S(g) implies W(g): drop W(g) when S(g) is present (ids 2k, 2k+1 are adjacent after sorting).
      Clause kept;
      kept.reserve(c.size());
      for (size_t i = 0; i < c.size(); ++i) {
        if (!IsStrong(c[i]) && i + 1 < c.size() && c[i + 1] == c[i] + 1) continue;
        kept.push_back(c[i]);
      }
      c.swap(kept);
    }
    std::sort(dnf.begin(), dnf.end(),
              [](const Clause& x, const Clause& y) { return x.size() != y.size() ? x.size() < y.size() : x < y; });
    dnf.erase(std::unique(dnf.begin(), dnf.end()), dnf.end());
    Dnf minimal;
    for (Clause& c : dnf) {
      bool subsumed = false;
      for (const Clause& m : minimal) {
        if (Tick()) return minimal;
        if (std::includes(c.begin(), c.end(), m.begin(), m.end())) {
          subsumed = true;
          break;
        }
      }
      if (!subsumed) minimal.push_back(std::move(c));
    }
    std::sort(minimal.begin(), minimal.end());
    return minimal;
  }

  // Propositions (as a mask) that g's progression can depend on.
  uint64_t RelevantBits(FormulaId g) {
    if (auto it = relevant_.find(g); it != relevant_.end()) return it->second;
    const FormulaNode n = store_.node(g);
    uint64_t bits = 0;
    if (n.op == Op::kAtom) {
      bits = uint64_t{1} << bit_of_atom_name_.at(store_.atom_name(n.atom));
    } else if (IsUnary(n.op)) {
      bits = RelevantBits(n.lhs);
    } else if (IsBinary(n.op)) {
      bits = RelevantBits(n.lhs) | RelevantBits(n.rhs);
    }
    relevant_[g] = bits;
    return bits;
  }

 private:
  Dnf Single(FormulaId g, bool strong) { return Dnf{Clause{Obligation(g, strong)}}; }

  Dnf Compute(FormulaId g, uint64_t mask) {
    const FormulaNode n = store_.node(g);
    switch (n.op) {
      case Op::kTrue:
        return TrueDnf();
      case Op::kFalse:
        return Dnf{};
      case Op::kAtom:
        return (mask & RelevantBits(g)) ? TrueDnf() : Dnf{};
      case Op::kNot:  // NNF: operand is an atom
        return (mask & RelevantBits(n.lhs)) ? Dnf{} : TrueDnf();
      case Op::kAnd:
        return And(Progress(n.lhs, mask), Progress(n.rhs, mask));
      case Op::kOr:
        return Or(Progress(n.lhs, mask), Progress(n.rhs, mask));
      case Op::kNext:
        return Single(n.lhs, true);
      case Op::kWeakNext:
        return Single(n.lhs, false);
      case Op::kFinally:  // g | S(F g)
        return Or(Progress(n.lhs, mask), Single(g, true));
      case Op::kGlobally:  // g & W(G g)
        return And(Progress(n.lhs, mask), Single(g, false));
      case Op::kUntil:  // b | (a & S(a U b))
        return Or(Progress(n.rhs, mask), And(Progress(n.lhs, mask), Single(g, true)));
      case Op::kWeakUntil:  // b | (a & W(a W b))
        return Or(Progress(n.rhs, mask), And(Progress(n.lhs, mask), Single(g, false)));
      case Op::kRelease:  // b & (a | W(a R b))
        return And(Progress(n.rhs, mask), Or(Progress(n.lhs, mask), Single(g, false)));
      case Op::kStrongRelease:  // b & (a | S(a M b))
        return And(Progress(n.rhs, mask), Or(Progress(n.lhs, mask), Single(g, true)));
      default:
        return Dnf{};  // not produced by NNF
    }
  }

  FormulaStore& store_;
  const common::Interrupt* stop_;
  uint32_t poll_counter_ = 0;
  bool halted_ = false;
  bool too_many_clauses_ = false;
  absl::flat_hash_map<std::string, size_t> bit_of_atom_name_;
  absl::flat_hash_map<FormulaId, uint32_t> formula_slot_;
  std::vector<FormulaId> formulas_;
  absl::flat_hash_map<FormulaId, uint64_t> relevant_;
  absl::node_hash_map<std::pair<FormulaId, uint64_t>, Dnf> memo_;  // node map: references stay valid
};

// Breadth-first exploration of the progression states from the initial obligation, within the build's limits.
class Exploration {
 public:
  Exploration(Progressor& progressor, const DfaAlphabet& alphabet, size_t num_propositions,
              const DfaBuildOptions& options)
      : progressor_(progressor),
        alphabet_(alphabet),
        options_(options),
        num_letters_(Dfa::NumLetters(alphabet, num_propositions)),
        real_letters_(alphabet.full ? num_letters_ : alphabet.listed.size()) {}

  std::vector<Dnf> state_dnfs;
  std::vector<uint32_t> next;
  uint32_t initial = 0;

  absl::Status Run(FormulaId nnf) {
    initial = Intern(Dnf{Clause{progressor_.Obligation(nnf, true)}});
    const uint32_t reject = alphabet_.full ? 0 : Intern(Dnf{});
    for (uint32_t q = 0; q < state_dnfs.size(); ++q) {
      SGPLAN_RETURN_IF_ERROR(CheckLimits(q + 1));
      next.resize((q + 1) * num_letters_);
      SGPLAN_RETURN_IF_ERROR(ExpandState(q));
      if (!alphabet_.full) next[q * num_letters_ + real_letters_] = reject;
    }
    return absl::OkStatus();
  }

 private:
  uint32_t Intern(Dnf dnf) {
    auto [it, inserted] = state_ids_.try_emplace(dnf, static_cast<uint32_t>(state_dnfs.size()));
    if (inserted) state_dnfs.push_back(std::move(dnf));
    return it->second;
  }

  // Before row `rows - 1` is allocated: the states created so far and the table they need.
  absl::Status CheckLimits(size_t rows) const {
    if (options_.max_states > 0 && state_dnfs.size() > options_.max_states) {
      return absl::ResourceExhaustedError(absl::StrCat("the mission automaton needs more than ", options_.max_states,
                                                       " states (", state_dnfs.size(), " found after expanding ",
                                                       rows - 1, ")"));
    }
    if (options_.max_table_entries > 0 && rows * num_letters_ > options_.max_table_entries) {
      return absl::ResourceExhaustedError(absl::StrCat("the mission automaton's transition table needs more than ",
                                                       options_.max_table_entries, " entries (", rows, " states x ",
                                                       num_letters_, " letters)"));
    }
    return absl::OkStatus();
  }

  absl::Status Halted(uint32_t q) const {
    if (progressor_.too_many_clauses()) {
      return absl::ResourceExhaustedError(absl::StrCat("automaton state ", q, " has more than ", kMaxStateClauses,
                                                       " clauses of obligations: the formula is too large to build"));
    }
    return options_.stop->ToStatus(absl::StrCat(state_dnfs.size(), " automaton states"), "automaton construction");
  }

  // A state's successor depends only on the letter's propositions its obligations mention, so successors are
  // computed once per distinct (mask & relevant) and shared by all letters that agree there.
  absl::Status ExpandState(uint32_t q) {
    const Dnf current = state_dnfs[q];  // copy: Intern() may grow state_dnfs
    uint64_t relevant = 0;
    for (const Clause& clause : current) {
      for (uint32_t o : clause) relevant |= progressor_.RelevantBits(progressor_.FormulaOf(o));
    }
    successor_of_relevant_.clear();
    for (size_t a = 0; a < real_letters_; ++a) {
      if (progressor_.Tick()) return Halted(q);
      const uint64_t mask = (alphabet_.full ? uint64_t{a} : alphabet_.listed[a]) & relevant;
      if (auto it = successor_of_relevant_.find(mask); it != successor_of_relevant_.end()) {
        next[q * num_letters_ + a] = it->second;
        continue;
      }
      Dnf successor = Successor(current, mask);
      if (progressor_.halted()) return Halted(q);
      const uint32_t target = Intern(std::move(successor));
      successor_of_relevant_.emplace(mask, target);
      next[q * num_letters_ + a] = target;
    }
    return absl::OkStatus();
  }

  Dnf Successor(const Dnf& current, uint64_t mask) {
    Dnf successor;
    for (const Clause& clause : current) {
      if (clause.size() == 1) {
        const Dnf& only = progressor_.Progress(progressor_.FormulaOf(clause[0]), mask);
        successor.insert(successor.end(), only.begin(), only.end());
        continue;
      }
      Dnf conjunction = TrueDnf();
      for (uint32_t o : clause) {
        conjunction = progressor_.And(conjunction, progressor_.Progress(progressor_.FormulaOf(o), mask));
        if (conjunction.empty() || progressor_.halted()) break;
      }
      successor.insert(successor.end(), conjunction.begin(), conjunction.end());
      if (progressor_.halted()) return Dnf{};
    }
    return progressor_.Canonical(std::move(successor));
  }

  Progressor& progressor_;
  const DfaAlphabet& alphabet_;
  const DfaBuildOptions& options_;
  const size_t num_letters_;
  const size_t real_letters_;
  absl::flat_hash_map<Dnf, uint32_t> state_ids_;
  absl::flat_hash_map<uint64_t, uint32_t> successor_of_relevant_;
};

}  // namespace

absl::StatusOr<Dfa> BuildDfa(FormulaStore& store, FormulaId f, std::vector<std::string> propositions,
                             DfaAlphabet alphabet, DfaBuildOptions options) {
  if (propositions.size() > kMaxPropositions) {
    return absl::InvalidArgumentError(
        absl::StrCat("mission has ", propositions.size(), " propositions; at most ", kMaxPropositions));
  }
  if (alphabet.full && propositions.size() > kMaxFullAlphabetPropositions) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the full alphabet over ", propositions.size(), " propositions has 2^", propositions.size(),
        " letters (at most 2^", kMaxFullAlphabetPropositions, "); build over the label masks that occur instead"));
  }
  for (const std::string& atom : store.Atoms(f)) {
    if (std::find(propositions.begin(), propositions.end(), atom) == propositions.end()) {
      return absl::InvalidArgumentError(absl::StrCat("atom '", atom, "' of the formula is not among the ",
                                                     propositions.size(), " propositions [",
                                                     absl::StrJoin(propositions, ", "), "]"));
    }
  }
  const FormulaId nnf = ToNnf(store, f);
  Progressor progressor(store, propositions, options.stop);
  Exploration exploration(progressor, alphabet, propositions.size(), options);
  SGPLAN_RETURN_IF_ERROR(exploration.Run(nnf));
  std::vector<Dnf>& state_dnfs = exploration.state_dnfs;
  std::vector<bool> accepting(state_dnfs.size());
  for (size_t q = 0; q < state_dnfs.size(); ++q) {
    for (const Clause& clause : state_dnfs[q]) {
      bool weak_only = true;
      for (uint32_t o : clause) weak_only = weak_only && !Progressor::IsStrong(o);
      if (weak_only) {
        accepting[q] = true;
        break;
      }
    }
  }
  auto dfa = Dfa::Create(std::move(propositions), std::move(alphabet), exploration.initial, std::move(exploration.next),
                         std::move(accepting));
  if (!dfa.ok()) return dfa.status();
  if (options.minimize) {
    dfa = Minimize(*dfa, options.stop);
    if (!dfa.ok()) return dfa.status();
  }
  Dfa result = *std::move(dfa);
  if (!options.allow_unsatisfiable) {
    bool any_accepting = false;
    for (uint32_t q = 0; q < result.num_states(); ++q) any_accepting = any_accepting || result.is_accepting(q);
    if (!any_accepting) {
      return absl::InvalidArgumentError(
          absl::StrCat("formula ", ToInfix(store, f), " is unsatisfiable on finite traces: no non-empty word over ",
                       result.alphabet().full ? "all letters of its propositions" : "the listed labels",
                       " satisfies it, so no plan can exist"));
    }
  }
  return result;
}

}  // namespace sgplan::ltl
