#include "bench/support/flag_values.h"

#include <cstdio>

#include "absl/status/statusor.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"

namespace sgplan::bench {

std::optional<FlagValues> FlagValues::Parse(std::string program, int argc, char** argv,
                                            const std::set<std::string>& valued, const std::set<std::string>& switches,
                                            bool positionals) {
  absl::StatusOr<cli::ParsedArgs> args =
      cli::ParseArgs(std::vector<std::string>(argv + 1, argv + argc), valued, switches);
  if (!args.ok()) {
    std::fprintf(stderr, "%s: %s\n", program.c_str(), std::string(args.status().message()).c_str());
    return std::nullopt;
  }
  if (!positionals && !args->positionals.empty()) {
    std::fprintf(stderr, "%s: unexpected argument '%s'\n", program.c_str(), args->positionals.front().c_str());
    return std::nullopt;
  }
  return FlagValues(std::move(program), *std::move(args));
}

void FlagValues::GetString(const std::string& name, std::string* out) const {
  if (std::optional<std::string> value = args_.Get(name)) *out = *std::move(value);
}

bool FlagValues::GetInt(const std::string& name, int* out, const char* expected,
                        const std::function<bool(int)>& valid) const {
  const std::optional<std::string> value = args_.Get(name);
  if (!value) return true;
  int number = 0;
  if (!absl::SimpleAtoi(*value, &number) || (valid && !valid(number))) return Invalid(name, *value, expected);
  *out = number;
  return true;
}

bool FlagValues::GetDouble(const std::string& name, double* out, const char* expected,
                           const std::function<bool(double)>& valid) const {
  const std::optional<std::string> value = args_.Get(name);
  if (!value) return true;
  double number = 0;
  if (!absl::SimpleAtod(*value, &number) || (valid && !valid(number))) return Invalid(name, *value, expected);
  *out = number;
  return true;
}

std::optional<std::vector<std::string>> FlagValues::GetList(const std::string& name) const {
  const std::optional<std::string> value = args_.Get(name);
  if (!value) return std::nullopt;
  if (*value == "none") return std::vector<std::string>{};
  return std::vector<std::string>(absl::StrSplit(*value, ',', absl::SkipEmpty()));
}

bool FlagValues::GetInt64List(const std::string& name, std::vector<int64_t>* out) const {
  const std::optional<std::vector<std::string>> items = GetList(name);
  if (!items) return true;
  for (const std::string& item : *items) {
    int64_t number = 0;
    if (!absl::SimpleAtoi(item, &number)) return Invalid(name, item, "an integer");
    out->push_back(number);
  }
  return true;
}

bool FlagValues::Invalid(const std::string& name, const std::string& value, const std::string& expected) const {
  std::fprintf(stderr, "%s: --%s: '%s' is not %s\n", program_.c_str(), name.c_str(), value.c_str(), expected.c_str());
  return false;
}

bool FlagValues::Error(const std::string& name, const std::string& message) const {
  std::fprintf(stderr, "%s: --%s: %s\n", program_.c_str(), name.c_str(), message.c_str());
  return false;
}

}  // namespace sgplan::bench
