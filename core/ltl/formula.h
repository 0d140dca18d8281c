// LTL formulas as hash-consed nodes in a FormulaStore: structurally equal formulas share one id, so equality is
// an integer compare and formulas can key hash maps. Construction is purely structural (no simplification), so
// printing and re-parsing a formula gives back the same id.
#ifndef SGPLAN_CORE_LTL_FORMULA_H_
#define SGPLAN_CORE_LTL_FORMULA_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/string_view.h"

namespace sgplan::ltl {

enum class Op : uint8_t {
  kTrue,
  kFalse,
  kAtom,
  kNot,
  kNext,      // strong next: a next position exists and satisfies the operand
  kWeakNext,  // weak next: no next position, or it satisfies the operand (only NNF produces it)
  kFinally,
  kGlobally,
  kAnd,
  kOr,
  kImplies,
  kEquiv,
  kXor,
  kUntil,
  kRelease,
  kWeakUntil,
  kStrongRelease,
};

bool IsUnary(Op op);
bool IsBinary(Op op);
// & | xor: the infix syntax chains them to the left, as Spot's grammar does, so `a & b & c` is one level of
// nesting; the other binary operators group to the right.
bool IsLeftChained(Op op);

using FormulaId = uint32_t;

struct FormulaNode {
  Op op = Op::kTrue;
  FormulaId lhs = 0;  // operand of unary operators, left operand of binary ones
  FormulaId rhs = 0;  // right operand of binary operators
  uint32_t atom = 0;  // atom index for kAtom
  bool operator==(const FormulaNode&) const = default;
  template <typename H>
  friend H AbslHashValue(H h, const FormulaNode& n) {
    return H::combine(std::move(h), n.op, n.lhs, n.rhs, n.atom);
  }
};

// An arena of canonical formula nodes. Ids are stable for the store's lifetime; children have smaller ids than
// their parents.
class FormulaStore {
 public:
  FormulaStore();

  FormulaId True() const { return true_; }
  FormulaId False() const { return false_; }
  FormulaId Atom(absl::string_view name);
  FormulaId Unary(Op op, FormulaId operand);
  FormulaId Binary(Op op, FormulaId lhs, FormulaId rhs);

  FormulaId Not(FormulaId f) { return Unary(Op::kNot, f); }
  FormulaId And(FormulaId a, FormulaId b) { return Binary(Op::kAnd, a, b); }
  FormulaId Or(FormulaId a, FormulaId b) { return Binary(Op::kOr, a, b); }

  const FormulaNode& node(FormulaId f) const { return nodes_[f]; }
  Op op(FormulaId f) const { return nodes_[f].op; }
  const std::string& atom_name(uint32_t atom) const { return atom_names_[atom]; }
  // Name of the atom at node f (which must be kAtom).
  const std::string& AtomNameOf(FormulaId f) const { return atom_names_[nodes_[f].atom]; }
  size_t num_nodes() const { return nodes_.size(); }
  // Height of f as a tree: 1 for constants and atoms.
  uint32_t depth(FormulaId f) const { return depths_[f]; }
  // Like depth, but a left-nested chain of & | or xor (`a & b & c`, as the infix parser builds it) is one level:
  // how deeply operators are nested inside one another.
  uint32_t nesting(FormulaId f) const { return nestings_[f]; }

  // Distinct atom names occurring in f, sorted.
  std::vector<std::string> Atoms(FormulaId f) const;
  // Number of operator and atom occurrences in f as a tree (its syntactic size).
  size_t TreeSize(FormulaId f) const;

 private:
  FormulaId Intern(const FormulaNode& node);

  std::vector<FormulaNode> nodes_;
  std::vector<uint32_t> depths_;
  std::vector<uint32_t> nestings_;
  absl::flat_hash_map<FormulaNode, FormulaId> index_;
  std::vector<std::string> atom_names_;
  absl::flat_hash_map<std::string, uint32_t> atom_index_;
  FormulaId true_ = 0;
  FormulaId false_ = 0;
};

}  // namespace sgplan::ltl

#endif  // SGPLAN_CORE_LTL_FORMULA_H_
