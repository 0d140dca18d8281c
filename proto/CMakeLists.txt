# Protobuf messages and the gRPC service, as libraries of their own.
#   sgplan::proto_messages  — scene graph messages only (protobuf, no gRPC); core/ may use it.
#   sgplan::proto           — the ScenePlanner service with its gRPC stubs, plus grpc.health.v1.
set(SGPLAN_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${SGPLAN_PROTO_OUT})
get_target_property(SGPLAN_GRPC_CPP_PLUGIN gRPC::grpc_cpp_plugin LOCATION)
set(SGPLAN_HEALTH_PROTO_ROOT /usr/share/grpc-proto)

# Generates .pb.cc/.pb.h (and .grpc.pb.* when WITH_GRPC) for one proto file under IMPORT_ROOT.
function(sgplan_compile_proto out_var import_root rel_path with_grpc)
  get_filename_component(stem ${rel_path} NAME_WE)
  get_filename_component(dir ${rel_path} DIRECTORY)
  set(outs ${SGPLAN_PROTO_OUT}/${dir}/${stem}.pb.cc ${SGPLAN_PROTO_OUT}/${dir}/${stem}.pb.h)
  set(args --cpp_out=${SGPLAN_PROTO_OUT})
  if(with_grpc)
    list(APPEND outs ${SGPLAN_PROTO_OUT}/${dir}/${stem}.grpc.pb.cc ${SGPLAN_PROTO_OUT}/${dir}/${stem}.grpc.pb.h)
    list(APPEND args --grpc_out=${SGPLAN_PROTO_OUT} --plugin=protoc-gen-grpc=${SGPLAN_GRPC_CPP_PLUGIN})
  endif()
  add_custom_command(
    OUTPUT ${outs}
    COMMAND protobuf::protoc ${args} -I ${CMAKE_CURRENT_SOURCE_DIR} -I ${SGPLAN_HEALTH_PROTO_ROOT}
            ${import_root}/${rel_path}
    DEPENDS ${import_root}/${rel_path} protobuf::protoc
    COMMENT "protoc ${rel_path}")
  set(${out_var} ${outs} PARENT_SCOPE)
endfunction()

sgplan_compile_proto(SCENE_SRCS ${CMAKE_CURRENT_SOURCE_DIR} sgplan/v1/scene_graph.proto OFF)
add_library(sgplan_proto_messages STATIC ${SCENE_SRCS})
add_library(sgplan::proto_messages ALIAS sgplan_proto_messages)
target_include_directories(sgplan_proto_messages PUBLIC ${SGPLAN_PROTO_OUT})
target_link_libraries(sgplan_proto_messages PUBLIC protobuf::libprotobuf)
# Generated code is not ours to fix.
target_compile_options(sgplan_proto_messages PRIVATE -w)

sgplan_compile_proto(SERVICE_SRCS ${CMAKE_CURRENT_SOURCE_DIR} sgplan/v1/scene_planner.proto ON)
sgplan_compile_proto(REGISTRY_SRCS ${CMAKE_CURRENT_SOURCE_DIR} sgplan/v1/registry.proto OFF)
sgplan_compile_proto(HEALTH_SRCS ${SGPLAN_HEALTH_PROTO_ROOT} grpc/health/v1/health.proto ON)
add_library(sgplan_proto STATIC ${SERVICE_SRCS} ${REGISTRY_SRCS} ${HEALTH_SRCS})
add_library(sgplan::proto ALIAS sgplan_proto)
target_include_directories(sgplan_proto PUBLIC ${SGPLAN_PROTO_OUT})
target_link_libraries(sgplan_proto PUBLIC sgplan::proto_messages gRPC::grpc++ protobuf::libprotobuf)
target_compile_options(sgplan_proto PRIVATE -w)

# TSan builds: the generated code is left uninstrumented, like Debian's libprotobuf it belongs with. gRPC's
# in-process channel hands a message's serialised bytes from the sending thread to the receiving one through
# libgrpc's own synchronisation, which TSan cannot see; instrumented, every field the receiver parses was a race
# report (suppressed by scripts/tsan.supp, but each one costing the report's stack restoration: minutes for a
# scene sent inline). Our code's own accesses to messages (the inline accessors) stay instrumented.
if(SGPLAN_TSAN)
  target_compile_options(sgplan_proto_messages PRIVATE -fno-sanitize=thread)
  target_compile_options(sgplan_proto PRIVATE -fno-sanitize=thread)
endif()

# Generation on its own, so that targets needing only the headers (the precompiled-header holders) need not wait for
# the generated code to compile. The libraries depend on it rather than run the rules themselves.
add_custom_target(sgplan_proto_headers DEPENDS ${SCENE_SRCS} ${SERVICE_SRCS} ${REGISTRY_SRCS} ${HEALTH_SRCS})
add_dependencies(sgplan_proto_messages sgplan_proto_headers)
add_dependencies(sgplan_proto sgplan_proto_headers)
