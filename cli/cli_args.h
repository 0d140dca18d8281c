// Command-line arguments of one CLI command: positionals and `--name value` / `--name=value` / `--switch`
// options, checked against what the command accepts so a typo is an error, not silently ignored.
#ifndef SGPLAN_CLI_CLI_ARGS_H_
#define SGPLAN_CLI_CLI_ARGS_H_

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace sgplan::cli {

struct ParsedArgs {
  std::vector<std::string> positionals;
  std::map<std::string, std::string> options;  // name without dashes -> value ("" for switches)
  std::optional<std::string> Get(const std::string& name) const;
  bool Has(const std::string& name) const { return options.count(name) > 0; }
};

// `valued` options take a value, `switches` do not. InvalidArgument names the unknown option or missing value.
absl::StatusOr<ParsedArgs> ParseArgs(const std::vector<std::string>& args, const std::set<std::string>& valued,
                                     const std::set<std::string>& switches = {});

}  // namespace sgplan::cli

#endif  // SGPLAN_CLI_CLI_ARGS_H_
