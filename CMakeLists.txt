cmake_minimum_required(VERSION 3.25)
project(sgplan VERSION 0.1.0 LANGUAGES CXX C)

# Settings for the whole tree: C++20, warnings on, Release unless told otherwise.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(SGPLAN_WERROR "Treat warnings as errors" OFF)
option(SGPLAN_SANITIZE "Build with ASan + UBSan" OFF)
option(SGPLAN_TSAN "Build with ThreadSanitizer (clang; scripts/sanitize.sh builds the concurrency tests)" OFF)
option(SGPLAN_BUILD_TESTS "Build the test suite" ON)
option(SGPLAN_BENCHMARKS "Build the benchmarks (off in the sanitizer trees; sgplan-load is built with the tests)" ON)
option(SGPLAN_FUZZ "Build the libFuzzer targets (clang only; see scripts/fuzz.sh)" OFF)

add_compile_options(-Wall -Wextra)
# libcurl's and yaml-cpp's targets ask for 64-bit file offsets (already the default on 64-bit Linux): set for the
# whole tree so that every target sees the same system headers and the precompiled headers stay valid everywhere.
add_compile_definitions(_FILE_OFFSET_BITS=64)

# lld links the test executables several times faster than the default BFD linker (same output).
option(SGPLAN_LLD "Link with lld when it is installed" ON)
find_program(SGPLAN_LLD_PROGRAM ld.lld)
if(SGPLAN_LLD AND SGPLAN_LLD_PROGRAM)
  add_link_options(-fuse-ld=lld)
endif()
if(SGPLAN_WERROR)
  add_compile_options(-Werror)
endif()
if(SGPLAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # GCC 12 reports false maybe-uninitialized warnings inside libstdc++ under ASan instrumentation.
  add_compile_options(-Wno-maybe-uninitialized)
endif()

if(SGPLAN_TSAN)
  if(SGPLAN_SANITIZE OR SGPLAN_FUZZ)
    message(FATAL_ERROR "SGPLAN_TSAN cannot be combined with SGPLAN_SANITIZE or SGPLAN_FUZZ (ASan)")
  endif()
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    # GCC 12 turns std::atomic_thread_fence in gRPC/abseil headers into -Wtsan warnings (errors here).
    message(FATAL_ERROR "SGPLAN_TSAN needs clang: -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

if(SGPLAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SGPLAN_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  # ASan + UBSan everywhere (the whole suite runs in this tree too); UB is fatal (not just printed), so the
  # fuzzer and the suite both stop on it. Coverage feedback only where the fuzz targets look (sgplan_fuzz_coverage
  # below): the planner's hot loops with comparison tracing ran the suite several times slower for nothing.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# sgplan_fuzz_coverage(TARGET...): libFuzzer's coverage instrumentation for code a fuzz target explores. Clang
# refuses a precompiled header built without it, so these targets compile without one.
function(sgplan_fuzz_coverage)
  foreach(target IN LISTS ARGN)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
    set_target_properties(${target} PROPERTIES DISABLE_PRECOMPILE_HEADERS ON)
  endforeach()
endfunction()

find_package(Threads REQUIRED)
find_package(absl CONFIG REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(PNG REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CURL REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HIREDIS REQUIRED IMPORTED_TARGET hiredis)
find_package(OpenSSL REQUIRED)

include(cmake/precompiled_headers.cmake)

add_subdirectory(proto)
sgplan_define_pch_holders()
add_subdirectory(core)
add_subdirectory(redis)
add_subdirectory(llm_client)
add_subdirectory(server)
add_subdirectory(cli)

# bench/ drives real servers through tests/support, so it comes with the test tree (the container image builds
# neither: its context has no tests/).
if(SGPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(bench)
elseif(SGPLAN_BENCHMARKS)
  message(STATUS "bench/ not configured: the benchmarks need tests/support (SGPLAN_BUILD_TESTS is OFF)")
endif()

if(SGPLAN_FUZZ)
  # The parsers and importers behind the fuzz targets (tests/ltl/fuzz, tests/fuzz), and the checks that drive them.
  sgplan_fuzz_coverage(sgplan_ltl sgplan_scene sgplan_guide sgplan_llm sgplan_ltl_fuzz_checks sgplan_input_fuzz_checks)
endif()

if(SGPLAN_PCH)
  sgplan_apply_pch(${PROJECT_SOURCE_DIR})
endif()

# TSan: every executable (servers, CLIs, tests) gets the absl::Mutex annotations (tests/support/tsan_absl_sync.cc
# says why): without them each lock in the uninstrumented Debian abseil would be invisible to TSan.
if(SGPLAN_TSAN)
  add_library(sgplan_tsan_absl_sync OBJECT tests/support/tsan_absl_sync.cc)
  target_link_libraries(sgplan_tsan_absl_sync PUBLIC absl::synchronization ${CMAKE_DL_LIBS})
  function(sgplan_tsan_annotate_executables dir)
    get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
    foreach(target IN LISTS targets)
      get_target_property(type ${target} TYPE)
      if(type STREQUAL "EXECUTABLE")
        target_link_libraries(${target} PRIVATE sgplan_tsan_absl_sync)
      endif()
    endforeach()
    get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
    foreach(sub IN LISTS subdirs)
      sgplan_tsan_annotate_executables(${sub})
    endforeach()
  endfunction()
  sgplan_tsan_annotate_executables(${PROJECT_SOURCE_DIR})
endif()
