// Server credentials that check bearer tokens on every call, for TLS and plaintext listeners alike.
//
// Why here and not in the handlers or an interceptor: gRPC 1.51 server interceptors cannot fail a call
// with a status, and a check at the top of each handler is easy to forget in a new RPC. The core's auth
// metadata processor runs before any handler — for ScenePlanner, health and reflection — and answers
// UNAUTHENTICATED itself. The C++ wrapper (grpc::AuthMetadataProcessor) only attaches to TLS credentials,
// while the C API attaches to any core server credentials, including plaintext ones; this class wraps
// core credentials so grpc::ServerBuilder can use them like its own.
#ifndef SGPLAN_SERVER_AUTH_CREDENTIALS_H_
#define SGPLAN_SERVER_AUTH_CREDENTIALS_H_

#include <memory>
#include <string>

#include <grpc/grpc_security.h>
#include <grpcpp/security/server_credentials.h>

#include "server/auth_tokens.h"

namespace sgplan::server {

class AuthenticatingServerCredentials final : public grpc::ServerCredentials {
 public:
  // Takes ownership of `core_credentials`. A null `authenticator` leaves every call open; otherwise each call
  // is checked against its current authenticator.
  AuthenticatingServerCredentials(grpc_server_credentials* core_credentials,
                                  std::shared_ptr<const TokenAuthenticatorSource> authenticator);
  ~AuthenticatingServerCredentials() override;

  // The token processor is installed by the constructor; a second, C++ processor is not supported.
  void SetAuthMetadataProcessor(const std::shared_ptr<grpc::AuthMetadataProcessor>& processor) override;

 private:
  int AddPortToServer(const std::string& addr, grpc_server* server) override;

  grpc_server_credentials* core_credentials_;
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_AUTH_CREDENTIALS_H_
