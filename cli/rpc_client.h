// What every remote CLI command needs: a ScenePlanner stub for --server, error reporting that maps gRPC
// codes to the CLI's exit codes, and small parsers for comma-separated values.
#ifndef SGPLAN_CLI_RPC_CLIENT_H_
#define SGPLAN_CLI_RPC_CLIENT_H_

#include <memory>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "absl/status/statusor.h"
#include "cli/cli_command.h"
#include "sgplan/v1/scene_planner.grpc.pb.h"

namespace sgplan::cli {

// A channel to --server with the configured TLS credentials and bearer token (added to every call).
std::shared_ptr<grpc::Channel> ServerChannel(const GlobalOptions& options);
std::unique_ptr<sgplan::v1::ScenePlanner::Stub> PlannerStub(const GlobalOptions& options);

// Reads the files of the global security options (--tls-ca, --tls-cert, --tls-key, --token-file) into
// `options`; InvalidArgument naming the option when a file is unreadable or the combination is incomplete.
absl::Status LoadSecurityFiles(const std::string& tls_ca_file, const std::string& tls_cert_file,
                               const std::string& tls_key_file, const std::string& token_file, GlobalOptions* options);

// Prints "sgplan <command>: CODE: message" to stderr; UNAVAILABLE -> kExitUnavailable, else kExitFailure.
int ReportRpcError(const std::string& command, const grpc::Status& status);
// Prints "sgplan <command>: message" and returns kExitUsage.
int ReportUsage(const std::string& command, const std::string& message);

// "1,2,3" -> numbers; InvalidArgument naming `what`.
absl::StatusOr<std::vector<uint64_t>> ParseUintList(const std::string& text, const std::string& what);
absl::StatusOr<std::vector<double>> ParseDoubleList(const std::string& text, const std::string& what);

// Protobuf JSON, one line.
std::string ToJsonLine(const google::protobuf::Message& message);

}  // namespace sgplan::cli

#endif  // SGPLAN_CLI_RPC_CLIENT_H_
