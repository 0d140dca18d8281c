// HOA v1 reader (token based, with line numbers in errors) and writer.
#include "core/ltl/hoa.h"

#include <cctype>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/common/interrupt.h"
#include "core/common/status_macros.h"
#include "core/ltl/dfa_export.h"

namespace sgplan::ltl {
namespace {

constexpr size_t kMaxLabelDepth = 200;
constexpr int64_t kMaxHoaStates = 1 << 20;
// Cap on states x 2^AP table entries (64 MiB), so hostile headers cannot exhaust memory.
constexpr int64_t kMaxTableEntries = int64_t{1} << 24;
// Caps on what the labels may cost to expand, checked as they are read: operators in one label, and word
// operations over all edges (each edge costs its operators x 2^AP / 64 words, plus 2^AP letters to place): about
// a second of work at most.
constexpr size_t kMaxLabelOps = size_t{1} << 14;
constexpr uint64_t kMaxExpansionWork = uint64_t{1} << 30;

enum class T { kHeader, kString, kInt, kIdent, kPunct, kBody, kEnd, kAbort, kEof };

struct Token {
  T kind = T::kEof;
  std::string text;
  int64_t value = 0;
  size_t line = 0;
};

class Reader {
 public:
  Reader(absl::string_view text, absl::string_view source) : text_(text), source_(source) {}

  absl::Status Error(size_t line, absl::string_view what) const {
    return absl::InvalidArgumentError(absl::StrCat(source_, ":", line, ": ", what));
  }

  absl::StatusOr<std::vector<Token>> Lex() {
    std::vector<Token> tokens;
    size_t i = 0, line = 1;
    while (i < text_.size()) {
      const char c = text_[i];
      if (c == '\n') {
        ++line, ++i;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++i;
      } else if (absl::StartsWith(text_.substr(i), "/*")) {
        const size_t close = text_.find("*/", i + 2);
        if (close == absl::string_view::npos) return Error(line, "unterminated /* comment");
        for (size_t j = i; j < close; ++j) line += text_[j] == '\n';
        i = close + 2;
      } else if (c == '"') {
        std::string s;
        size_t j = i + 1;
        while (j < text_.size() && text_[j] != '"') {
          if (text_[j] == '\\' && j + 1 < text_.size()) ++j;
          if (text_[j] == '\n') ++line;
          s += text_[j++];
        }
        if (j >= text_.size()) return Error(line, "unterminated string");
        tokens.push_back({T::kString, s, 0, line});
        i = j + 1;
      } else if (std::isdigit(static_cast<unsigned char>(c))) {
        size_t j = i;
        while (j < text_.size() && std::isdigit(static_cast<unsigned char>(text_[j]))) ++j;
        int64_t v = 0;
        if (j - i > 12 || !absl::SimpleAtoi(text_.substr(i, j - i), &v)) {
          return Error(line, absl::StrCat("integer '", text_.substr(i, std::min<size_t>(j - i, 20)), "' too large"));
        }
        tokens.push_back({T::kInt, std::string(text_.substr(i, j - i)), v, line});
        i = j;
      } else if (absl::StartsWith(text_.substr(i), "--BODY--")) {
        tokens.push_back({T::kBody, "--BODY--", 0, line}), i += 8;
      } else if (absl::StartsWith(text_.substr(i), "--END--")) {
        tokens.push_back({T::kEnd, "--END--", 0, line}), i += 7;
      } else if (absl::StartsWith(text_.substr(i), "--ABORT--")) {
        tokens.push_back({T::kAbort, "--ABORT--", 0, line}), i += 9;
      } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_' || c == '@') {
        size_t j = i + 1;
        while (j < text_.size() &&
               (std::isalnum(static_cast<unsigned char>(text_[j])) || text_[j] == '_' || text_[j] == '-')) {
          ++j;
        }
        if (j < text_.size() && text_[j] == ':') {
          tokens.push_back({T::kHeader, std::string(text_.substr(i, j - i)), 0, line});
          i = j + 1;
        } else {
          tokens.push_back({T::kIdent, std::string(text_.substr(i, j - i)), 0, line});
          i = j;
        }
      } else if (std::string_view("[]{}()!&|").find(c) != std::string_view::npos) {
        tokens.push_back({T::kPunct, std::string(1, c), 0, line}), ++i;
      } else {
        return Error(line, absl::StrCat("unexpected character '", std::string(1, c), "'"));
      }
    }
    tokens.push_back({T::kEof, "", 0, line});
    return tokens;
  }

 private:
  absl::string_view text_;
  absl::string_view source_;
};

// Label expressions compiled to a postfix program over AP indices.
struct LabelOp {
  enum Kind { kConst, kAp, kNot, kAnd, kOr } kind;
  int64_t value = 0;
};

// A label's value over every letter at once: bit m of the set is whether the label holds for mask m, so an edge
// costs its program length x 2^AP / 64 word operations rather than x 2^AP evaluations.
class LetterSets {
 public:
  explicit LetterSets(int64_t num_ap)
      : words_(num_ap >= 6 ? size_t{1} << (num_ap - 6) : 1),
        valid_(num_ap >= 6 ? ~uint64_t{0} : (uint64_t{1} << (uint64_t{1} << num_ap)) - 1) {}

  size_t words() const { return words_; }

  // The letters `program` accepts, in words() words.
  const std::vector<uint64_t>& Evaluate(const std::vector<LabelOp>& program) {
    depth_ = 0;
    for (const LabelOp& op : program) Apply(op);
    result_.assign(stack_.begin(), stack_.begin() + static_cast<std::ptrdiff_t>(words_));
    return result_;
  }

 private:
  uint64_t* Push() {
    if ((depth_ + 1) * words_ > stack_.size()) stack_.resize((depth_ + 1) * words_);
    return &stack_[depth_++ * words_];
  }
  uint64_t* Top(size_t below = 0) { return &stack_[(depth_ - 1 - below) * words_]; }

  // Bit m of word w is letter 64 w + m: proposition ap < 6 follows a fixed pattern within each word; a higher one
  // is constant over a word.
  uint64_t ApWord(size_t w) const {
    static constexpr uint64_t kLow[6] = {0xAAAAAAAAAAAAAAAAull, 0xCCCCCCCCCCCCCCCCull, 0xF0F0F0F0F0F0F0F0ull,
                                         0xFF00FF00FF00FF00ull, 0xFFFF0000FFFF0000ull, 0xFFFFFFFF00000000ull};
    return current_ap_ < 6 ? kLow[current_ap_] & valid_ : (((w >> (current_ap_ - 6)) & 1) ? ~uint64_t{0} : 0);
  }

  void Apply(const LabelOp& op) {
    switch (op.kind) {
      case LabelOp::kConst: {
        uint64_t* out = Push();
        for (size_t w = 0; w < words_; ++w) out[w] = op.value != 0 ? valid_ : 0;
        break;
      }
      case LabelOp::kAp: {
        current_ap_ = op.value;
        uint64_t* out = Push();
        for (size_t w = 0; w < words_; ++w) out[w] = ApWord(w);
        break;
      }
      case LabelOp::kNot: {
        uint64_t* x = Top();
        for (size_t w = 0; w < words_; ++w) x[w] = ~x[w] & valid_;
        break;
      }
      case LabelOp::kAnd:
      case LabelOp::kOr: {
        const uint64_t* b = Top();
        uint64_t* a = Top(1);
        for (size_t w = 0; w < words_; ++w) a[w] = op.kind == LabelOp::kAnd ? (a[w] & b[w]) : (a[w] | b[w]);
        --depth_;
        break;
      }
    }
  }

  const size_t words_;
  const uint64_t valid_;
  int64_t current_ap_ = 0;
  size_t depth_ = 0;
  std::vector<uint64_t> stack_;
  std::vector<uint64_t> result_;
};

class Parser {
 public:
  Parser(std::vector<Token> tokens, const Reader& reader, const common::Interrupt* stop)
      : t_(std::move(tokens)), reader_(reader), stop_(stop) {}

  absl::StatusOr<Dfa> Parse() {
    if (Peek().kind != T::kHeader || Peek().text != "HOA") return Err("expected 'HOA: v1' at the start");
    int64_t states = -1, start = -1, num_ap = -1;
    std::vector<std::string> aps;
    std::string acceptance;
    bool have_acceptance = false;
    while (Peek().kind == T::kHeader) {
      const Token header = t_[pos_++];
      const std::string& name = header.text;
      if (name == "HOA") {
        if (Peek().kind != T::kIdent || Peek().text != "v1") return Err("only HOA v1 is supported");
        ++pos_;
      } else if (name == "States") {
        if (Peek().kind != T::kInt) return Err("States: needs a number");
        states = t_[pos_++].value;
        if (states > kMaxHoaStates) return Err(absl::StrCat("too many states (at most ", kMaxHoaStates, ")"));
      } else if (name == "Start") {
        if (Peek().kind != T::kInt) return Err("Start: needs a state number");
        if (start >= 0) return Err("several Start: states; a deterministic automaton has one");
        start = t_[pos_++].value;
        if (Peek().kind == T::kPunct && Peek().text == "&") return Err("alternating start (Start: a & b) unsupported");
      } else if (name == "AP") {
        if (Peek().kind != T::kInt) return Err("AP: needs a count");
        num_ap = t_[pos_++].value;
        if (num_ap > static_cast<int64_t>(kMaxFullAlphabetPropositions)) {
          return Err(absl::StrCat("AP: ", num_ap, " propositions; at most ", kMaxFullAlphabetPropositions));
        }
        for (int64_t k = 0; k < num_ap; ++k) {
          if (Peek().kind != T::kString) return Err(absl::StrCat("AP: expected ", num_ap, " quoted names"));
          aps.push_back(t_[pos_++].text);
        }
      } else if (name == "Acceptance") {
        have_acceptance = true;
        std::vector<std::string> parts;
        while (Peek().kind != T::kHeader && Peek().kind != T::kBody && Peek().kind != T::kEof) {
          parts.push_back(t_[pos_++].text);
        }
        acceptance = absl::StrJoin(parts, "");
      } else if (name == "Alias") {
        return Err("Alias: is not supported; write labels over AP indices");
      } else {
        // acc-name, properties, name, tool, controllable-AP, ...: informational here.
        while (Peek().kind != T::kHeader && Peek().kind != T::kBody && Peek().kind != T::kEof) ++pos_;
      }
    }
    if (Peek().kind != T::kBody) return Err("expected --BODY-- after the header");
    ++pos_;
    if (num_ap < 0) return Err("missing AP: header");
    if (!have_acceptance) return Err("missing Acceptance: header");
    bool all_accept = false, marks_accept = false;
    if (acceptance == "1Inf(0)") {
      marks_accept = true;
    } else if (acceptance == "0t") {
      all_accept = true;
    } else if (acceptance != "0f") {
      return Err(absl::StrCat("Acceptance: '", acceptance,
                              "' is not supported; expected '1 Inf(0)' (state marks accept), '0 t' or '0 f'"));
    }

    struct Edge {
      std::vector<LabelOp> label;
      int64_t target;
      size_t line;
    };
    std::vector<std::vector<Edge>> edges;
    std::vector<bool> accepting;
    auto ensure = [&](int64_t q) {
      if (static_cast<size_t>(q) >= edges.size()) edges.resize(q + 1), accepting.resize(q + 1, false);
    };
    while (Peek().kind == T::kHeader && Peek().text == "State") {
      ++pos_;
      if (Peek().kind == T::kPunct && Peek().text == "[") return Err("state labels are not supported");
      if (Peek().kind != T::kInt) return Err("State: needs a number");
      const int64_t q = t_[pos_++].value;
      if (states >= 0 && q >= states) return Err(absl::StrCat("state ", q, " >= States: ", states));
      if (q >= kMaxHoaStates) return Err("state number too large");
      ensure(q);
      if (Peek().kind == T::kString) ++pos_;
      if (Peek().kind == T::kPunct && Peek().text == "{") {
        SGPLAN_ASSIGN_OR_RETURN(const bool marks, ParseMarks());
        if (marks) accepting[q] = true;
      }
      while (!(Peek().kind == T::kHeader && Peek().text == "State") && Peek().kind != T::kEnd) {
        if (Peek().kind == T::kEof || Peek().kind == T::kAbort) return Err("automaton ends before --END--");
        if (!(Peek().kind == T::kPunct && Peek().text == "[")) {
          return Err("expected an explicit label '[...]' (implicit labels are not supported)");
        }
        const size_t line = Peek().line;
        ++pos_;
        std::vector<LabelOp> program;
        SGPLAN_RETURN_IF_ERROR(ParseOr(program, num_ap, 0));
        if (!Expect("]")) return Err("expected ']' after the label");
        SGPLAN_RETURN_IF_ERROR(ChargeLabel(program.size(), num_ap, line));
        if (Peek().kind != T::kInt) return Err("expected a target state after the label");
        const int64_t target = t_[pos_++].value;
        if (Peek().kind == T::kPunct && Peek().text == "&") return Err("alternating transitions are not supported");
        if (Peek().kind == T::kPunct && Peek().text == "{") {
          return Err("transition-based acceptance marks are not supported; use state-based acceptance");
        }
        if (target >= kMaxHoaStates || (states >= 0 && target >= states)) {
          return Err(absl::StrCat("target state ", target, " does not exist"));
        }
        ensure(target);
        edges[q].push_back({std::move(program), target, line});
      }
    }
    if (Peek().kind != T::kEnd) return Err("expected State: or --END--");
    ++pos_;
    if (Peek().kind != T::kEof) return Err("unexpected input after --END-- (one automaton per input)");

    const int64_t n = std::max<int64_t>(states, static_cast<int64_t>(edges.size()));
    if (n == 0) return Err("automaton has no states");
    ensure(n - 1);
    if (start < 0) return Err("missing Start: header");
    if (start >= n) return Err(absl::StrCat("Start: state ", start, " does not exist"));
    const size_t letters = size_t{1} << num_ap;
    if ((n + 1) * static_cast<int64_t>(letters) > kMaxTableEntries) {
      return Err(absl::StrCat(n, " states x 2^", num_ap, " letters exceed the supported table size"));
    }
    const uint32_t sink = static_cast<uint32_t>(n);
    bool need_sink = false;
    std::vector<uint32_t> next(n * letters, sink);
    LetterSets sets(num_ap);
    for (int64_t q = 0; q < n; ++q) {
      if (all_accept) accepting[q] = true;
      if (!marks_accept && !all_accept) accepting[q] = false;
      uint32_t* row = &next[q * letters];
      for (const Edge& e : edges[q]) {
        if (Charge(e.label.size() * sets.words() + letters)) {
          return stop_->ToStatus(absl::StrCat("expanding state ", q, " of ", n), "HOA import");
        }
        SGPLAN_RETURN_IF_ERROR(PlaceEdge(sets.Evaluate(e.label), e, q, sink, row));
      }
      for (size_t m = 0; m < letters && !need_sink; ++m) need_sink = row[m] == sink;
    }
    if (need_sink) {
      next.resize((n + 1) * letters, sink);
      accepting.push_back(false);
    }
    accepting.resize(n + (need_sink ? 1 : 0));
    return Dfa::Create(std::move(aps), DfaAlphabet::Full(), static_cast<uint32_t>(start), std::move(next),
                       std::move(accepting));
  }

 private:
  const Token& Peek() const { return t_[pos_]; }
  absl::Status Err(absl::string_view what) const { return reader_.Error(Peek().line, what); }
  bool Expect(absl::string_view punct) {
    if (Peek().kind == T::kPunct && Peek().text == punct) return ++pos_, true;
    return false;
  }

  absl::StatusOr<bool> ParseMarks() {
    ++pos_;  // {
    bool any = false;
    while (Peek().kind == T::kInt) any = true, ++pos_;
    if (!Expect("}")) return Err("expected '}' after acceptance marks");
    return any;
  }

  absl::Status ParseOr(std::vector<LabelOp>& out, int64_t num_ap, size_t depth) {
    SGPLAN_RETURN_IF_ERROR(ParseAnd(out, num_ap, depth));
    while (Expect("|")) {
      SGPLAN_RETURN_IF_ERROR(ParseAnd(out, num_ap, depth));
      out.push_back({LabelOp::kOr});
    }
    return absl::OkStatus();
  }

  absl::Status ParseAnd(std::vector<LabelOp>& out, int64_t num_ap, size_t depth) {
    SGPLAN_RETURN_IF_ERROR(ParseAtom(out, num_ap, depth));
    while (Expect("&")) {
      SGPLAN_RETURN_IF_ERROR(ParseAtom(out, num_ap, depth));
      out.push_back({LabelOp::kAnd});
    }
    return absl::OkStatus();
  }

  absl::Status ParseAtom(std::vector<LabelOp>& out, int64_t num_ap, size_t depth) {
    if (depth > kMaxLabelDepth) return Err("label nested too deeply");
    if (Expect("!")) {
      SGPLAN_RETURN_IF_ERROR(ParseAtom(out, num_ap, depth + 1));
      out.push_back({LabelOp::kNot});
      return absl::OkStatus();
    }
    if (Expect("(")) {
      SGPLAN_RETURN_IF_ERROR(ParseOr(out, num_ap, depth + 1));
      if (!Expect(")")) return Err("expected ')' in label");
      return absl::OkStatus();
    }
    if (Peek().kind == T::kInt) {
      const int64_t ap = t_[pos_++].value;
      if (ap >= num_ap) return Err(absl::StrCat("label uses AP ", ap, " but AP: declares ", num_ap));
      out.push_back({LabelOp::kAp, ap});
      return absl::OkStatus();
    }
    if (Peek().kind == T::kIdent && (Peek().text == "t" || Peek().text == "f")) {
      out.push_back({LabelOp::kConst, Peek().text == "t" ? 1 : 0});
      ++pos_;
      return absl::OkStatus();
    }
    return Err("expected an AP index, t, f, '!' or '(' in the label");
  }

  // Before any expansion: the label's size, and the whole input's expansion work so far.
  absl::Status ChargeLabel(size_t ops, int64_t num_ap, size_t line) {
    if (ops > kMaxLabelOps) {
      return reader_.Error(line, absl::StrCat("label has ", ops, " operators, over the limit of ", kMaxLabelOps));
    }
    const uint64_t letters = uint64_t{1} << num_ap;
    expansion_work_ += ops * std::max<uint64_t>(1, letters / 64) + letters;
    if (expansion_work_ > kMaxExpansionWork) {
      return reader_.Error(
          line, absl::StrCat("the labels so far take ", expansion_work_, " word operations to expand over 2^", num_ap,
                             " letters, over the limit of ", kMaxExpansionWork));
    }
    return absl::OkStatus();
  }

  // Polls the stop once per Interrupt::kPollEvery units of `work`.
  bool Charge(uint64_t work) {
    if (stop_ == nullptr) return false;
    pending_work_ += work;
    if (pending_work_ < common::Interrupt::kPollEvery) return false;
    pending_work_ = 0;
    return stop_->Stopped();
  }

  // Points the edge's letters at its target; a letter already leading elsewhere is non-determinism.
  absl::Status PlaceEdge(const std::vector<uint64_t>& letters, const auto& edge, int64_t q, uint32_t sink,
                         uint32_t* row) const {
    const uint32_t target = static_cast<uint32_t>(edge.target);
    for (size_t w = 0; w < letters.size(); ++w) {
      for (uint64_t bits = letters[w]; bits != 0; bits &= bits - 1) {
        const size_t m = w * 64 + static_cast<size_t>(__builtin_ctzll(bits));
        if (row[m] != sink && row[m] != target) {
          return reader_.Error(edge.line, absl::StrCat("state ", q, " is not deterministic: letter ", m, " leads to ",
                                                       row[m], " and ", edge.target));
        }
        row[m] = target;
      }
    }
    return absl::OkStatus();
  }

  std::vector<Token> t_;
  const Reader& reader_;
  const common::Interrupt* stop_;
  size_t pos_ = 0;
  uint64_t expansion_work_ = 0;
  uint64_t pending_work_ = 0;
};

std::string Quote(absl::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

absl::StatusOr<Dfa> ParseHoa(absl::string_view text, absl::string_view source, const common::Interrupt* stop) {
  Reader reader(text, source);
  SGPLAN_ASSIGN_OR_RETURN(auto tokens, reader.Lex());
  return Parser(std::move(tokens), reader, stop).Parse();
}

absl::StatusOr<std::string> WriteHoa(const Dfa& dfa, absl::string_view name, const common::Interrupt* stop) {
  if (dfa.propositions().size() > kMaxFullAlphabetPropositions) {
    return absl::InvalidArgumentError(absl::StrCat("HOA export needs at most ", kMaxFullAlphabetPropositions,
                                                   " propositions; the automaton has ", dfa.propositions().size()));
  }
  std::vector<std::string> aps;
  for (const auto& p : dfa.propositions()) aps.push_back(Quote(p));
  std::string out =
      absl::StrCat("HOA: v1\nname: ", Quote(name), "\nStates: ", dfa.num_states(), "\nStart: ", dfa.initial_state(),
                   "\nAP: ", aps.size(), aps.empty() ? "" : " ", absl::StrJoin(aps, " "),
                   "\nacc-name: Buchi\nAcceptance: 1 Inf(0)\n"
                   "properties: trans-labels explicit-labels state-acc deterministic complete\n"
                   "/* finite-word reading: a word is accepted when its run ends in a {0} state */\n"
                   "--BODY--\n");
  for (uint32_t q = 0; q < dfa.num_states(); ++q) {
    if (stop != nullptr && stop->Stopped()) {
      return stop->ToStatus(absl::StrCat(q, " of ", dfa.num_states(), " states"), "HOA export");
    }
    absl::StrAppend(&out, "State: ", q, dfa.is_accepting(q) ? " {0}" : "", "\n");
    for (uint32_t t : Successors(dfa, q)) absl::StrAppend(&out, "[", TransitionLabel(dfa, q, t, true), "] ", t, "\n");
  }
  return out + "--END--\n";
}

}  // namespace sgplan::ltl
