# Fuzzing of untrusted inputs beyond LTL: native scene files, the reference-grid importer, reference guide
# tables and LLM answers.
# The checks are shared by the libFuzzer targets (SGPLAN_FUZZ builds) and the corpus replay (all builds).
add_library(sgplan_input_fuzz_checks STATIC input_checks.cc)
target_include_directories(sgplan_input_fuzz_checks PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_input_fuzz_checks PUBLIC sgplan::scene sgplan::guide sgplan::llm sgplan_scene_test_util)
sgplan_add_test(input_fuzz_regression_test unit SOURCES input_regression_test.cc
  LIBS sgplan_input_fuzz_checks sgplan::common_io)

if(SGPLAN_FUZZ)
  set(input_fuzz_kinds scene_binary scene_json grid_yaml grid_png llm_answer guide_yaml spark_dsg)  # index = SGPLAN_FUZZ_TARGET
  foreach(target IN LISTS input_fuzz_kinds)
    list(FIND input_fuzz_kinds ${target} index)
    set(name input_fuzz_${target})
    add_executable(${name} input_fuzzer.cc)
    target_compile_definitions(${name} PRIVATE SGPLAN_FUZZ_TARGET=${index})
    target_link_libraries(${name} PRIVATE sgplan_input_fuzz_checks)
    sgplan_fuzz_coverage(${name})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    sgplan_add_fuzz_run(${target} ${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target} 65536)
  endforeach()
endif()
