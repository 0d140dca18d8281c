// Printers for the three syntaxes, and the syntax-name helpers. Output re-parses to the same formula id: binary
// operands that are themselves binary are parenthesised, so grouping never depends on precedence rules.
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/ltl/syntax.h"
#include "core/ltl/syntax_tokens.h"

namespace sgplan::ltl {
namespace {

bool NeedsQuotes(const std::string& atom) {
  return !internal::IsBareAtom(atom) || internal::IsKeywordOfAnySyntax(atom);
}

std::string InfixAtom(const std::string& atom) { return NeedsQuotes(atom) ? absl::StrCat("\"", atom, "\"") : atom; }

// Spot prefix tokens are separated by blanks, so an atom whose arguments hold one (`enter(r oom_2)`, bare in
// infix) must be quoted there.
std::string SpotAtom(const std::string& atom) {
  return NeedsQuotes(atom) || atom.find(' ') != std::string::npos ? absl::StrCat("\"", atom, "\"") : atom;
}

absl::string_view InfixOp(Op op) {
  switch (op) {
    case Op::kNot:
      return "!";
    case Op::kNext:
      return "X";
    case Op::kWeakNext:
      return "!X!";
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
  auto operand = [&](FormulaId g) {
    const bool wrap = IsBinary(store.op(g));
    if (wrap) out += "(";
    AppendInfix(store, g, out);
    if (wrap) out += ")";
  };
  if (IsUnary(n.op)) {
    absl::StrAppend(&out, InfixOp(n.op));
    // Letters need a blank before an atom or another letter operator; symbols do not.
    const char last = out.back();
    if (last != '!' && !IsBinary(store.op(n.lhs))) out += " ";
    operand(n.lhs);
    return;
  }
  operand(n.lhs);
  absl::StrAppend(&out, " ", InfixOp(n.op), " ");
  operand(n.rhs);
}

absl::string_view SpotPrefixOp(Op op) {
  switch (op) {
    case Op::kImplies:
      return "i";
    case Op::kEquiv:
      return "e";
    case Op::kXor:
      return "^";
    case Op::kWeakNext:
      return "! X !";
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
      return "NEGATION', 'NEXT', 'NEGATION";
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
  const FormulaNode& n = store.node(f);
  switch (n.op) {
    case Op::kTrue:
      out.push_back(spot ? "t" : "TRUE");
      return;
    case Op::kFalse:
      out.push_back(spot ? "f" : "FALSE");
      return;
    case Op::kAtom:
      out.push_back(spot ? SpotAtom(store.atom_name(n.atom)) : store.atom_name(n.atom));
      return;
    default:
      break;
  }
  out.emplace_back(spot ? SpotPrefixOp(n.op) : WordOp(n.op));
  AppendPrefix(store, n.lhs, spot, out);
  if (IsBinary(n.op)) AppendPrefix(store, n.rhs, spot, out);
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
