#include "server/server_config.h"

#include <filesystem>
#include "absl/strings/string_view.h"

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/match.h"
#include "absl/strings/str_split.h"

namespace sgplan::server {
namespace {

// HOST:PORT with a non-empty host and a port in 0..65535 (0 = any free port).
absl::Status CheckListenAddress(absl::string_view address, absl::string_view source) {
  const size_t colon = address.rfind(':');
  uint32_t port = 0;
  if (colon == absl::string_view::npos || colon == 0 || !absl::SimpleAtoi(address.substr(colon + 1), &port) ||
      port > 65535) {
    return absl::InvalidArgumentError(
        absl::StrCat(source, ": '", address, "' is not HOST:PORT (e.g. 127.0.0.1:50051)"));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::string> CanonicalDataRoot(absl::string_view path, absl::string_view source) {
  std::error_code error;
  const std::filesystem::path canonical = std::filesystem::canonical(std::filesystem::path(std::string(path)), error);
  if (error || !std::filesystem::is_directory(canonical, error)) {
    return absl::InvalidArgumentError(
        absl::StrCat(source, ": data root '", path, "' does not exist or is not a directory"));
  }
  return canonical.string();
}

}  // namespace

std::string ServerUsage(const char* program) {
  return absl::StrCat(
      "Usage: ", program, " [flags]\n",
      "sgplan-server: the ScenePlanner gRPC service (optimal LTL mission planning on 3D scene graphs).\n\n",
      "Flags (each also read from the environment variable shown; flags win):\n",
      "  --listen HOST:PORT   address to serve on (default 127.0.0.1:50051)      SGPLAN_LISTEN\n",
      "  --data-root DIR      directory LoadScene paths may read; repeatable     SGPLAN_DATA_ROOTS (a:b:c)\n",
      "  --log-level LEVEL    debug, info, warning or error (default info)       SGPLAN_LOG_LEVEL\n",
      "  --help               print this text and exit\n");
}

absl::StatusOr<ServerConfig> ParseServerConfig(int argc, const char* const* argv,
                                               const char* (*getenv)(const char*)) {
  ServerConfig config;
  if (const char* value = getenv("SGPLAN_LISTEN"); value != nullptr && *value != '\0') {
    if (absl::Status s = CheckListenAddress(value, "SGPLAN_LISTEN"); !s.ok()) return s;
    config.listen_address = value;
  }
  if (const char* value = getenv("SGPLAN_DATA_ROOTS"); value != nullptr && *value != '\0') {
    for (absl::string_view root : absl::StrSplit(value, ':', absl::SkipEmpty())) {
      absl::StatusOr<std::string> canonical = CanonicalDataRoot(root, "SGPLAN_DATA_ROOTS");
      if (!canonical.ok()) return canonical.status();
      config.data_roots.push_back(*std::move(canonical));
    }
  }
  if (const char* value = getenv("SGPLAN_LOG_LEVEL"); value != nullptr && *value != '\0') {
    absl::StatusOr<LogLevel> level = ParseLogLevel(value);
    if (!level.ok()) return absl::InvalidArgumentError(absl::StrCat("SGPLAN_LOG_LEVEL: ", level.status().message()));
    config.log_level = *level;
  }

  bool flag_data_roots_seen = false;
  for (int i = 1; i < argc; ++i) {
    absl::string_view arg = argv[i];
    absl::string_view value;
    bool has_inline_value = false;
    if (const size_t eq = arg.find('='); absl::StartsWith(arg, "--") && eq != absl::string_view::npos) {
      value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
      has_inline_value = true;
    }
    auto take_value = [&]() -> absl::StatusOr<absl::string_view> {
      if (has_inline_value) return value;
      if (i + 1 >= argc) return absl::InvalidArgumentError(absl::StrCat("flag ", arg, " needs a value"));
      return absl::string_view(argv[++i]);
    };
    if (arg == "--help" || arg == "-h") {
      config.show_help = true;
    } else if (arg == "--listen") {
      absl::StatusOr<absl::string_view> v = take_value();
      if (!v.ok()) return v.status();
      if (absl::Status s = CheckListenAddress(*v, "--listen"); !s.ok()) return s;
      config.listen_address = std::string(*v);
    } else if (arg == "--data-root") {
      absl::StatusOr<absl::string_view> v = take_value();
      if (!v.ok()) return v.status();
      if (!flag_data_roots_seen) config.data_roots.clear();  // flags replace the environment's list
      flag_data_roots_seen = true;
      absl::StatusOr<std::string> canonical = CanonicalDataRoot(*v, "--data-root");
      if (!canonical.ok()) return canonical.status();
      config.data_roots.push_back(*std::move(canonical));
    } else if (arg == "--log-level") {
      absl::StatusOr<absl::string_view> v = take_value();
      if (!v.ok()) return v.status();
      absl::StatusOr<LogLevel> level = ParseLogLevel(*v);
      if (!level.ok()) return absl::InvalidArgumentError(absl::StrCat("--log-level: ", level.status().message()));
      config.log_level = *level;
    } else {
      return absl::InvalidArgumentError(absl::StrCat("unknown flag '", argv[i], "' (see --help)"));
    }
  }
  return config;
}

}  // namespace sgplan::server
