// Printers for the three syntaxes, and the syntax-name helpers. Output re-parses to the same formula id: binary
// operands that are themselves binary are parenthesised (except along a left-nested chain such as a & b & c), so
// grouping never depends on precedence rules.
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/ltl/syntax.h"
#include "core/ltl/syntax_tokens.h"

namespace sgplan::ltl {
namespace {

// Prefix tokens are whole blank-separated words: quoted unless they read as an atom there.
bool NeedsPrefixQuotes(const std::string& atom) {
  return !internal::IsBareAtom(atom) || internal::IsKeywordOfAnySyntax(atom);
}

// Bare when Spot's lexing reads the name back as that atom; else double-quoted, a backslash before a backslash.
std::string InfixAtom(const std::string& atom) {
  if (internal::ReadsAsBareInfixAtom(atom)) return atom;
  std::string out = "\"";
  for (char c : atom) {
    if (c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// Spot prefix tokens are separated by blanks, so an atom whose arguments hold one (`enter(r oom_2)`, bare in
// infix) must be quoted there.
std::string SpotAtom(const std::string& atom) {
  return NeedsPrefixQuotes(atom) || atom.find(' ') != std::string::npos ? absl::StrCat("\"", atom, "\"") : atom;
}

absl::string_view InfixOp(Op op) {
  switch (op) {
    case Op::kNot:
      return "!";
    case Op::kNext:
      return "X";
    case Op::kWeakNext:
      return "N";
    case Op::kFinally:
      return "F";
    case Op::kGlobally:
      return "G";
    case Op::kAnd:
      return "&";
    case Op::kOr:
      return "|";
    case Op::kImplies:
      return "->";
    case Op::kEquiv:
      return "<->";
    case Op::kXor:
      return "xor";
    case Op::kUntil:
      return "U";
    case Op::kRelease:
      return "R";
    case Op::kWeakUntil:
      return "W";
    case Op::kStrongRelease:
      return "M";
    default:
      return "?";
  }
}

// Spot's layout: unary operators touch their operand (`GFa`, `F!a`, `X(a & b)`), binary operators stand between
// blanks, and every binary operand that is itself binary is parenthesised, so grouping never depends on
// precedence. A blank separates a letter operator from its operand only where the two would read as one word.
void AppendInfix(const FormulaStore& store, FormulaId f, std::string& out);

// Whether `letter` written directly before `operand` could read as something other than the letter alone: N is
// an operator only as a word of its own; F before `alse...` would read as the constant false.
bool NeedsBlankAfter(Op op, absl::string_view operand) {
  if (op == Op::kNot || operand.empty()) return false;
  if (op == Op::kWeakNext) return operand[0] != '!' && operand[0] != '(';
  const std::string glued = absl::StrCat(InfixOp(op), operand);
  const internal::SpotWord word = internal::ReadSpotWord(glued, /*after_operand=*/false);
  return word.kind != internal::SpotWord::kOperator || word.length != 1;
}

void AppendUnaryOperand(const FormulaStore& store, Op op, FormulaId operand, std::string& out) {
  const FormulaNode& n = store.node(operand);
  if (IsBinary(n.op) || ((n.op == Op::kTrue || n.op == Op::kFalse) && op != Op::kNot)) {
    // X(true), not Xtrue: Spot's printer parenthesises constants after a letter operator.
    out += "(";
    AppendInfix(store, operand, out);
    out += ")";
    return;
  }
  if (n.op == Op::kAtom) {
    const std::string atom = InfixAtom(store.atom_name(n.atom));
    // name(args) atoms get a blank for legibility (F enter(room_2)); either form reads back the same.
    const bool with_arguments = op != Op::kNot && atom.back() == ')';
    if (with_arguments || NeedsBlankAfter(op, atom)) out += " ";
    out += atom;
    return;
  }
  if (op == Op::kWeakNext && NeedsBlankAfter(op, InfixOp(n.op))) out += " ";
  AppendInfix(store, operand, out);
}

// An operand of a binary operator: parenthesised when it is binary itself.
void AppendBinaryOperand(const FormulaStore& store, FormulaId g, std::string& out) {
  const bool wrap = IsBinary(store.op(g));
  if (wrap) out += "(";
  AppendInfix(store, g, out);
  if (wrap) out += ")";
}

void AppendInfix(const FormulaStore& store, FormulaId f, std::string& out) {
  const FormulaNode& n = store.node(f);
  switch (n.op) {
    case Op::kTrue:
      out += "true";
      return;
    case Op::kFalse:
      out += "false";
      return;
    case Op::kAtom:
      out += InfixAtom(store.atom_name(n.atom));
      return;
    default:
      break;
  }
  if (IsUnary(n.op)) {
    absl::StrAppend(&out, InfixOp(n.op));
    AppendUnaryOperand(store, n.op, n.lhs, out);
    return;
  }
  // `a & b & c` reads back left-nested, so the left operands along a chain need no parentheses (and a long
  // chain neither becomes deep nesting nor recurses per term here).
  std::vector<FormulaId> right_operands = {n.rhs};
  FormulaId first = n.lhs;
  while (IsLeftChained(n.op) && store.op(first) == n.op) {
    right_operands.push_back(store.node(first).rhs);
    first = store.node(first).lhs;
  }
  AppendBinaryOperand(store, first, out);
  for (size_t k = right_operands.size(); k-- > 0;) {
    absl::StrAppend(&out, " ", InfixOp(n.op), " ");
    AppendBinaryOperand(store, right_operands[k], out);
  }
}

absl::string_view SpotPrefixOp(Op op) {
  switch (op) {
    case Op::kImplies:
      return "i";
    case Op::kEquiv:
      return "e";
    case Op::kXor:
      return "^";
    default:
      return InfixOp(op);
  }
}

absl::string_view WordOp(Op op) {
  switch (op) {
    case Op::kNot:
      return "NEGATION";
    case Op::kNext:
      return "NEXT";
    case Op::kWeakNext:
      return "WEAK_NEXT";
    case Op::kFinally:
      return "EVENTUALLY";
    case Op::kGlobally:
      return "ALWAYS";
    case Op::kAnd:
      return "AND";
    case Op::kOr:
      return "OR";
    case Op::kImplies:
      return "IMPLY";
    case Op::kEquiv:
      return "EQUAL";
    case Op::kXor:
      return "XOR";
    case Op::kUntil:
      return "UNTIL";
    case Op::kRelease:
      return "RELEASE";
    case Op::kWeakUntil:
      return "WEAK_UNTIL";
    case Op::kStrongRelease:
      return "STRONG_RELEASE";
    default:
      return "?";
  }
}

// Prefix order token emission; `spot` selects the dialect.
void AppendPrefix(const FormulaStore& store, FormulaId f, bool spot, std::vector<std::string>& out) {
  // An explicit stack: prefix order is the tree's pre-order, and a long chain would otherwise recurse per term.
  std::vector<FormulaId> pending = {f};
  while (!pending.empty()) {
    const FormulaNode& n = store.node(pending.back());
    pending.pop_back();
    switch (n.op) {
      case Op::kTrue:
        out.push_back(spot ? "t" : "TRUE");
        continue;
      case Op::kFalse:
        out.push_back(spot ? "f" : "FALSE");
        continue;
      case Op::kAtom:
        out.push_back(spot ? SpotAtom(store.atom_name(n.atom)) : store.atom_name(n.atom));
        continue;
      default:
        break;
    }
    out.emplace_back(spot ? SpotPrefixOp(n.op) : WordOp(n.op));
    if (IsBinary(n.op)) pending.push_back(n.rhs);
    pending.push_back(n.lhs);
  }
}

}  // namespace

std::string ToInfix(const FormulaStore& store, FormulaId f) {
  std::string out;
  AppendInfix(store, f, out);
  return out;
}

std::string ToSpotPrefix(const FormulaStore& store, FormulaId f) {
  std::vector<std::string> tokens;
  AppendPrefix(store, f, /*spot=*/true, tokens);
  return absl::StrJoin(tokens, " ");
}

std::string ToWordPrefix(const FormulaStore& store, FormulaId f) {
  std::vector<std::string> tokens;
  AppendPrefix(store, f, /*spot=*/false, tokens);
  return absl::StrCat("['", absl::StrJoin(tokens, "', '"), "']");
}

std::string Print(Syntax syntax, const FormulaStore& store, FormulaId f) {
  switch (syntax) {
    case Syntax::kInfix:
      return ToInfix(store, f);
    case Syntax::kSpotPrefix:
      return ToSpotPrefix(store, f);
    case Syntax::kWordPrefix:
      return ToWordPrefix(store, f);
  }
  return ToInfix(store, f);
}

absl::StatusOr<Syntax> ParseSyntaxName(absl::string_view name) {
  if (name == "infix") return Syntax::kInfix;
  if (name == "spot-prefix") return Syntax::kSpotPrefix;
  if (name == "word-prefix") return Syntax::kWordPrefix;
  return absl::InvalidArgumentError(
      absl::StrCat("unknown syntax '", name, "'; expected infix, spot-prefix or word-prefix"));
}

absl::string_view SyntaxName(Syntax syntax) {
  switch (syntax) {
    case Syntax::kInfix:
      return "infix";
    case Syntax::kSpotPrefix:
      return "spot-prefix";
    case Syntax::kWordPrefix:
      return "word-prefix";
  }
  return "infix";
}

absl::StatusOr<FormulaId> ParseFormula(Syntax syntax, absl::string_view text, FormulaStore& store) {
  switch (syntax) {
    case Syntax::kInfix:
      return ParseInfix(text, store);
    case Syntax::kSpotPrefix:
      return ParseSpotPrefix(text, store);
    case Syntax::kWordPrefix:
      return ParseWordPrefix(text, store);
  }
  return ParseInfix(text, store);
}

}  // namespace sgplan::ltl
