# tests/llm: the LLM client against a scripted mock server (mock_llm_server.*, a test double).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)

add_library(sgplan_llm_test_support STATIC mock_llm_server.cc)
target_include_directories(sgplan_llm_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_llm_test_support PUBLIC PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
  absl::synchronization absl::time absl::strings PRIVATE ZLIB::ZLIB)

sgplan_add_test(llm_chat_client_retry_test unit SOURCES chat_client_retry_test.cc
  LIBS sgplan::llm sgplan_llm_test_support)

add_library(sgplan_redis_test_support STATIC redis_server_process.cc ${PROJECT_SOURCE_DIR}/tests/support/loopback_port.cc)
target_include_directories(sgplan_redis_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_redis_test_support PUBLIC PkgConfig::HIREDIS absl::time)

sgplan_add_test(llm_response_cache_test unit SOURCES response_cache_test.cc
  LIBS sgplan::llm sgplan_llm_test_support sgplan_redis_test_support SQLite::SQLite3 PkgConfig::HIREDIS)

# A FormulaChecker over the paper's prefix word lists (the paper scenes themselves: sgplan_paper_llm_support).
add_library(sgplan_llm_word_prefix_checker STATIC word_prefix_checker.cc)
target_include_directories(sgplan_llm_word_prefix_checker PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_llm_word_prefix_checker PUBLIC sgplan::llm absl::strings absl::flat_hash_map)

sgplan_add_test(llm_mission_translation_test unit SOURCES mission_translation_test.cc
  LIBS sgplan::llm sgplan_llm_test_support sgplan_paper_llm_support sgplan_llm_word_prefix_checker)

sgplan_add_test(llm_guidance_parser_test unit SOURCES guidance_parser_test.cc LIBS sgplan::llm)
sgplan_add_test(llm_guidance_generation_test unit SOURCES guidance_generation_test.cc
  LIBS sgplan::llm sgplan_llm_test_support sgplan_paper_llm_support)
sgplan_add_test(llm_ltl_formula_checker_test unit SOURCES ltl_formula_checker_test.cc
  LIBS sgplan::llm sgplan_paper_llm_support)
sgplan_add_test(llm_write_behind_cache_test unit SOURCES write_behind_cache_test.cc LIBS sgplan::llm)
sgplan_add_test(llm_response_limit_test unit SOURCES response_limit_test.cc LIBS sgplan::llm sgplan_llm_test_support)
sgplan_add_test(llm_body_decoder_test unit SOURCES body_decoder_test.cc LIBS sgplan::llm ZLIB::ZLIB)
