// Runs the gRPC server process: listens, registers ScenePlanner + health + reflection, and shuts
// down gracefully on SIGINT/SIGTERM (stop accepting, cancel in-flight calls, exit within 2 s).
#ifndef SGPLAN_SERVER_SERVER_RUNNER_H_
#define SGPLAN_SERVER_SERVER_RUNNER_H_

#include "absl/status/status.h"
#include "server/server_config.h"

namespace sgplan::server {

// Blocks until a termination signal arrives. Returns an error when the server cannot start
// (e.g. the address is taken); OK after a clean shutdown.
absl::Status RunServer(const ServerConfig& config);

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_SERVER_RUNNER_H_
