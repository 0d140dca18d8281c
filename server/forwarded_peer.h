// The HTTP door calls the service over an in-process channel, where every call has the same peer ("unknown"). It
// forwards its own client's address as call metadata, with a secret only this process knows, so that the service
// logs the real client and counts the per-client plan quota (--max-plans-per-client) by it; a gRPC client that
// sends the same metadata without the secret (random_ids.h, made at start) is not believed.
#ifndef SGPLAN_SERVER_FORWARDED_PEER_H_
#define SGPLAN_SERVER_FORWARDED_PEER_H_

#include <string>

#include <grpcpp/grpcpp.h>

#include "absl/strings/string_view.h"

namespace sgplan::server {

inline constexpr char kForwardedPeerMetadata[] = "x-sgplan-forwarded-peer";
inline constexpr char kForwardingSecretMetadata[] = "x-sgplan-forwarding-secret";

// An HTTP client's address as a gRPC peer string: "ipv4:10.0.0.1:5000", "ipv6:[::1]:5000".
std::string HttpClientPeer(absl::string_view address, int port);
// Adds the forwarded peer and the secret to a call the door makes (nothing when `secret` is empty).
void ForwardPeer(grpc::ClientContext& context, absl::string_view peer, absl::string_view secret);
// The peer forwarded with `secret` (not empty) when the call carries both, else the call's own.
std::string EffectivePeer(const grpc::ServerContextBase& context, absl::string_view secret);

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_FORWARDED_PEER_H_
