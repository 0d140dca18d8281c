#!/usr/bin/python3
"""A small gRPC reflection client (list / describe / call with JSON), independent of sgplan's code.

It knows no sgplan types: everything comes from the server's reflection service, the way grpcurl
works. Reflection stubs are generated at run time from Debian's grpc-proto package.

  grpc_reflect.py list HOST:PORT
  grpc_reflect.py describe HOST:PORT SYMBOL
  grpc_reflect.py call HOST:PORT pkg.Service/Method '{"json": "request"}'
"""
import importlib
import atexit
import os
import shutil
import sys
import tempfile

import grpc
from grpc_tools import protoc
from google.protobuf import descriptor_pb2, descriptor_pool, json_format, message_factory

REFLECTION_PROTO = "grpc/reflection/v1alpha/reflection.proto"
GRPC_PROTO_ROOT = "/usr/share/grpc-proto"


def generate_stubs():
    """Compiles reflection.proto to Python in a temporary directory and imports it as top-level modules."""
    out = tempfile.mkdtemp(prefix="grpc_reflect_")
    atexit.register(shutil.rmtree, out, ignore_errors=True)
    proto_dir = os.path.join(GRPC_PROTO_ROOT, os.path.dirname(REFLECTION_PROTO))
    rc = protoc.main(["protoc", f"-I{proto_dir}", f"--python_out={out}", f"--grpc_python_out={out}",
                      os.path.join(proto_dir, os.path.basename(REFLECTION_PROTO))])
    if rc != 0:
        sys.exit(f"grpc_reflect: protoc failed for {REFLECTION_PROTO}")
    sys.path.insert(0, out)
    return importlib.import_module("reflection_pb2"), importlib.import_module("reflection_pb2_grpc")


class Reflector:
    def __init__(self, address):
        self.pb2, pb2_grpc = generate_stubs()
        self.channel = grpc.insecure_channel(address)
        self.stub = pb2_grpc.ServerReflectionStub(self.channel)
        self.pool = descriptor_pool.DescriptorPool()
        self.loaded = set()

    def _ask(self, **kwargs):
        request = self.pb2.ServerReflectionRequest(**kwargs)
        responses = list(self.stub.ServerReflectionInfo(iter([request]), timeout=10))
        if not responses:
            sys.exit("grpc_reflect: empty reflection answer")
        response = responses[0]
        if response.HasField("error_response"):
            sys.exit(f"grpc_reflect: {response.error_response.error_message}")
        return response

    def list_services(self):
        return [s.name for s in self._ask(list_services="").list_services_response.service]

    def _add_files(self, serialized_files):
        protos = {}
        for raw in serialized_files:
            proto = descriptor_pb2.FileDescriptorProto.FromString(raw)
            protos[proto.name] = proto
        # Add in dependency order; fetch missing dependencies by file name.
        def add(name):
            if name in self.loaded:
                return
            proto = protos.get(name)
            if proto is None:
                answer = self._ask(file_by_filename=name).file_descriptor_response.file_descriptor_proto
                for raw in answer:
                    p = descriptor_pb2.FileDescriptorProto.FromString(raw)
                    protos.setdefault(p.name, p)
                proto = protos[name]
            for dep in proto.dependency:
                add(dep)
            self.pool.Add(proto)
            self.loaded.add(name)
        for name in list(protos):
            add(name)

    def load_symbol(self, symbol):
        answer = self._ask(file_containing_symbol=symbol).file_descriptor_response.file_descriptor_proto
        self._add_files(answer)

    def describe(self, symbol):
        self.load_symbol(symbol)
        try:
            service = self.pool.FindServiceByName(symbol)
        except KeyError:
            message = self.pool.FindMessageTypeByName(symbol)
            return f"message {message.full_name} {{ " + " ".join(f.name for f in message.fields) + " }"
        lines = [f"service {service.full_name} {{"]
        for method in service.methods:
            stream = "stream " if method.server_streaming or method.client_streaming else ""
            lines.append(f"  rpc {method.name}({method.input_type.full_name}) returns "
                         f"({stream}{method.output_type.full_name});")
        lines.append("}")
        return "\n".join(lines)

    def call(self, full_method, request_json, timeout):
        service_name, method_name = full_method.split("/")
        self.load_symbol(service_name)
        method = self.pool.FindServiceByName(service_name).methods_by_name[method_name]
        factory = message_factory.MessageFactory(self.pool)
        request_class = factory.GetPrototype(method.input_type)
        response_class = factory.GetPrototype(method.output_type)
        request = json_format.Parse(request_json, request_class())
        path = f"/{service_name}/{method_name}"
        if method.server_streaming:
            call = self.channel.unary_stream(path, request_serializer=request_class.SerializeToString,
                                             response_deserializer=response_class.FromString)
            for response in call(request, timeout=timeout):
                print(json_format.MessageToJson(response, indent=None), flush=True)
        else:
            call = self.channel.unary_unary(path, request_serializer=request_class.SerializeToString,
                                            response_deserializer=response_class.FromString)
            print(json_format.MessageToJson(call(request, timeout=timeout), indent=None), flush=True)


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    command, address = argv[1], argv[2]
    reflector = Reflector(address)
    try:
        if command == "list":
            print("\n".join(reflector.list_services()))
        elif command == "describe" and len(argv) == 4:
            print(reflector.describe(argv[3]))
        elif command == "call" and len(argv) in (4, 5):
            reflector.call(argv[3], argv[4] if len(argv) == 5 else "{}", float(os.environ.get("TIMEOUT_S", "60")))
        else:
            sys.exit(__doc__)
    except grpc.RpcError as error:
        print(f"ERROR: {error.code().name}: {error.details()}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
