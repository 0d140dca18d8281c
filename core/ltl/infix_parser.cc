// Parser for the infix syntax (Spot's): precedence climbing over a token list, with errors that name the token.
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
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
    "an operand: an atom such as p1, enter(room_2) or \"quoted\", true, false, '(' or a unary operator ! X F G";

absl::Status LexError(size_t offset, absl::string_view what) {
  return absl::InvalidArgumentError(absl::StrCat("infix formula, character ", offset + 1, ": ", what));
}

absl::StatusOr<std::vector<Token>> Lex(absl::string_view text) {
  std::vector<Token> tokens;
  size_t i = 0;
  auto add = [&](Tok kind, Op op, size_t length) {
    tokens.push_back({kind, op, std::string(text.substr(i, length)), i});
    i += length;
  };
  while (i < text.size()) {
    const char c = text[i];
    const absl::string_view rest = text.substr(i);
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      ++i;
    } else if (c == '(') {
      add(Tok::kLParen, Op::kTrue, 1);
    } else if (c == ')') {
      add(Tok::kRParen, Op::kTrue, 1);
    } else if (c == '!' || c == '~') {
      add(Tok::kUnary, Op::kNot, 1);
    } else if (absl::StartsWith(rest, "&&")) {
      add(Tok::kBinary, Op::kAnd, 2);
    } else if (c == '&') {
      add(Tok::kBinary, Op::kAnd, 1);
    } else if (absl::StartsWith(rest, "||")) {
      add(Tok::kBinary, Op::kOr, 2);
    } else if (c == '|') {
      add(Tok::kBinary, Op::kOr, 1);
    } else if (absl::StartsWith(rest, "->")) {
      add(Tok::kBinary, Op::kImplies, 2);
    } else if (absl::StartsWith(rest, "=>")) {
      add(Tok::kBinary, Op::kImplies, 2);
    } else if (absl::StartsWith(rest, "<->")) {
      add(Tok::kBinary, Op::kEquiv, 3);
    } else if (absl::StartsWith(rest, "<=>")) {
      add(Tok::kBinary, Op::kEquiv, 3);
    } else if (c == '^') {
      add(Tok::kBinary, Op::kXor, 1);
    } else if (c == '1' && (rest.size() == 1 || !std::isalnum(static_cast<unsigned char>(rest[1])))) {
      add(Tok::kTrue, Op::kTrue, 1);
    } else if (c == '0' && (rest.size() == 1 || !std::isalnum(static_cast<unsigned char>(rest[1])))) {
      add(Tok::kFalse, Op::kFalse, 1);
    } else if (c == '"') {
      const size_t close = text.find('"', i + 1);
      if (close == absl::string_view::npos) return LexError(i, "unterminated quoted atom (missing closing \")");
      tokens.push_back({Tok::kAtom, Op::kAtom, std::string(text.substr(i + 1, close - i - 1)), i});
      i = close + 1;
    } else if (const size_t ident = internal::BareAtomLength(rest); ident > 0) {
      // Keywords never swallow a following parenthesis: `F(a)` is F applied to a.
      size_t word = 0;
      while (word < rest.size() &&
             (std::isalnum(static_cast<unsigned char>(rest[word])) || rest[word] == '_' || rest[word] == '.')) {
        ++word;
      }
      const absl::string_view name = rest.substr(0, word);
      static constexpr struct {
        absl::string_view word;
        Tok kind;
        Op op;
      } kKeywords[] = {{"true", Tok::kTrue, Op::kTrue},     {"false", Tok::kFalse, Op::kFalse},
                       {"xor", Tok::kBinary, Op::kXor},     {"X", Tok::kUnary, Op::kNext},
                       {"F", Tok::kUnary, Op::kFinally},    {"G", Tok::kUnary, Op::kGlobally},
                       {"U", Tok::kBinary, Op::kUntil},     {"R", Tok::kBinary, Op::kRelease},
                       {"W", Tok::kBinary, Op::kWeakUntil}, {"M", Tok::kBinary, Op::kStrongRelease}};
      bool keyword = false;
      for (const auto& k : kKeywords) {
        if (name == k.word) {
          add(k.kind, k.op, word);
          keyword = true;
          break;
        }
      }
      if (!keyword) add(Tok::kAtom, Op::kAtom, ident);
    } else {
      return LexError(i, absl::StrCat("unexpected character ", QuoteForMessage(text.substr(i, 1)),
                                      "; expected an operator (! & | -> <-> xor X F G U R W M), a parenthesis or ",
                                      kOperandHint.substr(3)));
    }
  }
  tokens.push_back({Tok::kEnd, Op::kTrue, "", text.size()});
  return tokens;
}

// Binding strength of binary operators; higher binds tighter.
int Precedence(Op op) {
  switch (op) {
    case Op::kEquiv:
      return 1;
    case Op::kImplies:
      return 2;
    case Op::kXor:
      return 3;
    case Op::kOr:
      return 4;
    case Op::kAnd:
      return 5;
    default:
      return 6;  // U R W M
  }
}

bool RightAssociative(Op op) { return Precedence(op) == 6 || op == Op::kImplies; }

class Parser {
 public:
  Parser(std::vector<Token> tokens, FormulaStore& store) : tokens_(std::move(tokens)), store_(store) {}

  absl::StatusOr<FormulaId> ParseAll() {
    auto f = ParseBinary(1, 0);
    if (!f.ok()) return f.status();
    if (Peek().kind != Tok::kEnd) {
      if (Peek().kind == Tok::kRParen) return Error("unbalanced ')': no '(' is open; expected the formula to end");
      return Error(absl::StrCat("leftover input after a complete formula; expected a binary operator ",
                                "(& | -> <-> xor U R W M) or the end"));
    }
    if (store_.depth(*f) > internal::kMaxFormulaDepth) {
      return absl::InvalidArgumentError(
          absl::StrCat("infix formula nested deeper than ", internal::kMaxFormulaDepth, " levels"));
    }
    return *f;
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
    auto lhs = ParseUnary(depth);
    if (!lhs.ok()) return lhs.status();
    FormulaId result = *lhs;
    while (Peek().kind == Tok::kBinary && Precedence(Peek().op) >= min_precedence) {
      const Op op = Peek().op;
      ++pos_;
      const int next_min = RightAssociative(op) ? Precedence(op) : Precedence(op) + 1;
      auto rhs = ParseBinary(next_min, depth + 1);
      if (!rhs.ok()) return rhs.status();
      result = store_.Binary(op, result, *rhs);
    }
    return result;
  }

  absl::StatusOr<FormulaId> ParseUnary(size_t depth) {
    if (depth > internal::kMaxFormulaDepth) {
      return Error(absl::StrCat("formula nested deeper than ", internal::kMaxFormulaDepth, " levels"));
    }
    const Token& t = Peek();
    switch (t.kind) {
      case Tok::kUnary: {
        const Op op = t.op;
        ++pos_;
        auto operand = ParseUnary(depth + 1);
        if (!operand.ok()) return operand.status();
        return store_.Unary(op, *operand);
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
        auto inner = ParseBinary(1, depth + 1);
        if (!inner.ok()) return inner.status();
        if (Peek().kind != Tok::kRParen) {
          return Error("unbalanced '(': expected ')' or a binary operator (& | -> <-> xor U R W M)");
        }
        ++pos_;
        return *inner;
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
  auto tokens = Lex(text);
  if (!tokens.ok()) return tokens.status();
  if (tokens->size() == 1) return absl::InvalidArgumentError("infix formula is empty; expected a formula");
  return Parser(*std::move(tokens), store).ParseAll();
}

}  // namespace sgplan::ltl
