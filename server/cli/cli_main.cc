// sgplan: the command-line client. `sgplan [--server HOST:PORT] COMMAND...`; `sgplan help` lists commands.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "absl/strings/str_join.h"
#include "server/cli/cli_command.h"

namespace {

std::vector<sgplan::cli::CliCommand> AllCommands() {
  std::vector<sgplan::cli::CliCommand> all;
  for (auto group : {sgplan::cli::HealthCommands, sgplan::cli::LtlCommands}) {
    for (auto& command : group()) all.push_back(std::move(command));
  }
  return all;
}

void PrintUsage(const std::vector<sgplan::cli::CliCommand>& commands) {
  std::printf("Usage: sgplan [--server HOST:PORT] COMMAND [ARGS]\n");
  std::printf("Client for sgplan-server (default server 127.0.0.1:50051, or SGPLAN_SERVER).\n\nCommands:\n");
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

  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (args.empty() && arg == "--server") {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "sgplan: --server needs HOST:PORT\n");
        return sgplan::cli::kExitUsage;
      }
      options.server = argv[++i];
    } else if (args.empty() && arg.starts_with("--server=")) {
      options.server = arg.substr(9);
    } else {
      args.push_back(arg);
    }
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
