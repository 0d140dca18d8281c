// A bench's command line as sgplan::cli::ParseArgs reads it (`--name value`, `--name=value`, `--switch`), with
// typed getters for the values. A getter leaves *out alone when its flag is absent; when the value does not parse
// or fails `valid`, it prints "<program>: --<name>: '<value>' is not <expected>" on stderr and returns false.
#ifndef SGPLAN_BENCH_SUPPORT_FLAG_VALUES_H_
#define SGPLAN_BENCH_SUPPORT_FLAG_VALUES_H_

#include <cstdint>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "cli/cli_args.h"

namespace sgplan::bench {

class FlagValues {
 public:
  // argv[1..] against the flags the bench takes. nullopt, with "<program>: <error>" on stderr, on an unknown
  // flag, a flag without its value, or (unless `positionals`) an argument that is not a flag.
  static std::optional<FlagValues> Parse(std::string program, int argc, char** argv,
                                         const std::set<std::string>& valued,
                                         const std::set<std::string>& switches = {}, bool positionals = false);

  bool Has(const std::string& name) const { return args_.Has(name); }
  const std::vector<std::string>& positionals() const { return args_.positionals; }

  void GetString(const std::string& name, std::string* out) const;
  bool GetInt(const std::string& name, int* out, const char* expected = "an integer",
              const std::function<bool(int)>& valid = {}) const;
  bool GetDouble(const std::string& name, double* out, const char* expected = "a number",
                 const std::function<bool(double)>& valid = {}) const;

  // The comma-separated items of --name, empty ones skipped ("none": no items); nullopt when it is absent.
  std::optional<std::vector<std::string>> GetList(const std::string& name) const;
  // GetList's items as integers (read as int64_t, then converted to T); "'<item>' is not an integer" otherwise.
  template <typename T>
  bool GetIntList(const std::string& name, std::vector<T>* out) const {
    std::vector<int64_t> values;
    if (!GetInt64List(name, &values)) return false;
    if (!Has(name)) return true;
    out->clear();
    for (int64_t value : values) out->push_back(static_cast<T>(value));
    return true;
  }

  // Prints "<program>: --<name>: '<value>' is not <expected>"; returns false.
  bool Invalid(const std::string& name, const std::string& value, const std::string& expected) const;
  // Prints "<program>: --<name>: <message>"; returns false.
  bool Error(const std::string& name, const std::string& message) const;

 private:
  FlagValues(std::string program, cli::ParsedArgs args) : program_(std::move(program)), args_(std::move(args)) {}
  bool GetInt64List(const std::string& name, std::vector<int64_t>* out) const;

  std::string program_;
  cli::ParsedArgs args_;
};

}  // namespace sgplan::bench

#endif  // SGPLAN_BENCH_SUPPORT_FLAG_VALUES_H_
