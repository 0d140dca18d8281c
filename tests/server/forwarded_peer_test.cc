// An HTTP client's address, forwarded by the HTTP door, is the same client key as a gRPC client's from that address.
#include "server/forwarded_peer.h"

#include <gtest/gtest.h>

#include "server/client_quota.h"

namespace sgplan::server {
namespace {

TEST(ForwardedPeerTest, AnHttpClientsAddressIsAGrpcPeerStringOfTheSameClientKey) {
  EXPECT_EQ(HttpClientPeer("10.0.0.7", 5123), "ipv4:10.0.0.7:5123");
  EXPECT_EQ(HttpClientPeer("::1", 80), "ipv6:[::1]:80");
  EXPECT_EQ(ClientKeyOf("", HttpClientPeer("10.0.0.7", 5123)), ClientKeyOf("", "ipv4:10.0.0.7:40000"));
  EXPECT_EQ(ClientKeyOf("", HttpClientPeer("fe80::2", 1)), "ip:fe80::2");
}

}  // namespace
}  // namespace sgplan::server
