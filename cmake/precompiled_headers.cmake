# Precompiled third-party headers. Most of a translation unit's compile time here is parsing GoogleTest, gRPC, the
# generated protobuf headers, Eigen and Abseil; each set below is compiled once per build tree (by a small holder
# target) and reused by every target of its kind through target_precompile_headers(REUSE_FROM).
#   core       Abseil, Eigen, the scene-graph messages, the standard library      (core/, llm_client/)
#   grpc       core + gRPC and the ScenePlanner service                            (server/, the CLI, benchmarks)
#   test       core + GoogleTest / GoogleMock                                      (unit tests)
#   grpc_test  grpc + GoogleTest / GoogleMock                                      (tests that talk gRPC)
# Only third-party headers go in: a project header that changes would rebuild every target of the kind.
# Holders link only header-providing targets, so they define no macro a consumer lacks (clang refuses a PCH whose
# macros differ from the command line's).
option(SGPLAN_PCH "Precompile the heavy third-party headers once per build tree" ON)

set(SGPLAN_PCH_CORE_HEADERS
  <algorithm> <atomic> <chrono> <cstdint> <functional> <map> <memory> <mutex> <optional> <string> <thread>
  <utility> <vector>
  <Eigen/Core>
  [["absl/container/flat_hash_map.h"]] [["absl/container/flat_hash_set.h"]] [["absl/status/status.h"]]
  [["absl/status/statusor.h"]] [["absl/strings/str_cat.h"]] [["absl/strings/str_format.h"]]
  [["absl/strings/string_view.h"]] [["absl/synchronization/mutex.h"]] [["absl/time/time.h"]]
  [["sgplan/v1/scene_graph.pb.h"]])
set(SGPLAN_PCH_GRPC_HEADERS <grpcpp/grpcpp.h> [["sgplan/v1/scene_planner.grpc.pb.h"]])
set(SGPLAN_PCH_TEST_HEADERS <gmock/gmock.h> <gtest/gtest.h>)

# sgplan_pch_holder(KIND HEADERS... LIBS ...): the target that compiles KIND's headers (its one object is unused).
function(sgplan_pch_holder kind)
  cmake_parse_arguments(ARG "" "" "HEADERS;LIBS" ${ARGN})
  set(holder sgplan_pch_${kind})
  file(WRITE ${CMAKE_BINARY_DIR}/pch/${kind}.cc "// holder of the ${kind} precompiled headers\n")
  add_library(${holder} OBJECT ${CMAKE_BINARY_DIR}/pch/${kind}.cc)
  target_include_directories(${holder} PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/proto/gen)
  target_link_libraries(${holder} PRIVATE ${ARG_LIBS})
  add_dependencies(${holder} sgplan_proto_headers)
  target_precompile_headers(${holder} PRIVATE ${ARG_HEADERS})
endfunction()

# sgplan_precompile(TARGET KIND): TARGET reuses KIND's precompiled headers (nothing without SGPLAN_PCH).
function(sgplan_precompile target kind)
  if(SGPLAN_PCH)
    target_precompile_headers(${target} REUSE_FROM sgplan_pch_${kind})
  endif()
endfunction()

# Called once the proto and third-party targets exist.
function(sgplan_define_pch_holders)
  if(NOT SGPLAN_PCH)
    return()
  endif()
  set(core_libs Eigen3::Eigen absl::flat_hash_map absl::flat_hash_set absl::status absl::statusor absl::strings
    absl::str_format absl::synchronization absl::time protobuf::libprotobuf)
  sgplan_pch_holder(core HEADERS ${SGPLAN_PCH_CORE_HEADERS} LIBS ${core_libs})
  sgplan_pch_holder(grpc HEADERS ${SGPLAN_PCH_CORE_HEADERS} ${SGPLAN_PCH_GRPC_HEADERS} LIBS ${core_libs} gRPC::grpc++)
  if(SGPLAN_BUILD_TESTS)
    find_package(GTest REQUIRED)
    sgplan_pch_holder(test HEADERS ${SGPLAN_PCH_CORE_HEADERS} ${SGPLAN_PCH_TEST_HEADERS}
      LIBS ${core_libs} GTest::gtest GTest::gmock)
    sgplan_pch_holder(grpc_test HEADERS ${SGPLAN_PCH_CORE_HEADERS} ${SGPLAN_PCH_GRPC_HEADERS} ${SGPLAN_PCH_TEST_HEADERS}
      LIBS ${core_libs} gRPC::grpc++ GTest::gtest GTest::gmock)
  endif()
endfunction()

# Whether TARGET links gRPC (in OUT_GRPC) and GoogleTest (in OUT_GTEST): an imported gRPC:: or GTest:: target,
# directly or through the project's libraries. One walk of the link graph answers both; it stops once both hold.
function(sgplan_target_links_grpc_gtest target out_grpc out_gtest)
  set(grpc FALSE)
  set(gtest FALSE)
  get_target_property(libs ${target} LINK_LIBRARIES)
  if(libs)
    foreach(lib IN LISTS libs)
      if(lib MATCHES "^gRPC::")
        set(grpc TRUE)
      elseif(lib MATCHES "^GTest::")
        set(gtest TRUE)
      elseif(TARGET ${lib})
        get_target_property(imported ${lib} IMPORTED)
        get_target_property(aliased ${lib} ALIASED_TARGET)
        if(aliased)
          set(lib ${aliased})
        endif()
        if(NOT imported)
          sgplan_target_links_grpc_gtest(${lib} lib_grpc lib_gtest)
          if(lib_grpc)
            set(grpc TRUE)
          endif()
          if(lib_gtest)
            set(gtest TRUE)
          endif()
        endif()
      endif()
      if(grpc AND gtest)
        break()
      endif()
    endforeach()
  endif()
  set(${out_grpc} ${grpc} PARENT_SCOPE)
  set(${out_gtest} ${gtest} PARENT_SCOPE)
endfunction()

# Every library and executable of the tree (but the generated-code libraries and the holders) reuses the headers
# of its kind: a target that links GoogleTest gets a test kind, one that links gRPC a gRPC kind.
function(sgplan_apply_pch dir)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    sgplan_apply_pch(${sub})
  endforeach()
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(target IN LISTS targets)
    get_target_property(type ${target} TYPE)
    if(NOT type MATCHES "^(STATIC_LIBRARY|EXECUTABLE)$" OR target MATCHES "^sgplan_proto" OR target MATCHES
       "^sgplan_pch_")
      continue()
    endif()
    sgplan_target_links_grpc_gtest(${target} uses_grpc uses_gtest)
    if(uses_grpc AND uses_gtest)
      set(kind grpc_test)
    elseif(uses_grpc)
      set(kind grpc)
    elseif(uses_gtest)
      set(kind test)
    else()
      set(kind core)
    endif()
    sgplan_precompile(${target} ${kind})
  endforeach()
endfunction()
