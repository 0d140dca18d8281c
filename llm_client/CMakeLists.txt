# llm_client/: OpenAI-compatible chat over libcurl, mission translation, guidance, response cache.
find_package(nlohmann_json 3 REQUIRED)

add_library(sgplan_llm STATIC
  chat_client.cc
  chat_json.cc
  curl_transport.cc
  llm_config.cc
  redis_response_cache.cc
  response_cache.cc
  retry_policy.cc
  sha256.cc
  sqlite_response_cache.cc)
add_library(sgplan::llm ALIAS sgplan_llm)
target_include_directories(sgplan_llm PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_llm
  PUBLIC sgplan::core absl::status absl::statusor absl::strings absl::str_format absl::time absl::synchronization
         absl::flat_hash_map absl::flat_hash_set
  PRIVATE CURL::libcurl SQLite::SQLite3 PkgConfig::HIREDIS OpenSSL::Crypto nlohmann_json::nlohmann_json)
