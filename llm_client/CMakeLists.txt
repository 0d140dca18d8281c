# llm_client/: OpenAI-compatible chat over libcurl, mission translation, guidance, response cache.
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)

# The prompt templates are compiled in as raw string literals; editing one re-runs CMake.
file(GLOB SGPLAN_PROMPT_FILES ${CMAKE_CURRENT_SOURCE_DIR}/prompts/*.prompt)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SGPLAN_PROMPT_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/prompts)
set(SGPLAN_PROMPT_ENTRIES "")
foreach(prompt_file ${SGPLAN_PROMPT_FILES})
  file(READ ${prompt_file} prompt_text)
  get_filename_component(prompt_name ${prompt_file} NAME)
  string(APPEND SGPLAN_PROMPT_ENTRIES "      {\"${prompt_name}\", R\"sgplan_prompt(${prompt_text})sgplan_prompt\"},\n")
endforeach()
configure_file(prompt_files.cc.in ${CMAKE_CURRENT_BINARY_DIR}/prompt_files.cc @ONLY)

add_library(sgplan_llm STATIC
  body_decoder.cc
  chat_client.cc
  chat_json.cc
  curl_transport.cc
  entity_mentions.cc
  guidance_generator.cc
  guidance_parser.cc
  llm_config.cc
  ltl_formula_checker.cc
  mission_translator.cc
  prompt_template.cc
  redis_response_cache.cc
  response_cache.cc
  retry_policy.cc
  scene_context_builder.cc
  sqlite_response_cache.cc
  write_behind_cache.cc
  ${CMAKE_CURRENT_BINARY_DIR}/prompt_files.cc)
add_library(sgplan::llm ALIAS sgplan_llm)
target_include_directories(sgplan_llm PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_llm
  PUBLIC sgplan::core sgplan::common_hash sgplan::redis absl::status absl::statusor absl::strings absl::str_format absl::time absl::synchronization
         absl::flat_hash_map absl::flat_hash_set
  PRIVATE CURL::libcurl ZLIB::ZLIB SQLite::SQLite3 OpenSSL::Crypto nlohmann_json::nlohmann_json)
