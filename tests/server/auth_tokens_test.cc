// Token file parsing, the bearer check, public methods and the loopback rule for plaintext listeners.
#include "server/auth_tokens.h"

#include "gtest/gtest.h"
#include "server/server_config.h"
#include "server/tls_credentials.h"

namespace sgplan::server {
namespace {

TEST(ParseTokensTest, SkipsBlankAndCommentLinesAndTrims) {
  absl::StatusOr<std::vector<std::string>> tokens = ParseTokens("# comment\n\n  alpha  \r\nbeta\n", "file", false);
  ASSERT_TRUE(tokens.ok()) << tokens.status();
  EXPECT_EQ(*tokens, (std::vector<std::string>{"alpha", "beta"}));
  tokens = ParseTokens("a,b , c", "env", true);
  ASSERT_TRUE(tokens.ok()) << tokens.status();
  EXPECT_EQ(*tokens, (std::vector<std::string>{"a", "b", "c"}));
}

TEST(ParseTokensTest, RejectsEmptyAndBlankInsideWithoutEchoingTheToken) {
  EXPECT_EQ(ParseTokens("# only\n\n", "tokens.txt", false).status().code(), absl::StatusCode::kInvalidArgument);
  const absl::Status status = ParseTokens("good\nsecret part\n", "tokens.txt", false).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("tokens.txt: token 2"), absl::string_view::npos) << status;
  EXPECT_EQ(status.message().find("secret"), absl::string_view::npos) << status;
}

TEST(TokenAuthenticatorTest, AcceptsOnlyListedBearerTokens) {
  const TokenAuthenticator auth({"alpha", "beta"}, {});
  const absl::string_view method = "/sgplan.v1.ScenePlanner/Plan";
  EXPECT_TRUE(auth.Check(method, "Bearer alpha").ok());
  EXPECT_TRUE(auth.Check(method, "bearer beta").ok());
  for (absl::string_view bad : {"", "alpha", "Bearer ", "Bearer alph", "Bearer alphaa", "Basic alpha"}) {
    const absl::Status status = auth.Check(method, bad);
    EXPECT_EQ(status.code(), absl::StatusCode::kUnauthenticated) << bad;
    EXPECT_NE(status.message().find("Plan"), absl::string_view::npos) << status;
  }
  EXPECT_EQ(auth.Check(method, "Bearer sneaky").message().find("sneaky"), absl::string_view::npos);
}

TEST(TokenAuthenticatorTest, HealthAndReflectionArePublicByDefault) {
  const TokenAuthenticator open({"t"}, {});
  EXPECT_TRUE(open.Check("/grpc.health.v1.Health/Check", "").ok());
  EXPECT_TRUE(open.Check("/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", "").ok());
  EXPECT_FALSE(open.Check("/sgplan.v1.ScenePlanner/GetStats", "").ok());
  const TokenAuthenticator closed({"t"}, {.public_health = false, .public_reflection = false});
  EXPECT_FALSE(closed.Check("/grpc.health.v1.Health/Check", "").ok());
  EXPECT_FALSE(closed.Check("/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", "").ok());
  EXPECT_TRUE(closed.Check("/grpc.health.v1.Health/Check", "Bearer t").ok());
}

TEST(TransportPolicyTest, PlaintextOnlyOnLoopbackUnlessAllowed) {
  for (const char* address : {"127.0.0.1:1", "127.1.2.3:0", "localhost:5", "[::1]:7"}) {
    EXPECT_TRUE(IsLoopbackAddress(address)) << address;
  }
  for (const char* address : {"0.0.0.0:1", "[::]:1", "10.0.0.1:1", "example.com:1", "128.0.0.1:2"}) {
    EXPECT_FALSE(IsLoopbackAddress(address)) << address;
  }
  ServerConfig config;
  config.listen_address = "0.0.0.0:50051";
  const absl::Status refused = CheckTransportPolicy(config);
  EXPECT_EQ(refused.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(refused.message().find("--allow-insecure-remote"), absl::string_view::npos) << refused;
  config.allow_insecure_remote = true;
  EXPECT_TRUE(CheckTransportPolicy(config).ok());
  config.tls_cert_file = "cert.pem";
  EXPECT_EQ(CheckTransportPolicy(config).code(), absl::StatusCode::kInvalidArgument);  // key missing
}

TEST(SecurityConfigTest, FlagsAndEnvironment) {
  const char* argv[] = {"sgplan-server",
                        "--tls-cert",
                        "c.pem",
                        "--tls-key=k.pem",
                        "--allow-insecure-remote",
                        "--auth-public-health=false"};
  absl::StatusOr<ServerConfig> config = ParseServerConfig(6, argv, [](const char* name) -> const char* {
    return absl::string_view(name) == "SGPLAN_AUTH_TOKENS" ? "x,y" : nullptr;
  });
  ASSERT_TRUE(config.ok()) << config.status();
  EXPECT_EQ(config->tls_cert_file, "c.pem");
  EXPECT_EQ(config->tls_key_file, "k.pem");
  EXPECT_TRUE(config->allow_insecure_remote);
  EXPECT_FALSE(config->auth_public_health);
  EXPECT_TRUE(config->auth_public_reflection);
  EXPECT_EQ(config->auth_tokens, (std::vector<std::string>{"x", "y"}));

  const char* bad[] = {"sgplan-server", "--auth-public-health=maybe"};
  const absl::Status status = ParseServerConfig(2, bad, [](const char*) -> const char* { return nullptr; }).status();
  EXPECT_NE(status.message().find("--auth-public-health"), absl::string_view::npos) << status;
  const char* env_only[] = {"sgplan-server", "--auth-tokens", "x"};
  EXPECT_FALSE(ParseServerConfig(3, env_only, [](const char*) -> const char* { return nullptr; }).ok());
}

}  // namespace
}  // namespace sgplan::server
