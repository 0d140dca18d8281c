#include "core/guide/guide_table.h"

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"

namespace sgplan::guide {
namespace {

// Accepts "42", "room_42", "object_42" (the prefix must fit the argument's kind when present).
bool ParseId(absl::string_view text, absl::string_view prefix, int64_t* id) {
  text = absl::StripAsciiWhitespace(text);
  absl::ConsumePrefix(&text, prefix);
  return absl::SimpleAtoi(text, id);
}

}  // namespace

std::string FormatGuideCall(const GuideCall& call) {
  return absl::StrCat(call.kind == GuideCall::Kind::kMove ? "move(" : "reach(", call.first, ", ", call.second, ")");
}

absl::StatusOr<GuideCall> ParseGuideCall(absl::string_view text) {
  absl::string_view rest = absl::StripAsciiWhitespace(text);
  GuideCall call;
  absl::string_view second_prefix;
  if (absl::ConsumePrefix(&rest, "move")) {
    call.kind = GuideCall::Kind::kMove;
    second_prefix = "room_";
  } else if (absl::ConsumePrefix(&rest, "reach")) {
    call.kind = GuideCall::Kind::kReach;
    second_prefix = "object_";
  } else {
    return absl::InvalidArgumentError(absl::StrCat("guide call '", text, "': expected move(a, b) or reach(a, b)"));
  }
  rest = absl::StripLeadingAsciiWhitespace(rest);
  if (!absl::ConsumePrefix(&rest, "(") || !absl::ConsumeSuffix(&rest, ")")) {
    return absl::InvalidArgumentError(absl::StrCat("guide call '", text, "': expected parenthesised arguments"));
  }
  std::vector<absl::string_view> args = absl::StrSplit(rest, ',');
  if (args.size() != 2) {
    return absl::InvalidArgumentError(
        absl::StrCat("guide call '", text, "': expected 2 arguments, found ", args.size()));
  }
  if (!ParseId(args[0], "room_", &call.first) || !ParseId(args[1], second_prefix, &call.second)) {
    return absl::InvalidArgumentError(absl::StrCat("guide call '", text, "': arguments must be integer ids"));
  }
  return call;
}

const Guide* GuideTable::Find(int64_t room, int32_t state) const {
  auto it = guides_.find(Key{room, state});
  return it == guides_.end() ? nullptr : &it->second;
}

}  // namespace sgplan::guide
