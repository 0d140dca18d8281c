# llm_client/: OpenAI-compatible chat over libcurl, mission translation, guidance, response cache.
add_library(sgplan_llm INTERFACE)
add_library(sgplan::llm ALIAS sgplan_llm)
target_link_libraries(sgplan_llm INTERFACE sgplan::core)
