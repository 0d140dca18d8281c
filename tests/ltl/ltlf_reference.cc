// Reference LTLf semantics by the definitions (De Giacomo & Vardi 2013), position by position.
#include "tests/ltl/ltlf_reference.h"

#include <algorithm>
#include <functional>

namespace sgplan::ltl::testing {

bool EvaluateLtlf(const FormulaStore& store, FormulaId f, const std::vector<std::string>& propositions,
                  const std::vector<uint64_t>& word) {
  const int n = static_cast<int>(word.size());
  std::function<std::vector<bool>(FormulaId)> truth = [&](FormulaId g) -> std::vector<bool> {
    const FormulaNode& node = store.node(g);
    std::vector<bool> out(n, false);
    std::vector<bool> a, b;
    if (IsUnary(node.op) || IsBinary(node.op)) a = truth(node.lhs);
    if (IsBinary(node.op)) b = truth(node.rhs);
    for (int i = 0; i < n; ++i) {
      bool v = false;
      switch (node.op) {
        case Op::kTrue:
          v = true;
          break;
        case Op::kFalse:
          v = false;
          break;
        case Op::kAtom: {
          const auto it = std::find(propositions.begin(), propositions.end(), store.atom_name(node.atom));
          v = (word[i] >> (it - propositions.begin())) & 1;
          break;
        }
        case Op::kNot:
          v = !a[i];
          break;
        case Op::kNext:
          v = i + 1 < n && a[i + 1];
          break;
        case Op::kWeakNext:
          v = i + 1 >= n || a[i + 1];
          break;
        case Op::kFinally:
          for (int j = i; j < n; ++j) v = v || a[j];
          break;
        case Op::kGlobally:
          v = true;
          for (int j = i; j < n; ++j) v = v && a[j];
          break;
        case Op::kAnd:
          v = a[i] && b[i];
          break;
        case Op::kOr:
          v = a[i] || b[i];
          break;
        case Op::kImplies:
          v = !a[i] || b[i];
          break;
        case Op::kEquiv:
          v = a[i] == b[i];
          break;
        case Op::kXor:
          v = a[i] != b[i];
          break;
        case Op::kUntil:  // exists j >= i: b@j and a@k for i <= k < j
          for (int j = i; j < n && !v; ++j) {
            bool prefix = true;
            for (int k = i; k < j; ++k) prefix = prefix && a[k];
            v = b[j] && prefix;
          }
          break;
        case Op::kRelease: {  // forall j >= i: b@j or exists i <= k < j: a@k
          v = true;
          for (int j = i; j < n; ++j) {
            bool released = false;
            for (int k = i; k < j; ++k) released = released || a[k];
            v = v && (b[j] || released);
          }
          break;
        }
        case Op::kWeakUntil: {  // a U b or G a
          bool until = false, always = true;
          for (int j = i; j < n && !until; ++j) {
            bool prefix = true;
            for (int k = i; k < j; ++k) prefix = prefix && a[k];
            until = b[j] && prefix;
          }
          for (int j = i; j < n; ++j) always = always && a[j];
          v = until || always;
          break;
        }
        case Op::kStrongRelease:  // exists j >= i: a@j and b@k for i <= k <= j
          for (int j = i; j < n && !v; ++j) {
            bool all = true;
            for (int k = i; k <= j; ++k) all = all && b[k];
            v = a[j] && all;
          }
          break;
      }
      out[i] = v;
    }
    return out;
  };
  return truth(f)[0];
}

FormulaId RandomFormula(FormulaStore& store, const std::vector<std::string>& atoms, int max_size, std::mt19937& rng) {
  static constexpr Op kUnary[] = {Op::kNot, Op::kNext, Op::kFinally, Op::kGlobally};
  static constexpr Op kBinary[] = {Op::kAnd,   Op::kOr,      Op::kImplies,   Op::kEquiv,        Op::kXor,
                                   Op::kUntil, Op::kRelease, Op::kWeakUntil, Op::kStrongRelease};
  auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
  if (max_size <= 1 || pick(5) == 0) {
    const int k = pick(static_cast<int>(atoms.size()) + 1);
    if (k < static_cast<int>(atoms.size())) return store.Atom(atoms[k]);
    return pick(2) ? store.True() : store.False();
  }
  if (max_size == 2 || pick(3) == 0)
    return store.Unary(kUnary[pick(4)], RandomFormula(store, atoms, max_size - 1, rng));
  const int left = 1 + pick(max_size - 2);
  const FormulaId lhs = RandomFormula(store, atoms, left, rng);
  const FormulaId rhs = RandomFormula(store, atoms, max_size - 1 - left, rng);
  return store.Binary(kBinary[pick(9)], lhs, rhs);
}

}  // namespace sgplan::ltl::testing
