#include "server/server_config.h"

#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

#include <gtest/gtest.h>

namespace sgplan::server {
namespace {

std::map<std::string, std::string>* fake_env = nullptr;
const char* FakeGetenv(const char* name) {
  auto it = fake_env->find(name);
  return it == fake_env->end() ? nullptr : it->second.c_str();
}

class ServerConfigTest : public ::testing::Test {
 protected:
  void SetUp() override { fake_env = &env_; }
  void TearDown() override { fake_env = nullptr; }
  absl::StatusOr<ServerConfig> Parse(std::vector<const char*> args) {
    args.insert(args.begin(), "sgplan-server");
    return ParseServerConfig(static_cast<int>(args.size()), args.data(), FakeGetenv);
  }
  std::map<std::string, std::string> env_;
};

TEST_F(ServerConfigTest, DefaultsListenOnLoopback50051) {
  auto config = Parse({});
  ASSERT_TRUE(config.ok()) << config.status();
  EXPECT_EQ(config->listen_address, "127.0.0.1:50051");
  EXPECT_TRUE(config->data_roots.empty());
}

TEST_F(ServerConfigTest, FlagsOverrideEnvironment) {
  env_["SGPLAN_LISTEN"] = "0.0.0.0:6000";
  EXPECT_EQ(Parse({})->listen_address, "0.0.0.0:6000");
  EXPECT_EQ(Parse({"--listen", "127.0.0.1:7000"})->listen_address, "127.0.0.1:7000");
  EXPECT_EQ(Parse({"--listen=127.0.0.1:7001"})->listen_address, "127.0.0.1:7001");
}

TEST_F(ServerConfigTest, DataRootIsRepeatableAndCanonical) {
  const std::string tmp = std::filesystem::temp_directory_path().string();
  auto config = Parse({"--data-root", tmp.c_str(), "--data-root", "/"});
  ASSERT_TRUE(config.ok()) << config.status();
  ASSERT_EQ(config->data_roots.size(), 2u);
  EXPECT_EQ(config->data_roots[0], std::filesystem::canonical(tmp).string());
  EXPECT_EQ(config->data_roots[1], "/");
}

TEST_F(ServerConfigTest, MissingDataRootNamesTheFlagAndPath) {
  auto config = Parse({"--data-root", "/no/such/dir"});
  ASSERT_FALSE(config.ok());
  EXPECT_EQ(config.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(config.status().message().find("--data-root"), std::string::npos);
  EXPECT_NE(config.status().message().find("/no/such/dir"), std::string::npos);
}

TEST_F(ServerConfigTest, EnvironmentDataRootsAreColonSeparated) {
  env_["SGPLAN_DATA_ROOTS"] = "/:/no/such/dir";
  auto config = Parse({});
  ASSERT_FALSE(config.ok());
  EXPECT_NE(config.status().message().find("SGPLAN_DATA_ROOTS"), std::string::npos);
}

TEST_F(ServerConfigTest, RejectsUnknownFlagsAndBadValues) {
  EXPECT_NE(Parse({"--bogus"}).status().message().find("unknown flag '--bogus'"), std::string::npos);
  EXPECT_NE(Parse({"--listen"}).status().message().find("needs a value"), std::string::npos);
  EXPECT_NE(Parse({"--listen", "nohost"}).status().message().find("HOST:PORT"), std::string::npos);
  EXPECT_NE(Parse({"--listen", "h:70000"}).status().message().find("HOST:PORT"), std::string::npos);
  EXPECT_NE(Parse({"--log-level", "loud"}).status().message().find("--log-level"), std::string::npos);
}

TEST_F(ServerConfigTest, HelpIsRecognised) { EXPECT_TRUE(Parse({"--help"})->show_help); }

}  // namespace
}  // namespace sgplan::server
