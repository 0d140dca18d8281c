// Hash-consing of formula nodes.
#include "core/ltl/formula.h"

#include <algorithm>

#include "absl/container/flat_hash_set.h"

namespace sgplan::ltl {

bool IsUnary(Op op) {
  return op == Op::kNot || op == Op::kNext || op == Op::kWeakNext || op == Op::kFinally || op == Op::kGlobally;
}

bool IsBinary(Op op) { return op >= Op::kAnd; }

bool IsLeftChained(Op op) { return op == Op::kAnd || op == Op::kOr || op == Op::kXor; }

FormulaStore::FormulaStore() {
  true_ = Intern({Op::kTrue, 0, 0, 0});
  false_ = Intern({Op::kFalse, 0, 0, 0});
}

FormulaId FormulaStore::Intern(const FormulaNode& node) {
  auto [it, inserted] = index_.try_emplace(node, static_cast<FormulaId>(nodes_.size()));
  if (inserted) {
    nodes_.push_back(node);
    uint32_t depth = 1, nesting = 1;
    if (IsUnary(node.op)) {
      depth = depths_[node.lhs] + 1;
      nesting = nestings_[node.lhs] + 1;
    }
    if (IsBinary(node.op)) {
      depth = std::max(depths_[node.lhs], depths_[node.rhs]) + 1;
      const bool continues_chain = IsLeftChained(node.op) && nodes_[node.lhs].op == node.op;
      nesting = std::max(nestings_[node.lhs] + (continues_chain ? 0 : 1), nestings_[node.rhs] + 1);
    }
    depths_.push_back(depth);
    nestings_.push_back(nesting);
  }
  return it->second;
}

FormulaId FormulaStore::Atom(absl::string_view name) {
  auto [it, inserted] = atom_index_.try_emplace(std::string(name), static_cast<uint32_t>(atom_names_.size()));
  if (inserted) atom_names_.emplace_back(name);
  return Intern({Op::kAtom, 0, 0, it->second});
}

FormulaId FormulaStore::Unary(Op op, FormulaId operand) { return Intern({op, operand, 0, 0}); }

FormulaId FormulaStore::Binary(Op op, FormulaId lhs, FormulaId rhs) { return Intern({op, lhs, rhs, 0}); }

std::vector<std::string> FormulaStore::Atoms(FormulaId f) const {
  absl::flat_hash_set<FormulaId> seen;
  std::vector<FormulaId> stack = {f};
  std::vector<std::string> atoms;
  while (!stack.empty()) {
    const FormulaId g = stack.back();
    stack.pop_back();
    if (!seen.insert(g).second) continue;
    const FormulaNode& n = nodes_[g];
    if (n.op == Op::kAtom) atoms.push_back(atom_names_[n.atom]);
    if (IsUnary(n.op)) stack.push_back(n.lhs);
    if (IsBinary(n.op)) {
      stack.push_back(n.lhs);
      stack.push_back(n.rhs);
    }
  }
  std::sort(atoms.begin(), atoms.end());
  return atoms;
}

size_t FormulaStore::TreeSize(FormulaId f) const {
  // Memoised over the DAG; children have smaller ids, so one pass in id order would also do.
  absl::flat_hash_map<FormulaId, size_t> memo;
  std::vector<std::pair<FormulaId, bool>> stack = {{f, false}};
  while (!stack.empty()) {
    auto [g, expanded] = stack.back();
    stack.pop_back();
    if (memo.contains(g)) continue;
    const FormulaNode& n = nodes_[g];
    if (!expanded && (IsUnary(n.op) || IsBinary(n.op))) {
      stack.push_back({g, true});
      stack.push_back({n.lhs, false});
      if (IsBinary(n.op)) stack.push_back({n.rhs, false});
      continue;
    }
    size_t size = 1;
    if (IsUnary(n.op)) size += memo[n.lhs];
    if (IsBinary(n.op)) size += memo[n.lhs] + memo[n.rhs];
    memo[g] = size;
  }
  return memo[f];
}

}  // namespace sgplan::ltl
