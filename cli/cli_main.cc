// sgplan: the command-line client. `sgplan [--server HOST:PORT] COMMAND...`; `sgplan help` lists commands.
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "absl/strings/str_join.h"
#include "cli/cli_command.h"
#include "cli/rpc_client.h"

namespace {

std::vector<sgplan::cli::CliCommand> AllCommands() {
  std::vector<sgplan::cli::CliCommand> all;
  for (auto group : {sgplan::cli::HealthCommands, sgplan::cli::SceneCommands, sgplan::cli::ServiceCommands,
                     sgplan::cli::SceneUpdateCommands, sgplan::cli::PlanCommands, sgplan::cli::LtlCommands}) {
    for (auto& command : group()) all.push_back(std::move(command));
  }
  return all;
}

void PrintUsage(const std::vector<sgplan::cli::CliCommand>& commands) {
  std::printf("Usage: sgplan [--server HOST:PORT] [SECURITY OPTIONS] COMMAND [ARGS]\n");
  std::printf("Client for sgplan-server (default server 127.0.0.1:50051, or SGPLAN_SERVER).\n\n");
  std::printf("Security options (before the command):\n");
  std::printf("  --tls                 use TLS, verifying the server with the system's roots\n");
  std::printf("  --tls-ca FILE         use TLS, verifying the server with this PEM CA\n");
  std::printf("  --tls-cert FILE       client certificate for mutual TLS (with --tls-key)\n");
  std::printf("  --tls-key FILE        private key of --tls-cert\n");
  std::printf("  --tls-server-name N   verify the server's certificate for name N (e.g. when --server is an IP)\n");
  std::printf("  --token-file FILE     bearer token to send (first non-blank, non-# line; or SGPLAN_TOKEN)\n\n");
  std::printf("Commands:\n");
  for (const auto& command : commands) {
    const std::string name = absl::StrJoin(command.words, " ");
    std::printf("  %-18s %-34s %s\n", name.c_str(), command.synopsis.c_str(), command.help.c_str());
  }
  std::printf("\nExit codes: 0 ok, 1 failed, 2 usage error, 3 server unreachable.\n");
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<sgplan::cli::CliCommand> commands = AllCommands();
  sgplan::cli::GlobalOptions options;
  if (const char* env = std::getenv("SGPLAN_SERVER"); env != nullptr && *env != '\0') options.server = env;

  if (const char* env = std::getenv("SGPLAN_TOKEN"); env != nullptr && *env != '\0') options.token = env;

  // Global options come before the command words: --server and the security options.
  std::map<std::string, std::string> files;  // tls-ca, tls-cert, tls-key, token-file -> path
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (!args.empty() || !arg.starts_with("--") || arg == "--help") {
      args.push_back(arg);
      continue;
    }
    if (arg == "--tls") {
      options.tls = true;
      continue;
    }
    std::string name = arg.substr(2);
    std::string value;
    bool has_value = false;
    if (const size_t eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      has_value = true;
    }
    if (name != "server" && name != "tls-ca" && name != "tls-cert" && name != "tls-key" && name != "token-file" &&
        name != "tls-server-name") {
      args.push_back(arg);  // not a global option: the command reports it
      continue;
    }
    if (!has_value) {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "sgplan: --%s needs a value\n", name.c_str());
        return sgplan::cli::kExitUsage;
      }
      value = argv[++i];
    }
    if (name == "server") {
      options.server = value;
    } else if (name == "tls-server-name") {
      options.tls_server_name = value;
      options.tls = true;
    } else {
      files[name] = value;
    }
  }
  if (absl::Status status = sgplan::cli::LoadSecurityFiles(files["tls-ca"], files["tls-cert"], files["tls-key"],
                                                           files["token-file"], &options);
      !status.ok()) {
    std::fprintf(stderr, "sgplan: %s\n", std::string(status.message()).c_str());
    return sgplan::cli::kExitUsage;
  }
  if (args.empty() || args[0] == "help" || args[0] == "--help" || args[0] == "-h") {
    PrintUsage(commands);
    return args.empty() ? sgplan::cli::kExitUsage : sgplan::cli::kExitOk;
  }
  // Longest match of command words wins.
  const sgplan::cli::CliCommand* best = nullptr;
  for (const auto& command : commands) {
    if (command.words.size() > args.size()) continue;
    bool matches = true;
    for (size_t i = 0; i < command.words.size(); ++i) matches = matches && command.words[i] == args[i];
    if (matches && (best == nullptr || command.words.size() > best->words.size())) best = &command;
  }
  if (best == nullptr) {
    std::fprintf(stderr, "sgplan: unknown command '%s' (see 'sgplan help')\n", absl::StrJoin(args, " ").c_str());
    return sgplan::cli::kExitUsage;
  }
  return best->run(options, std::vector<std::string>(args.begin() + best->words.size(), args.end()));
}
