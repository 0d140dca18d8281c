#include "server/server_config.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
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

TEST_F(ServerConfigTest, PlansPerClientDefaultsToSlotsPlusHalfTheQueue) {
  auto config = Parse({"--max-plans", "4", "--max-queued-plans", "7"});
  ASSERT_TRUE(config.ok()) << config.status();
  EXPECT_EQ(config->max_plans_per_client, 4 + 4);
  EXPECT_EQ(Parse({"--max-plans", "4", "--max-plans-per-client", "0"})->max_plans_per_client, 0);
  env_["SGPLAN_MAX_PLANS_PER_CLIENT"] = "3";
  EXPECT_EQ(Parse({})->max_plans_per_client, 3);
  EXPECT_EQ(Parse({"--max-plans-per-client=5"})->max_plans_per_client, 5);
  auto bad = Parse({"--max-plans-per-client", "-1"});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("--max-plans-per-client"), std::string::npos) << bad.status();
}

TEST_F(ServerConfigTest, PlannerBudgetsDefaultToTheirDocumentedSizesAndTakeFlagOrEnvironment) {
  EXPECT_EQ(Parse({})->heuristic_table_budget_bytes, 256ull << 20);
  EXPECT_EQ(Parse({})->level_field_budget_bytes, 128ull << 20);
  EXPECT_EQ(Parse({"--level-field-budget-bytes", "0"})->level_field_budget_bytes, 0u);
  env_["SGPLAN_LEVEL_FIELD_BUDGET_BYTES"] = "1048576";
  EXPECT_EQ(Parse({})->level_field_budget_bytes, 1048576u);
  auto bad = Parse({"--level-field-budget-bytes", "-1"});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("--level-field-budget-bytes"), std::string::npos) << bad.status();
}

TEST_F(ServerConfigTest, MallocArenaMaxDefaultsToOneArenaAndIsBounded) {
  EXPECT_EQ(Parse({})->malloc_arena_max, 1u);
  EXPECT_EQ(Parse({"--malloc-arena-max", "0"})->malloc_arena_max, 0u);  // glibc's own default
  env_["SGPLAN_MALLOC_ARENA_MAX"] = "4";
  EXPECT_EQ(Parse({})->malloc_arena_max, 4u);
  for (const char* bad : {"-1", "1025", "two"}) {
    auto config = Parse({"--malloc-arena-max", bad});
    ASSERT_FALSE(config.ok()) << bad;
    EXPECT_NE(config.status().message().find("--malloc-arena-max"), std::string::npos) << config.status();
  }
}

TEST_F(ServerConfigTest, TlsReloadIntervalIsWholeSeconds) {
  EXPECT_EQ(Parse({})->tls_reload_interval_s, 60u);
  EXPECT_EQ(Parse({"--tls-reload-interval-s", "1"})->tls_reload_interval_s, 1u);
  auto zero = Parse({"--tls-reload-interval-s", "0"});
  ASSERT_FALSE(zero.ok());
  EXPECT_NE(zero.status().message().find("--tls-reload-interval-s"), std::string::npos) << zero.status();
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

TEST_F(ServerConfigTest, NoLlmEndpointByDefault) {
  auto config = Parse({});
  ASSERT_TRUE(config.ok()) << config.status();
  EXPECT_FALSE(LlmEnabled(*config));
  EXPECT_TRUE(config->llm.cache_url.empty());
}

TEST_F(ServerConfigTest, LlmRowsFromFlagsAndEnvironment) {
  env_["OPENAI_BASE_URL"] = "http://127.0.0.1:8000/v1";
  env_["OPENAI_API_KEY"] = "sk-env";
  env_["SGPLAN_LLM_CONCURRENCY"] = "7";
  auto config = Parse({"--llm-model", "gpt-4o", "--llm-timeout-s", "30", "--llm-max-attempts", "2",
                       "--llm-translation-attempts", "5", "--state-dir", "/var/lib/sgplan"});
  ASSERT_TRUE(config.ok()) << config.status();
  EXPECT_TRUE(LlmEnabled(*config));
  EXPECT_EQ(config->llm.base_url, "http://127.0.0.1:8000/v1");
  EXPECT_EQ(config->llm.model, "gpt-4o");
  EXPECT_EQ(config->llm.api_key.Reveal(), "sk-env");
  EXPECT_EQ(config->llm.request_timeout, absl::Seconds(30));
  EXPECT_EQ(config->llm.retry.max_attempts, 2);
  EXPECT_EQ(config->llm.translation_attempts, 5);
  EXPECT_EQ(config->llm.guidance_concurrency, 7);
  EXPECT_EQ(config->llm.cache_url, "sqlite:///var/lib/sgplan/llm_cache.db");
  // SGPLAN_LLM_BASE_URL wins over OPENAI_BASE_URL, a flag over both.
  env_["SGPLAN_LLM_BASE_URL"] = "https://api.example.com/v1";
  EXPECT_EQ(Parse({})->llm.base_url, "https://api.example.com/v1");
  EXPECT_EQ(Parse({"--llm-base-url", "http://localhost:1/v1"})->llm.base_url, "http://localhost:1/v1");
}

TEST_F(ServerConfigTest, LlmCacheSettings) {
  EXPECT_EQ(Parse({"--llm-cache", "redis://cache:6379/2"})->llm.cache_url, "redis://cache:6379/2");
  EXPECT_EQ(Parse({"--llm-cache", "/tmp/c.db"})->llm.cache_url, "sqlite:///tmp/c.db");
  EXPECT_EQ(Parse({"--llm-cache", "none", "--state-dir", "/tmp"})->llm.cache_url, "");
  auto bad = Parse({"--llm-cache", "memcached://x"});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("--llm-cache"), std::string::npos) << bad.status();
}

TEST_F(ServerConfigTest, LlmKeyFileIsReadAtStartAndNeverQuoted) {
  const std::string path = (std::filesystem::temp_directory_path() / "sgplan_config_test_key").string();
  std::ofstream(path) << "  sk-from-file  \nsecond line\n";
  env_["OPENAI_API_KEY"] = "sk-env";
  auto config = Parse({"--llm-base-url", "http://127.0.0.1:9/v1", "--llm-api-key-file", path.c_str()});
  ASSERT_TRUE(config.ok()) << config.status();
  EXPECT_EQ(config->llm.api_key.Reveal(), "sk-from-file");
  std::filesystem::remove(path);
  auto missing = Parse({"--llm-base-url", "http://127.0.0.1:9/v1", "--llm-api-key-file", path.c_str()});
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("--llm-api-key-file"), std::string::npos) << missing.status();
}

TEST_F(ServerConfigTest, BadLlmValuesNameTheirFlagOrVariable) {
  for (const std::vector<const char*>& args : std::vector<std::vector<const char*>>{{"--llm-base-url", "ftp://x"},
                                                                                    {"--llm-timeout-s", "0"},
                                                                                    {"--llm-max-attempts", "99"},
                                                                                    {"--llm-translation-attempts", "0"},
                                                                                    {"--llm-concurrency", "x"}}) {
    auto config = Parse(args);
    ASSERT_FALSE(config.ok()) << args[0];
    EXPECT_NE(config.status().message().find(args[0]), std::string::npos) << config.status();
  }
  env_["SGPLAN_LLM_TIMEOUT_S"] = "-1";
  auto config = Parse({});
  ASSERT_FALSE(config.ok());
  EXPECT_NE(config.status().message().find("SGPLAN_LLM_TIMEOUT_S"), std::string::npos) << config.status();
}

TEST_F(ServerConfigTest, InputExpansionLimitsHaveDefaultsFlagsAndEnvironment) {
  auto defaults = Parse({});
  ASSERT_TRUE(defaults.ok()) << defaults.status();
  EXPECT_EQ(defaults->max_yaml_bytes, 16u << 20);
  EXPECT_EQ(defaults->max_yaml_nodes, 2'000'000u);
  EXPECT_EQ(defaults->max_yaml_aliases, 100'000u);
  EXPECT_EQ(defaults->max_scene_file_bytes, 256u << 20);
  EXPECT_EQ(defaults->max_grid_cells, 4 * defaults->max_scene_nodes);  // follows --max-scene-nodes unless set
  EXPECT_EQ(Parse({"--max-scene-nodes", "1000"})->max_grid_cells, 4000u);
  env_["SGPLAN_MAX_YAML_NODES"] = "5000";
  env_["SGPLAN_MAX_GRID_CELLS"] = "123";
  auto set = Parse({"--max-yaml-aliases", "0", "--max-scene-file-bytes", "4096", "--max-yaml-bytes=2048"});
  ASSERT_TRUE(set.ok()) << set.status();
  EXPECT_EQ(set->max_yaml_nodes, 5000u);
  EXPECT_EQ(set->max_grid_cells, 123u);
  EXPECT_EQ(set->max_yaml_aliases, 0u);
  EXPECT_EQ(set->max_scene_file_bytes, 4096u);
  EXPECT_EQ(set->max_yaml_bytes, 2048u);
  for (const char* bad :
       {"--max-yaml-nodes=0", "--max-grid-cells=0", "--max-scene-file-bytes=10", "--max-yaml-bytes=x"}) {
    const absl::Status s = Parse({bad}).status();
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << bad;
    EXPECT_NE(s.message().find(std::string(bad).substr(0, std::string(bad).find('='))), std::string::npos) << s;
  }
}

TEST_F(ServerConfigTest, EmptyOrBlankTokenSettingsAreRefusedNamingTheSetting) {
  for (const char* value : {"", " ", "\t"}) {
    auto flag = Parse({"--auth-token-file", value});
    EXPECT_TRUE(absl::IsInvalidArgument(flag.status())) << "'" << value << "'";
    EXPECT_NE(flag.status().message().find("--auth-token-file"), std::string::npos) << flag.status();
  }
  auto inline_flag = Parse({"--auth-token-file="});
  EXPECT_NE(inline_flag.status().message().find("--auth-token-file is set but empty"), std::string::npos)
      << inline_flag.status();
  for (const char* name : {"SGPLAN_AUTH_TOKEN_FILE", "SGPLAN_AUTH_TOKENS"}) {
    for (const char* value : {"", "  "}) {
      env_ = {{name, value}};
      auto config = Parse({});
      EXPECT_TRUE(absl::IsInvalidArgument(config.status())) << name << "='" << value << "'";
      EXPECT_NE(config.status().message().find(name), std::string::npos) << config.status();
    }
  }
  env_ = {{"SGPLAN_AUTH_TOKENS", "a,b"}};
  auto tokens = Parse({});
  ASSERT_TRUE(tokens.ok()) << tokens.status();
  EXPECT_TRUE(AuthEnabled(*tokens));
  env_.clear();
  EXPECT_FALSE(AuthEnabled(*Parse({}))) << "left out entirely, the settings mean no tokens";
}

TEST_F(ServerConfigTest, ResponseGuidanceAndStartLimitsHaveDefaultsFlagsAndVariables) {
  auto defaults = Parse({});
  ASSERT_TRUE(defaults.ok()) << defaults.status();
  EXPECT_EQ(defaults->llm.max_response_bytes, 4 << 20);
  EXPECT_EQ(defaults->llm.max_guidance_prompts, 1024);
  EXPECT_EQ(defaults->max_start_distance_m, 2.0);
  env_ = {{"SGPLAN_LLM_MAX_RESPONSE_BYTES", "65536"},
          {"SGPLAN_LLM_MAX_GUIDANCE_PROMPTS", "50"},
          {"SGPLAN_MAX_START_DISTANCE_M", "0.5"}};
  auto from_env = Parse({});
  ASSERT_TRUE(from_env.ok()) << from_env.status();
  EXPECT_EQ(from_env->llm.max_response_bytes, 65536);
  EXPECT_EQ(from_env->llm.max_guidance_prompts, 50);
  EXPECT_EQ(from_env->max_start_distance_m, 0.5);
  auto flags =
      Parse({"--llm-max-response-bytes", "2048", "--llm-max-guidance-prompts", "7", "--max-start-distance-m", "10"});
  ASSERT_TRUE(flags.ok()) << flags.status();
  EXPECT_EQ(flags->llm.max_response_bytes, 2048);
  EXPECT_EQ(flags->llm.max_guidance_prompts, 7);
  EXPECT_EQ(flags->max_start_distance_m, 10.0);
  for (std::vector<const char*> bad : {std::vector<const char*>{"--llm-max-response-bytes", "10"},
                                       {"--llm-max-guidance-prompts", "0"},
                                       {"--max-start-distance-m", "-1"},
                                       {"--max-start-distance-m", "nan"}}) {
    auto config = Parse(bad);
    EXPECT_TRUE(absl::IsInvalidArgument(config.status())) << bad[0] << " " << bad[1];
    EXPECT_NE(config.status().message().find(bad[0]), std::string::npos) << config.status();
  }
}

TEST_F(ServerConfigTest, HelpIsRecognised) { EXPECT_TRUE(Parse({"--help"})->show_help); }

}  // namespace
}  // namespace sgplan::server
