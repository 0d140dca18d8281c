#include "server/forwarded_peer.h"

#include <openssl/crypto.h>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace sgplan::server {
namespace {

// The value of `key` in the call's metadata; empty when absent.
absl::string_view MetadataValue(const grpc::ServerContextBase& context, absl::string_view key) {
  const auto& metadata = context.client_metadata();
  const auto found = metadata.find(grpc::string_ref(key.data(), key.size()));
  if (found == metadata.end()) return {};
  return absl::string_view(found->second.data(), found->second.size());
}

}  // namespace

std::string HttpClientPeer(absl::string_view address, int port) {
  if (absl::StrContains(address, ':')) return absl::StrCat("ipv6:[", address, "]:", port);
  return absl::StrCat("ipv4:", address, ":", port);
}

void ForwardPeer(grpc::ClientContext& context, absl::string_view peer, absl::string_view secret) {
  if (secret.empty() || peer.empty()) return;
  context.AddMetadata(kForwardedPeerMetadata, std::string(peer));
  context.AddMetadata(kForwardingSecretMetadata, std::string(secret));
}

std::string EffectivePeer(const grpc::ServerContextBase& context, absl::string_view secret) {
  if (!secret.empty()) {
    const absl::string_view given = MetadataValue(context, kForwardingSecretMetadata);
    const absl::string_view peer = MetadataValue(context, kForwardedPeerMetadata);
    // Constant time: the comparison says nothing of how much of a guess was right.
    if (given.size() == secret.size() && !peer.empty() &&
        CRYPTO_memcmp(given.data(), secret.data(), secret.size()) == 0) {
      return std::string(peer);
    }
  }
  return context.peer();
}

}  // namespace sgplan::server
