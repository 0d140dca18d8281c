// The listener's transport security: TLS (optionally requiring client certificates signed by a given CA)
// or plaintext, which is refused on non-loopback addresses unless explicitly allowed. Certificates and keys
// are read and checked at startup so a bad file is reported by name instead of as a failed listen; after
// that gRPC's file watcher re-reads them every --tls-reload-interval-s, so a rotated certificate, key or
// client CA is used by new handshakes without a restart.
#ifndef SGPLAN_SERVER_TLS_CREDENTIALS_H_
#define SGPLAN_SERVER_TLS_CREDENTIALS_H_

#include <memory>

#include <grpcpp/security/server_credentials.h>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "server/auth_tokens.h"
#include "server/server_config.h"

namespace sgplan::server {

// True for localhost, 127.0.0.0/8 and ::1 (HOST:PORT, IPv6 hosts in brackets).
bool IsLoopbackAddress(absl::string_view listen_address);

// FailedPrecondition naming --allow-insecure-remote when a plaintext listener would face the network;
// InvalidArgument when only one of --tls-cert/--tls-key is set or --tls-client-ca comes without them.
absl::Status CheckTransportPolicy(const ServerConfig& config);

// The bearer-token check configured by --auth-token-file / SGPLAN_AUTH_TOKENS; null when none is.
absl::StatusOr<std::shared_ptr<const TokenAuthenticator>> MakeAuthenticator(const ServerConfig& config);

// Credentials for config.listen_address, TLS when a certificate is configured, checking tokens when
// `authenticator` is set (its current authenticator checks each call). Errors name the flag whose file is
// missing or invalid.
absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeServerCredentials(
    const ServerConfig& config, std::shared_ptr<const TokenAuthenticatorSource> authenticator);

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_TLS_CREDENTIALS_H_
