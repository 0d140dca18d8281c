// tests/llm: an LlmConfig pointed at a mock server, with small retry delays so retry tests stay fast.
#ifndef SGPLAN_TESTS_LLM_LLM_TEST_CONFIG_H_
#define SGPLAN_TESTS_LLM_LLM_TEST_CONFIG_H_

#include <string>

#include "llm_client/llm_config.h"

namespace sgplan::llm::testing {

inline LlmConfig MockConfig(const std::string& base_url) {
  LlmConfig config;
  config.base_url = base_url;
  config.model = "mock-gpt";
  config.connect_timeout = absl::Seconds(2);
  config.request_timeout = absl::Seconds(5);
  config.retry.max_attempts = 4;
  config.retry.base_delay = absl::Milliseconds(20);
  config.retry.max_delay = absl::Seconds(1);
  config.retry.max_retry_after = absl::Seconds(5);
  return config;
}

}  // namespace sgplan::llm::testing

#endif  // SGPLAN_TESTS_LLM_LLM_TEST_CONFIG_H_
