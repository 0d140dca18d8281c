// The `sgplan` command-line client's command table: each command group (health, scene, ltl, ...)
// contributes its commands from its own file, and cli_main dispatches on the leading words.
#ifndef SGPLAN_CLI_CLI_COMMAND_H_
#define SGPLAN_CLI_CLI_COMMAND_H_

#include <functional>
#include <string>
#include <vector>

namespace sgplan::cli {

// Exit codes scripts can rely on.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;      // the operation ran and failed (e.g. server answered an error)
inline constexpr int kExitUsage = 2;        // bad command line
inline constexpr int kExitUnavailable = 3;  // the server could not be reached

struct GlobalOptions {
  std::string server = "127.0.0.1:50051";
  // Transport security (rpc_client.h): contents, not paths — cli_main reads the files once.
  bool tls = false;             // --tls, or implied by --tls-ca / --tls-cert
  std::string tls_ca_pem;       // --tls-ca FILE; "" = system roots
  std::string tls_cert_pem;     // --tls-cert FILE (client certificate for mTLS)
  std::string tls_key_pem;      // --tls-key FILE
  std::string tls_server_name;  // --tls-server-name NAME: the name to verify instead of --server's host
  std::string token;            // --token-file FILE or SGPLAN_TOKEN: sent as "authorization: Bearer <token>"
};

struct CliCommand {
  std::vector<std::string> words;  // e.g. {"scene", "inspect"}
  std::string synopsis;            // argument summary, e.g. "PATH [--robot-radius M]"
  std::string help;                // one line
  // Receives the arguments after the command words.
  std::function<int(const GlobalOptions&, const std::vector<std::string>&)> run;
};

std::vector<CliCommand> HealthCommands();
std::vector<CliCommand> ServiceCommands();
std::vector<CliCommand> PlanCommands();
std::vector<CliCommand> SceneCommands();
// `sgplan scene update ...`: UpdateScene (cli/scene_update_command.cc).
std::vector<CliCommand> SceneUpdateCommands();
// `sgplan ltl ...`: offline mission formula tools (cli/ltl_commands.cc).
std::vector<CliCommand> LtlCommands();

}  // namespace sgplan::cli

#endif  // SGPLAN_CLI_CLI_COMMAND_H_
