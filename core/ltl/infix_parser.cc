// Parser for the infix syntax (Spot's): precedence climbing over a token list, with errors that name the token.
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/ltl/syntax.h"
#include "core/ltl/syntax_tokens.h"

namespace sgplan::ltl {
namespace {

using internal::QuoteForMessage;

enum class Tok { kAtom, kLParen, kRParen, kUnary, kBinary, kTrue, kFalse, kEnd };

struct Token {
  Tok kind = Tok::kEnd;
  Op op = Op::kTrue;  // for kUnary / kBinary
  std::string text;   // as written (atom name without quotes for atoms)
  size_t offset = 0;  // character offset in the input
};

constexpr absl::string_view kOperandHint =
    "an operand: an atom such as p1, enter(room_2) or \"quoted\", true, false, '(' or a unary operator ! X F G N";

absl::Status LexError(size_t offset, absl::string_view what) {
  return absl::InvalidArgumentError(absl::StrCat("infix formula, character ", offset + 1, ": ", what));
}

// Symbol operators, longest spellings first (Spot's spellings, with LBTT's /\ \/ and Wring's +).
constexpr struct {
  absl::string_view text;
  Tok kind;
  Op op;
} kSymbols[] = {
    {"<-->", Tok::kBinary, Op::kEquiv},  {"<->", Tok::kBinary, Op::kEquiv},  {"<=>", Tok::kBinary, Op::kEquiv},
    {"-->", Tok::kBinary, Op::kImplies}, {"->", Tok::kBinary, Op::kImplies}, {"=>", Tok::kBinary, Op::kImplies},
    {"&&", Tok::kBinary, Op::kAnd},      {"/\\", Tok::kBinary, Op::kAnd},    {"&", Tok::kBinary, Op::kAnd},
    {"||", Tok::kBinary, Op::kOr},       {"\\/", Tok::kBinary, Op::kOr},     {"|", Tok::kBinary, Op::kOr},
    {"+", Tok::kBinary, Op::kOr},        {"^", Tok::kBinary, Op::kXor},      {"!", Tok::kUnary, Op::kNot},
    {"~", Tok::kUnary, Op::kNot},        {"(", Tok::kLParen, Op::kTrue},     {")", Tok::kRParen, Op::kTrue},
};

bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

struct QuotedAtom {
  std::string name;
  size_t length = 0;  // of the text read, quotes included
};

// A double-quoted atom at the start of text; as in Spot, a backslash takes the next character literally.
absl::StatusOr<QuotedAtom> ReadQuoted(absl::string_view text) {
  QuotedAtom atom;
  for (size_t i = 1; i < text.size(); ++i) {
    if (text[i] == '"') {
      atom.length = i + 1;
      return atom;
    }
    if (text[i] == '\\' && i + 1 < text.size()) ++i;
    atom.name += text[i];
  }
  return absl::InvalidArgumentError("unterminated quoted atom (missing closing \")");
}

// Length of Spot's strong next `X[!]` (blanks allowed before the bracket) at the start of text, 0 if absent.
size_t StrongNextLength(absl::string_view text) {
  if (text.empty() || text[0] != 'X') return 0;
  size_t i = 1;
  while (i < text.size() && IsBlank(text[i])) ++i;
  return absl::StartsWith(text.substr(i), "[!]") ? i + 3 : 0;
}

// Tokens as Spot's lexer cuts them (internal::ReadSpotWord): words are read differently where a binary operator
// is expected, i.e. after an atom or ')'.
absl::StatusOr<std::vector<Token>> Lex(absl::string_view text) {
  std::vector<Token> tokens;
  size_t i = 0;
  auto add = [&](Tok kind, Op op, size_t length) {
    tokens.push_back({kind, op, std::string(text.substr(i, length)), i});
    i += length;
  };
  auto after_operand = [&] {
    return !tokens.empty() && (tokens.back().kind == Tok::kAtom || tokens.back().kind == Tok::kRParen);
  };
  while (i < text.size()) {
    const absl::string_view rest = text.substr(i);
    if (IsBlank(rest[0])) {
      ++i;
      continue;
    }
    if (rest[0] == '"') {
      auto quoted = ReadQuoted(rest);
      if (!quoted.ok()) return LexError(i, quoted.status().message());
      tokens.push_back({Tok::kAtom, Op::kAtom, std::move(quoted->name), i});
      i += quoted->length;
      continue;
    }
    if (const size_t strong = StrongNextLength(rest); strong > 0) {
      add(Tok::kUnary, Op::kNext, strong);
      continue;
    }
    bool symbol = false;
    for (const auto& s : kSymbols) {
      if (absl::StartsWith(rest, s.text)) {
        add(s.kind, s.op, s.text.size());
        symbol = true;
        break;
      }
    }
    if (symbol) continue;
    const internal::SpotWord word = internal::ReadSpotWord(rest, after_operand());
    switch (word.kind) {
      case internal::SpotWord::kAtom:
        add(Tok::kAtom, Op::kAtom, word.length);
        break;
      case internal::SpotWord::kTrue:
        add(Tok::kTrue, Op::kTrue, word.length);
        break;
      case internal::SpotWord::kFalse:
        add(Tok::kFalse, Op::kFalse, word.length);
        break;
      case internal::SpotWord::kOperator:
        add(IsBinary(word.op) ? Tok::kBinary : Tok::kUnary, word.op, word.length);
        break;
      case internal::SpotWord::kSince:
        return LexError(i,
                        "'S' is Spot's since operator (past time), which finite-trace missions do not have; "
                        "write \"S\" for an atom named S");
      case internal::SpotWord::kNone:
        if (rest[0] == '[') {
          return LexError(i, "unexpected '['; the only bracket form read is X[!] (strong next, the same as X)");
        }
        return LexError(i, absl::StrCat("unexpected character ", QuoteForMessage(text.substr(i, 1)),
                                        "; expected an operator (! & | -> <-> xor X F G N U R W M), a parenthesis or ",
                                        kOperandHint.substr(3)));
    }
  }
  tokens.push_back({Tok::kEnd, Op::kTrue, "", text.size()});
  return tokens;
}

// Binding strength of binary operators, higher binds tighter: Spot's grammar (parsetl.yy) has -> and <-> on one
// right-associative level, then |, xor, & (left-associative), then U R W M (right-associative).
int Precedence(Op op) {
  switch (op) {
    case Op::kImplies:
    case Op::kEquiv:
      return 1;
    case Op::kOr:
      return 2;
    case Op::kXor:
      return 3;
    case Op::kAnd:
      return 4;
    default:
      return 5;  // U R W M
  }
}

// A level of nesting costs the parser at most two calls (an operator and a parenthesis); the nesting itself is
// checked on the finished formula.
constexpr size_t kMaxParseRecursion = 2 * internal::kMaxFormulaDepth + 2;

bool RightAssociative(Op op) { return !IsLeftChained(op); }

class Parser {
 public:
  Parser(std::vector<Token> tokens, FormulaStore& store) : tokens_(std::move(tokens)), store_(store) {}

  absl::StatusOr<FormulaId> ParseAll() {
    SGPLAN_ASSIGN_OR_RETURN(const FormulaId f, ParseBinary(1, 0));
    if (Peek().kind != Tok::kEnd) {
      if (Peek().kind == Tok::kRParen) return Error("unbalanced ')': no '(' is open; expected the formula to end");
      return Error(absl::StrCat("leftover input after a complete formula; expected a binary operator ",
                                "(& | -> <-> xor U R W M) or the end"));
    }
    SGPLAN_RETURN_IF_ERROR(internal::CheckFormulaDepth(store_, f, "infix formula"));
    return f;
  }

 private:
  const Token& Peek() const { return tokens_[pos_]; }

  absl::Status Error(absl::string_view expected) const {
    const Token& t = Peek();
    const std::string found = t.kind == Tok::kEnd ? "the end of the formula" : QuoteForMessage(t.text);
    return absl::InvalidArgumentError(
        absl::StrCat("infix formula, token ", pos_ + 1, " (character ", t.offset + 1, ", ", found, "): ", expected));
  }

  absl::StatusOr<FormulaId> ParseBinary(int min_precedence, size_t depth) {
    SGPLAN_ASSIGN_OR_RETURN(FormulaId result, ParseUnary(depth));
    while (Peek().kind == Tok::kBinary && Precedence(Peek().op) >= min_precedence) {
      const Op op = Peek().op;
      ++pos_;
      const int next_min = RightAssociative(op) ? Precedence(op) : Precedence(op) + 1;
      SGPLAN_ASSIGN_OR_RETURN(const FormulaId rhs, ParseBinary(next_min, depth + 1));
      result = store_.Binary(op, result, rhs);
    }
    return result;
  }

  absl::StatusOr<FormulaId> ParseUnary(size_t depth) {
    if (depth > kMaxParseRecursion) {
      return Error(absl::StrCat("formula nested deeper than ", internal::kMaxFormulaDepth, " levels"));
    }
    const Token& t = Peek();
    switch (t.kind) {
      case Tok::kUnary: {
        const Op op = t.op;
        ++pos_;
        SGPLAN_ASSIGN_OR_RETURN(const FormulaId operand, ParseUnary(depth + 1));
        return store_.Unary(op, operand);
      }
      case Tok::kAtom:
        if (internal::HasUnprintableAtomCharacter(t.text))
          return Error("an atom may contain only printable ASCII characters other than \"");
        if (const absl::string_view op = internal::WordOperatorSpelledBy(t.text); !op.empty()) {
          return Error(absl::StrCat("atom ", QuoteForMessage(t.text), " is spelled like the word-list operator ", op,
                                    " (in some letter case); name it like p1 or enter(room_2)"));
        }
        ++pos_;
        return store_.Atom(t.text);
      case Tok::kTrue:
        ++pos_;
        return store_.True();
      case Tok::kFalse:
        ++pos_;
        return store_.False();
      case Tok::kLParen: {
        ++pos_;
        SGPLAN_ASSIGN_OR_RETURN(const FormulaId inner, ParseBinary(1, depth + 1));
        if (Peek().kind != Tok::kRParen) {
          return Error("unbalanced '(': expected ')' or a binary operator (& | -> <-> xor U R W M)");
        }
        ++pos_;
        return inner;
      }
      case Tok::kRParen:
        return Error(absl::StrCat("missing operand before ')'; expected ", kOperandHint));
      case Tok::kBinary:
        return Error(absl::StrCat("binary operator ", QuoteForMessage(t.text),
                                  " is missing its left operand; expected ", kOperandHint));
      case Tok::kEnd:
        return Error(absl::StrCat("the formula ends where an operand is missing; expected ", kOperandHint));
    }
    return Error("unexpected token");
  }

  std::vector<Token> tokens_;
  FormulaStore& store_;
  size_t pos_ = 0;
};

}  // namespace

absl::StatusOr<FormulaId> ParseInfix(absl::string_view text, FormulaStore& store) {
  SGPLAN_ASSIGN_OR_RETURN(auto tokens, Lex(text));
  if (tokens.size() == 1) return absl::InvalidArgumentError("infix formula is empty; expected a formula");
  return Parser(std::move(tokens), store).ParseAll();
}

}  // namespace sgplan::ltl
