// Negation normal form with LTLf dualities, syntactic co-safety and satisfiability.
#include "core/ltl/classify.h"

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/ltl/dfa.h"
#include "core/ltl/ltlf_to_dfa.h"

namespace sgplan::ltl {
namespace {

// Builders that fold boolean constants and idempotence, so NNF stays small.
FormulaId MakeAnd(FormulaStore& s, FormulaId a, FormulaId b) {
  if (a == s.False() || b == s.False()) return s.False();
  if (a == s.True()) return b;
  if (b == s.True() || a == b) return a;
  return s.And(a, b);
}

FormulaId MakeOr(FormulaStore& s, FormulaId a, FormulaId b) {
  if (a == s.True() || b == s.True()) return s.True();
  if (a == s.False()) return b;
  if (b == s.False() || a == b) return a;
  return s.Or(a, b);
}

FormulaId MakeTemporal(FormulaStore& s, Op op, FormulaId a, FormulaId b) {
  const FormulaId t = s.True(), f = s.False();
  switch (op) {
    case Op::kNext:
      return a == f ? f : s.Unary(op, a);
    case Op::kWeakNext:
      return a == t ? t : s.Unary(op, a);
    case Op::kFinally:
    case Op::kGlobally:
      return (a == t || a == f) ? a : s.Unary(op, a);
    case Op::kUntil:  // a U b
      if (b == t || b == f) return b;
      if (a == f) return b;
      if (a == t) return s.Unary(Op::kFinally, b);
      return s.Binary(op, a, b);
    case Op::kRelease:  // a R b
      if (b == t || b == f) return b;
      if (a == t) return b;
      if (a == f) return s.Unary(Op::kGlobally, b);
      return s.Binary(op, a, b);
    case Op::kWeakUntil:  // a W b = a U b | G a
      if (b == t) return t;
      if (a == f) return b;
      if (a == t) return t;
      if (b == f) return s.Unary(Op::kGlobally, a);
      return s.Binary(op, a, b);
    case Op::kStrongRelease:  // a M b = b U (a & b)
      if (b == f) return f;
      if (a == f) return f;
      if (a == t) return b;
      if (b == t) return s.Unary(Op::kFinally, a);
      return s.Binary(op, a, b);
    default:
      return s.Binary(op, a, b);
  }
}

FormulaId Nnf(FormulaStore& s, FormulaId f, bool negated) {
  const FormulaNode n = s.node(f);
  switch (n.op) {
    case Op::kTrue:
      return negated ? s.False() : s.True();
    case Op::kFalse:
      return negated ? s.True() : s.False();
    case Op::kAtom:
      return negated ? s.Not(f) : f;
    case Op::kNot:
      return Nnf(s, n.lhs, !negated);
    case Op::kAnd:
      return negated ? MakeOr(s, Nnf(s, n.lhs, true), Nnf(s, n.rhs, true))
                     : MakeAnd(s, Nnf(s, n.lhs, false), Nnf(s, n.rhs, false));
    case Op::kOr:
      return negated ? MakeAnd(s, Nnf(s, n.lhs, true), Nnf(s, n.rhs, true))
                     : MakeOr(s, Nnf(s, n.lhs, false), Nnf(s, n.rhs, false));
    case Op::kImplies:  // a -> b = !a | b
      return negated ? MakeAnd(s, Nnf(s, n.lhs, false), Nnf(s, n.rhs, true))
                     : MakeOr(s, Nnf(s, n.lhs, true), Nnf(s, n.rhs, false));
    case Op::kEquiv:
    case Op::kXor: {
      // a <-> b = (a & b) | (!a & !b); a xor b = !(a <-> b) = (a & !b) | (!a & b).
      const bool equiv = (n.op == Op::kEquiv) != negated;
      const FormulaId a = Nnf(s, n.lhs, false), na = Nnf(s, n.lhs, true);
      const FormulaId b = Nnf(s, n.rhs, false), nb = Nnf(s, n.rhs, true);
      return equiv ? MakeOr(s, MakeAnd(s, a, b), MakeAnd(s, na, nb)) : MakeOr(s, MakeAnd(s, a, nb), MakeAnd(s, na, b));
    }
    case Op::kNext:
      return MakeTemporal(s, negated ? Op::kWeakNext : Op::kNext, Nnf(s, n.lhs, negated), 0);
    case Op::kWeakNext:
      return MakeTemporal(s, negated ? Op::kNext : Op::kWeakNext, Nnf(s, n.lhs, negated), 0);
    case Op::kFinally:
      return MakeTemporal(s, negated ? Op::kGlobally : Op::kFinally, Nnf(s, n.lhs, negated), 0);
    case Op::kGlobally:
      return MakeTemporal(s, negated ? Op::kFinally : Op::kGlobally, Nnf(s, n.lhs, negated), 0);
    case Op::kUntil:
      return MakeTemporal(s, negated ? Op::kRelease : Op::kUntil, Nnf(s, n.lhs, negated), Nnf(s, n.rhs, negated));
    case Op::kRelease:
      return MakeTemporal(s, negated ? Op::kUntil : Op::kRelease, Nnf(s, n.lhs, negated), Nnf(s, n.rhs, negated));
    case Op::kWeakUntil:
      return MakeTemporal(s, negated ? Op::kStrongRelease : Op::kWeakUntil, Nnf(s, n.lhs, negated),
                          Nnf(s, n.rhs, negated));
    case Op::kStrongRelease:
      return MakeTemporal(s, negated ? Op::kWeakUntil : Op::kStrongRelease, Nnf(s, n.lhs, negated),
                          Nnf(s, n.rhs, negated));
  }
  return f;
}

bool CoSafeNnf(const FormulaStore& s, FormulaId f) {
  const FormulaNode& n = s.node(f);
  switch (n.op) {
    case Op::kTrue:
    case Op::kFalse:
    case Op::kAtom:
    case Op::kNot:  // NNF: only on atoms
      return true;
    case Op::kNext:
    case Op::kWeakNext:  // the infinite-trace reading of co-safety has one next; its dual is itself
    case Op::kFinally:
      return CoSafeNnf(s, n.lhs);
    case Op::kAnd:
    case Op::kOr:
    case Op::kUntil:
      return CoSafeNnf(s, n.lhs) && CoSafeNnf(s, n.rhs);
    default:
      return false;
  }
}

}  // namespace

FormulaId ToNnf(FormulaStore& store, FormulaId f) { return Nnf(store, f, false); }

bool IsSyntacticallyCoSafe(FormulaStore& store, FormulaId f) { return CoSafeNnf(store, ToNnf(store, f)); }

absl::StatusOr<bool> IsSatisfiable(FormulaStore& store, FormulaId f) {
  DfaBuildOptions options;
  options.allow_unsatisfiable = true;
  SGPLAN_ASSIGN_OR_RETURN(auto dfa, BuildDfa(store, f, store.Atoms(f), DfaAlphabet::Full(), options));
  for (uint32_t q = 0; q < dfa.num_states(); ++q) {
    if (dfa.is_accepting(q)) return true;  // minimised: every state is reachable
  }
  return false;
}

}  // namespace sgplan::ltl
